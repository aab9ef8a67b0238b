// `poise bench`: the runtime's speed, side by side in one process, one thread.
//
// Every figure is the median of --runs runs:
//   libtorch_fps   the network alone through LibTorch (TorchReference), batch 1;
//   fast_fps       the network alone through the torch-free runtime, incremental
//                  (one new pose pushed per step, as generation runs it);
//   fast_full_fps  the same network without the incremental cache;
//   step_fps       MotionGenerator::Step: encoding, the network, the COM
//                  constraint and the phase, on a keyed 10,000-frame path;
//   libtorch_step_fps  the same step through LibTorch (what a bake ran before);
//   bake10k_s      GenerateMotion over that path: steps, smoothing, the COM
//                  constraint again, the footsteps (footstep_plan.h);
//   bake10k_no_footsteps_s  the same without footsteps (foot planting
//                  instead, as before them), alternating with it run by run;
//   bake_fps       frames per second of the whole bake, footsteps included.
// Also the multiply-adds per step and how far the fast path is from the
// arithmetic peak of one core (an FMA loop measured here).
#include <sys/resource.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "commands.h"
#include "default_model.h"
#include "poise/learn/torch_reference.h"
#include "poise/measure/gait_metrics.h"
#include "poise/motion/keyed_path.h"
#include "poise/motion/motion_generator.h"
#include "poise/net/network_runtime.h"
#include "poise/rig/center_of_mass.h"

namespace poise::cli {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string Fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// Runs `body` `runs` times; each returns its own rate or time. The median.
template <typename F>
double MedianOf(int runs, F body) {
  std::vector<double> v;
  for (int r = 0; r < runs; ++r) v.push_back(body());
  return Median(v);
}

// Sixteen independent vectors of fused multiply-adds: the arithmetic peak of
// one core in multiply-adds per second, for the widest vectors this CPU runs.
typedef float Lanes __attribute__((vector_size(64)));
#if defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
float PeakLoop(long iterations) {
  Lanes acc[16];
  for (int i = 0; i < 16; ++i) acc[i] = Lanes{} + 1e-3f * i;
  const Lanes a = Lanes{} + 0.999f, b = Lanes{} + 1e-4f;
  for (long k = 0; k < iterations; ++k) {
    for (int i = 0; i < 16; ++i) acc[i] = acc[i] * a + b;
  }
  float sum = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) sum += acc[i][j];
  return sum;
}

double PeakMultiplyAddsPerSecond() {
  const long iterations = 20000000;
  const auto start = Clock::now();
  volatile float sink = PeakLoop(iterations);
  (void)sink;
  return iterations * 16.0 * 16.0 / Seconds(start);
}

// A keyed wander: walks at 0.8-1.6 m/s, turns, stops, crouches, for `frames`.
std::vector<Eigen::Vector3d> BenchPath(const Model& model, int frames) {
  KeyedPath path;
  const double speeds[] = {1.2, 1.6, 0.0, 0.8, 1.3, 0.0};
  Eigen::Vector3d at(0, 0, 0);
  double heading = 0, time = 0;
  path.keys.push_back({0, at, 0});
  for (int i = 0; time < frames / RigClip::kFps + 5; ++i) {
    const double speed = speeds[i % 6];
    heading += 0.7 * ((i % 3) - 1);
    at += Eigen::Vector3d(std::sin(heading), -std::cos(heading), 0) * speed * 4.0;
    at.z() = i % 5 == 3 ? -0.15 : 0.0;
    time += 4.0;
    path.keys.push_back({time, at, 0});
  }
  const double height = CenterOfMass(model.skeleton(), model.standing_pose()).z();
  std::vector<Eigen::Vector3d> com = SamplePath(path, height).com;
  com.resize(frames);
  return com;
}

}  // namespace

void AddBenchCommand(CLI::App& root, std::vector<Command>* commands) {
  CLI::App* app = root.add_subcommand(
      "bench", "Time the network (LibTorch against the torch-free runtime), a step and a bake");
  struct Args {
    std::string model;
    int runs = 5;
    int frames = 10000;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  app->add_option("--model", a->model, "model file (default: the shipped model)");
  app->add_option("--runs", a->runs, "runs per figure; the median is reported")
      ->check(CLI::Range(1, 100));
  app->add_option("--frames", a->frames, "frames of the bake path")
      ->check(CLI::Range(100, 1000000));
  app->add_flag("--json", a->json, "print the figures as one JSON object");
  commands->push_back(
      {app, [a] {
         torch::set_num_threads(1);
         const std::string path = a->model.empty() ? DefaultModelPath() : a->model;
         const auto model = Model::Load(path);
         const FeatureLayout& layout = model->layout();
         const PoseNetworkRuntime& runtime = model->runtime();
         const int h = layout.history, p = layout.pose_size();

         // Inputs: a window of a generated walk, so the numbers are real ones.
         const std::vector<Eigen::Vector3d> com = BenchPath(*model, a->frames);
         const std::vector<RigPose> walk = GenerateMotion(
             model, std::vector<Eigen::Vector3d>(com.begin(), com.begin() + 400), {});
         HistoryWindow window(layout);
         for (int k = 0; k < h; ++k) window.Push(walk[k]);
         std::vector<float> history(static_cast<size_t>(h) * p), control(layout.com_size());
         std::vector<float> out(layout.output_size());
         window.Encode(BodyFrameOf(window.back()), history.data());
         std::mt19937 rng(1);
         std::normal_distribution<float> normal(0.f, 0.3f);
         for (float& c : control) c = normal(rng);

         TorchReference reference(*model);
         const int torch_calls = 300, fast_calls = 5000;
         const double libtorch_fps = MedianOf(a->runs, [&] {
           const auto start = Clock::now();
           for (int i = 0; i < torch_calls; ++i)
             reference.Run(history.data(), control.data(), out.data());
           return torch_calls / Seconds(start);
         });
         NetworkWorkspace workspace(runtime);
         const double fast_full_fps = MedianOf(a->runs, [&] {
           const auto start = Clock::now();
           for (int i = 0; i < fast_calls; ++i)
             runtime.Run(history.data(), control.data(), out.data(), &workspace);
           return fast_calls / Seconds(start);
         });
         const double fast_fps = MedianOf(a->runs, [&] {
           const auto start = Clock::now();
           for (int i = 0; i < fast_calls; ++i) {
             window.Push(walk[h + i % 300]);
             runtime.Run(window, BodyFrameOf(window.back()), control.data(), out.data(),
                         &workspace);
           }
           return fast_calls / Seconds(start);
         });

         const ControlPath control_path = MakeControlPath(*model, com);
         const int step_frames = std::min(a->frames, 3000);
         auto step_rate = [&](const GeneratorOptions& options, int frames) {
           MotionGenerator generator(model, options);
           generator.ResetStanding(control_path.com.front());
           const auto start = Clock::now();
           for (int f = 0; f < frames; ++f) generator.Step(control_path, f);
           return frames / Seconds(start);
         };
         const double step_fps = MedianOf(a->runs, [&] { return step_rate({}, step_frames); });
         GeneratorOptions through_torch;
         through_torch.network = std::make_shared<TorchReference>(*model);
         const double libtorch_step_fps =
             MedianOf(a->runs, [&] { return step_rate(through_torch, 300); });
         GeneratorOptions planting;
         planting.footsteps = false;
         std::vector<double> with, without;
         for (int run = 0; run < a->runs; ++run) {
           for (bool footsteps : {true, false}) {
             const auto start = Clock::now();
             const auto poses = GenerateMotion(model, com, std::vector<RigPose>{},
                                               footsteps ? GeneratorOptions{} : planting);
             if (poses.size() != com.size()) throw std::runtime_error("the bake lost frames");
             (footsteps ? with : without).push_back(Seconds(start));
           }
         }
         const double bake_s = Median(with), bake_planting_s = Median(without);
         const double peak = MedianOf(a->runs, [] { return PeakMultiplyAddsPerSecond(); });
         const double achieved = fast_fps * runtime.MultiplyAddsIncremental();
         rusage usage{};
         getrusage(RUSAGE_SELF, &usage);

         nlohmann::json j = {{"model", path},
                             {"runs", a->runs},
                             {"threads", 1},
                             {"instructions", PoseNetworkRuntime::Instructions()},
                             {"libtorch_fps", libtorch_fps},
                             {"fast_fps", fast_fps},
                             {"fast_full_fps", fast_full_fps},
                             {"fast_over_libtorch", fast_fps / libtorch_fps},
                             {"step_fps", step_fps},
                             {"libtorch_step_fps", libtorch_step_fps},
                             {"bake_frames", a->frames},
                             {"bake10k_s", bake_s * 10000.0 / a->frames},
                             {"bake10k_no_footsteps_s", bake_planting_s * 10000.0 / a->frames},
                             {"bake_fps", a->frames / bake_s},
                             {"bake_s", bake_s},
                             {"multiply_adds_full", runtime.MultiplyAddsFull()},
                             {"multiply_adds_incremental", runtime.MultiplyAddsIncremental()},
                             {"peak_multiply_adds_per_s", peak},
                             {"fast_multiply_adds_per_s", achieved},
                             {"fast_of_peak", achieved / peak},
                             {"peak_rss_mb", usage.ru_maxrss / 1024.0}};
         if (a->json) {
           std::cout << j.dump(2) << "\n";
           return;
         }
         std::cout << "poise bench: " << path << ", 1 thread, "
                   << PoseNetworkRuntime::Instructions() << ", median of " << a->runs << " runs\n"
                   << "  network, LibTorch batch 1:      " << Fixed(libtorch_fps, 0)
                   << " frames/s\n"
                   << "  network, fast (incremental):    " << Fixed(fast_fps, 0) << " frames/s ("
                   << Fixed(fast_fps / libtorch_fps, 1) << "x LibTorch)\n"
                   << "  network, fast (whole):          " << Fixed(fast_full_fps, 0)
                   << " frames/s\n"
                   << "  generation step, fast:          " << Fixed(step_fps, 0) << " frames/s\n"
                   << "  generation step, LibTorch:      " << Fixed(libtorch_step_fps, 0)
                   << " frames/s\n"
                   << "  bake of " << a->frames << " frames:         " << Fixed(bake_s, 3) << " s ("
                   << Fixed(a->frames / bake_s, 0) << " frames/s; without footsteps "
                   << Fixed(bake_planting_s, 3) << " s)\n"
                   << "  multiply-adds per step:         " << runtime.MultiplyAddsFull()
                   << " whole, " << runtime.MultiplyAddsIncremental() << " incremental\n"
                   << "  one core's peak:                " << Fixed(peak / 1e9, 1)
                   << " G multiply-adds/s; the fast network reaches " << Fixed(achieved / 1e9, 1)
                   << " (" << Fixed(100 * achieved / peak, 0) << "%)\n"
                   << "  peak memory of this process:    " << Fixed(usage.ru_maxrss / 1024.0, 0)
                   << " MB\n";
       }});
}

}  // namespace poise::cli
