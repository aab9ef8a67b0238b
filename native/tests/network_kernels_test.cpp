// The network's one kernel, each instruction set this CPU runs, against the
// product written out in double precision.
#include "net/network_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace poise {
namespace {

TEST(SlidingProduct, EveryInstructionSetComputesTheProductOfSlidingWindows) {
  // Shapes of the shipped network's layers, and odd ones that exercise every
  // remainder (outputs not a multiple of 16, columns not of the block).
  struct Shape {
    int outputs, inputs, stride, columns;
  };
  const Shape shapes[] = {{32, 90, 9, 81},  {64, 320, 32, 31}, {128, 640, 64, 6},
                          {512, 467, 0, 1}, {96, 512, 0, 1},   {33, 17, 5, 7},
                          {7, 3, 1, 11},    {200, 50, 50, 5},  {48, 930, 93, 3}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uniform(-1.f, 1.f);
  const auto kernels = SupportedSlidingProducts();
  ASSERT_GE(kernels.size(), 1u);
  for (const Shape& s : shapes) {
    std::vector<float> w(static_cast<size_t>(s.outputs) * s.inputs), bias(s.outputs);
    std::vector<float> x(static_cast<size_t>(s.stride) * (s.columns - 1) + s.inputs);
    for (float& v : w) v = uniform(rng);
    for (float& v : bias) v = uniform(rng);
    for (float& v : x) v = uniform(rng);
    for (const bool with_bias : {true, false}) {
      std::vector<double> expected(static_cast<size_t>(s.outputs) * s.columns);
      for (int n = 0; n < s.columns; ++n)
        for (int m = 0; m < s.outputs; ++m) {
          double sum = with_bias ? bias[m] : 0.0;
          for (int i = 0; i < s.inputs; ++i)
            sum += double{w[static_cast<size_t>(i) * s.outputs + m]} * x[n * s.stride + i];
          expected[static_cast<size_t>(n) * s.outputs + m] = sum;
        }
      for (const NamedKernel& k : kernels) {
        std::vector<float> out(expected.size(), NAN);
        k.kernel(w.data(), with_bias ? bias.data() : nullptr, s.outputs, s.inputs, x.data(),
                 s.stride, s.columns, out.data());
        double worst = 0;
        for (size_t i = 0; i < out.size(); ++i)
          worst = std::max(worst, std::abs(out[i] - expected[i]));
        // float sums of up to 930 terms of size 1: a few 1e-5 at most.
        EXPECT_LT(worst, 5e-5) << k.name << " " << s.outputs << "x" << s.inputs << " n"
                               << s.columns;
      }
    }
  }
  EXPECT_NE(std::string(SlidingProductInstructions()), "");
}

}  // namespace
}  // namespace poise
