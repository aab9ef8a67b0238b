#include "net/network_kernels.h"

#include <cstring>

namespace poise {
namespace {

// NB windows by MB outputs, accumulated in registers over all inputs. Inlined
// into each instruction set's Product below, so compiled for its instructions.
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
  if (MB > 64) {
    for (; m + 64 <= outputs; m += 64) Block<NB, 64>(w, bias, outputs, inputs, x, stride, out, m);
  }
  if (MB > 32) {
    for (; m + 32 <= outputs; m += 32) Block<NB, 32>(w, bias, outputs, inputs, x, stride, out, m);
  }
  for (; m + 16 <= outputs; m += 16) Block<NB, 16>(w, bias, outputs, inputs, x, stride, out, m);
  for (; m < outputs; ++m) Block<NB, 1>(w, bias, outputs, inputs, x, stride, out, m);
}

// NB windows of MB outputs at a time share each weight load; the rest in twos
// (NB2 by MB2), then ones (MB1 outputs, enough independent sums in flight).
template <int NB, int MB, int NB2, int MB2, int MB1>
__attribute__((always_inline)) inline void Product(const float* __restrict w,
                                                   const float* __restrict bias, int outputs,
                                                   int inputs, const float* __restrict x,
                                                   int stride, int columns, float* __restrict out) {
  int n = 0;
  for (; n + NB <= columns; n += NB) {
    Windows<NB, MB>(w, bias, outputs, inputs, x + static_cast<long>(n) * stride, stride,
                    out + static_cast<long>(n) * outputs);
  }
  for (; n + NB2 <= columns; n += NB2) {
    Windows<NB2, MB2>(w, bias, outputs, inputs, x + static_cast<long>(n) * stride, stride,
                      out + static_cast<long>(n) * outputs);
  }
  for (; n < columns; ++n) {
    Windows<1, MB1>(w, bias, outputs, inputs, x + static_cast<long>(n) * stride, stride,
                    out + static_cast<long>(n) * outputs);
  }
}

// One instantiation per instruction set, blocked for its register file
// (measured on the shipped network's layers, bench/bench_kernels.cpp:
// AVX-512 6 x 32 against 4 x 32: 42.8 against 53.4 us a step; AVX2 3 x 32;
// SSE2, 16 registers, 4 x 8 against 4 x 16: 468 against 890 us).
using Kernel = void (*)(const float*, const float*, int, int, const float*, int, int, float*);

void ProductBaseline(const float* w, const float* b, int m, int k, const float* x, int s, int n,
                     float* o) {
  Product<4, 8, 2, 8, 16>(w, b, m, k, x, s, n, o);
}

struct Choice {
  Kernel kernel;
  const char* name;
};

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("arch=x86-64-v4"))) void ProductAvx512(const float* w, const float* b, int m,
                                                             int k, const float* x, int s, int n,
                                                             float* o) {
  Product<6, 32, 2, 64, 128>(w, b, m, k, x, s, n, o);
}

__attribute__((target("arch=x86-64-v3"))) void ProductAvx2(const float* w, const float* b, int m,
                                                           int k, const float* x, int s, int n,
                                                           float* o) {
  Product<3, 32, 2, 32, 64>(w, b, m, k, x, s, n, o);
}

Choice Choose() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return {ProductAvx512, "AVX-512"};
  if (__builtin_cpu_supports("x86-64-v3")) return {ProductAvx2, "AVX2+FMA"};
  return {ProductBaseline, "x86-64 (SSE2)"};
}
#else
// Other CPUs: the portable blocking, with whatever vectors the compiler targets.
Choice Choose() { return {ProductBaseline, "portable"}; }
#endif

const Choice& Chosen() {
  static const Choice choice = Choose();
  return choice;
}

}  // namespace

void SlidingProduct(const float* weights, const float* bias, int outputs, int inputs,
                    const float* x, int stride, int columns, float* out) {
  Chosen().kernel(weights, bias, outputs, inputs, x, stride, columns, out);
}

const char* SlidingProductInstructions() { return Chosen().name; }

std::vector<NamedKernel> SupportedSlidingProducts() {
  std::vector<NamedKernel> out = {{"baseline", ProductBaseline}};
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v3")) out.push_back({"AVX2+FMA", ProductAvx2});
  if (__builtin_cpu_supports("x86-64-v4")) out.push_back({"AVX-512", ProductAvx512});
#endif
  return out;
}

}  // namespace poise
