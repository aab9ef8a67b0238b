// The runtime's promise: once a generator (or a workspace) is made, a step
// allocates nothing. Counted by replacing the global operator new in this
// test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "poise/motion/motion_generator.h"
#include "poise/net/network_runtime.h"
#include "poise_test_paths.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace poise {
namespace {

TEST(NoAllocation, NeitherTheIncrementalNetworkNorAGenerationStepAllocates) {
  const auto model = Model::Load(POISE_SHIPPED_MODEL);
  std::vector<Eigen::Vector3d> com;
  for (int f = 0; f < 400; ++f) com.push_back({0.01 * f, -0.03 * f, 0.93});
  const ControlPath control = MakeControlPath(*model, com);
  MotionGenerator generator(model);
  generator.ResetStanding(com.front());
  for (int f = 0; f < 200; ++f) generator.Step(control, f);  // warm: the cache built
  const long before_steps = allocations.load();
  for (int f = 200; f < 400; ++f) generator.Step(control, f);
  EXPECT_EQ(allocations.load() - before_steps, 0) << "allocations in 200 generation steps";

  HistoryWindow window(model->layout());
  NetworkWorkspace workspace(model->runtime());
  std::vector<float> inputs(model->layout().com_size()), out(model->layout().output_size());
  for (int k = 0; k < model->history(); ++k) window.Push(generator.pose());
  model->runtime().Run(window, BodyFrame{}, inputs.data(), out.data(), &workspace);
  const long before_runs = allocations.load();
  for (int k = 0; k < 300; ++k) {  // past the 2H compaction of the cache
    window.Push(generator.pose());
    model->runtime().Run(window, BodyFrame{}, inputs.data(), out.data(), &workspace);
  }
  EXPECT_EQ(allocations.load() - before_runs, 0) << "allocations in 300 network runs";
  EXPECT_GT(before_runs, 0) << "the counter counts";
}

}  // namespace
}  // namespace poise
