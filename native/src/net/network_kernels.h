// The one kernel of the torch-free network (network_runtime.h): a product of
// a transposed weight matrix with sliding windows of frame-major rows, which
// is what a Conv1d over a frame-major sequence and a Linear layer both are.
#pragma once

#include <vector>

namespace poise {

// out[n][m] = bias[m] (0 when bias is null) + sum_{i < inputs} weights[i][m] * x[n * stride + i]
// for n < columns, m < outputs. `weights` is [inputs][outputs] (row i is what
// input i adds to every output); window n of `x` starts `stride` floats after
// window n - 1 (a convolution over rows of `stride` channels: inputs =
// kernel * stride). Compiled for AVX-512, AVX2 + FMA and plain x86-64, chosen
// once, on first use, by the CPU it runs on. Every instruction set sums in the
// order of i; results differ between them only by rounding (fused
// multiply-adds round once).
void SlidingProduct(const float* weights, const float* bias, int outputs, int inputs,
                    const float* x, int stride, int columns, float* out);

// The instruction set SlidingProduct runs with here ("AVX-512", "AVX2+FMA",
// "x86-64 (SSE2)"; "portable" on other CPUs).
const char* SlidingProductInstructions();

// Every instruction set's SlidingProduct this CPU can run, for tests.
using SlidingProductKernel = void (*)(const float*, const float*, int, int, const float*, int, int,
                                      float*);
struct NamedKernel {
  const char* name;
  SlidingProductKernel kernel;
};
std::vector<NamedKernel> SupportedSlidingProducts();

}  // namespace poise
