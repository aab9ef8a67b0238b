// Per-layer speed of the network kernel (network_kernels.h) on a model's own
// layer shapes, each instruction set this CPU runs, median of 7 runs.
//
//   poise_bench_kernels [MODEL.pmdl]     (default: models/poise_default.pmdl)
//
// What `poise bench` reports as one figure for the whole network, split by
// layer: which layers are compute-bound and which are memory-bound.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "net/network_kernels.h"
#include "poise/net/model.h"

namespace {

struct Layer {
  const char* name;
  int outputs, inputs, stride, columns;
};

double MedianMicroseconds(const poise::NamedKernel& k, const Layer& l, const std::vector<float>& w,
                          const std::vector<float>& x, std::vector<float>* out) {
  std::vector<double> runs;
  for (int r = 0; r < 7; ++r) {
    const int reps = 500;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) {
      k.kernel(w.data(), w.data(), l.outputs, l.inputs, x.data(), l.stride, l.columns, out->data());
    }
    runs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                   reps * 1e6);
  }
  std::sort(runs.begin(), runs.end());
  return runs[runs.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : POISE_DEFAULT_MODEL;
  const auto model = poise::Model::Load(path);
  const poise::NetworkShape& s = model->network();
  const int dependent = static_cast<int>(poise::FrameDependentChannels(model->layout()).size());
  const int n0 = s.history - s.kernel + 1, n1 = n0 / 2 - s.kernel + 1;
  const int n2 = n1 / 2 - s.kernel + 1;
  // The incremental step's products (network_runtime.h).
  const Layer layers[] = {
      {"conv0 root+Hips", s.channels[0], s.kernel * dependent, dependent, n0},
      {"conv0 new column", s.channels[0], s.kernel * (s.pose_size - dependent), 0, 1},
      {"conv1", s.channels[1], s.kernel * s.channels[0], s.channels[0], n1},
      {"conv2", s.channels[2], s.kernel * s.channels[1], s.channels[1], n2},
      {"fc0", s.hidden, s.FeatureCount(), 0, 1},
      {"fc1", s.output_size, s.hidden, 0, 1}};
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uniform(-1, 1);
  std::printf("%s\n", path.c_str());
  for (const poise::NamedKernel& k : poise::SupportedSlidingProducts()) {
    double total = 0;
    std::printf("%s:\n", k.name);
    for (const Layer& l : layers) {
      std::vector<float> w(static_cast<size_t>(l.outputs) * l.inputs);
      std::vector<float> x(static_cast<size_t>(l.stride) * l.columns + l.inputs);
      std::vector<float> out(static_cast<size_t>(l.outputs) * l.columns);
      for (float& v : w) v = uniform(rng);
      for (float& v : x) v = uniform(rng);
      const double us = MedianMicroseconds(k, l, w, x, &out);
      const double macs = static_cast<double>(l.outputs) * l.inputs * l.columns;
      total += us;
      std::printf("  %-17s %4d x %4d x %2d: %7.2f us, %5.1f G multiply-adds/s\n", l.name, l.outputs,
                  l.inputs, l.columns, us, macs / us / 1e3);
    }
    std::printf("  all products: %.1f us a step\n", total);
  }
  return 0;
}
