#include "network_kernels.h"

#include <cstring>

namespace poise {
namespace {

// NB windows by MB outputs, accumulated in registers over all inputs. Inlined
// into each target clone, so it is compiled for that clone's instructions.
template <int NB, int MB>
__attribute__((always_inline)) inline void Block(const float* __restrict w,
                                                 const float* __restrict bias, int outputs,
                                                 int inputs, const float* __restrict x, int stride,
                                                 float* __restrict out, int m) {
  float acc[NB][MB];
  for (int b = 0; b < NB; ++b)
    for (int j = 0; j < MB; ++j) acc[b][j] = bias ? bias[m + j] : 0.f;
  for (int i = 0; i < inputs; ++i) {
    const float* wi = w + static_cast<long>(i) * outputs + m;
    for (int b = 0; b < NB; ++b) {
      const float xv = x[b * stride + i];
      for (int j = 0; j < MB; ++j) acc[b][j] += wi[j] * xv;
    }
  }
  for (int b = 0; b < NB; ++b) {
    std::memcpy(out + static_cast<long>(b) * outputs + m, acc[b], sizeof acc[b]);
  }
}

template <int NB, int MB>
__attribute__((always_inline)) inline void Windows(const float* __restrict w,
                                                   const float* __restrict bias, int outputs,
                                                   int inputs, const float* __restrict x,
                                                   int stride, float* __restrict out) {
  int m = 0;
  for (; m + MB <= outputs; m += MB) Block<NB, MB>(w, bias, outputs, inputs, x, stride, out, m);
  if (MB > 32) {
    for (; m + 32 <= outputs; m += 32) Block<NB, 32>(w, bias, outputs, inputs, x, stride, out, m);
  }
  for (; m + 16 <= outputs; m += 16) Block<NB, 16>(w, bias, outputs, inputs, x, stride, out, m);
  for (; m < outputs; ++m) Block<NB, 1>(w, bias, outputs, inputs, x, stride, out, m);
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void SlidingProduct(
    const float* __restrict weights, const float* __restrict bias, int outputs, int inputs,
    const float* __restrict x, int stride, int columns, float* __restrict out) {
  // Four windows at a time share each weight load; the rest in twos and ones,
  // with more outputs per block to keep enough independent sums in flight.
  int n = 0;
  for (; n + 4 <= columns; n += 4) {
    Windows<4, 32>(weights, bias, outputs, inputs, x + static_cast<long>(n) * stride, stride,
                   out + static_cast<long>(n) * outputs);
  }
  for (; n + 2 <= columns; n += 2) {
    Windows<2, 64>(weights, bias, outputs, inputs, x + static_cast<long>(n) * stride, stride,
                   out + static_cast<long>(n) * outputs);
  }
  for (; n < columns; ++n) {
    Windows<1, 64>(weights, bias, outputs, inputs, x + static_cast<long>(n) * stride, stride,
                   out + static_cast<long>(n) * outputs);
  }
}

}  // namespace poise
