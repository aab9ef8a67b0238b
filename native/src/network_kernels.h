// The one kernel of the torch-free network (network_runtime.h): a product of
// a transposed weight matrix with sliding windows of frame-major rows, which
// is what a Conv1d over a frame-major sequence and a Linear layer both are.
#pragma once

namespace poise {

// out[n][m] = bias[m] (0 when bias is null) + sum_{i < inputs} weights[i][m] * x[n * stride + i]
// for n < columns, m < outputs. `weights` is [inputs][outputs] (row i is what
// input i adds to every output); window n of `x` starts `stride` floats after
// window n - 1 (a convolution over rows of `stride` channels: inputs =
// kernel * stride). Compiled for AVX-512, AVX2 + FMA and plain x86-64, chosen
// once at load time by the CPU it runs on (GCC target_clones).
void SlidingProduct(const float* weights, const float* bias, int outputs, int inputs,
                    const float* x, int stride, int columns, float* out);

}  // namespace poise
