// The pose network without LibTorch: what a bake runs.
//
// Split the ozz / Pinocchio way:
//  - PoseNetworkRuntime: immutable, built once per Model (model.h runtime()):
//    the weights rearranged for the kernels (transposed, split into the
//    frame-independent and frame-dependent input channels);
//  - NetworkWorkspace: caller-owned, one per generator (never shared between
//    threads): every buffer a step needs, allocated when it is made, and the
//    cache of the incremental step;
//  - Run: checks that the workspace fits (throws std::invalid_argument), then
//    computes without allocating.
//
// Two ways to run, the same numbers (tested against each other and against
// LibTorch's PoseNetwork, within 1e-4):
//  - Run(history, control): the whole network on raw features [H][P] (oldest
//    first, already in the body frame, as EncodePose writes them);
//  - Run(window, frame, control): incremental. From one step to the next the
//    window shifts by one pose, and the local joint rotations (all channels
//    but the root and the Hips) do not depend on the body frame. So the first
//    convolution's contribution from those channels is cached per output
//    column (as long as the poses stay in the window) and one new column is
//    computed per new pose; only the root and Hips channels (6 or 9 of 48 or
//    93) are convolved in full each step. The second and third convolutions
//    and the fully connected layers are recomputed: their inputs change every
//    step, because the body frame does (and the max-pooling pairs alternate).
//
// Inputs and outputs are raw: normalisation (the model's norm.* tensors) is
// applied inside.
#pragma once

#include <cstdint>
#include <vector>

#include "poise/net/history_window.h"
#include "poise/net/model.h"

namespace poise {

class PoseNetworkRuntime;

class NetworkWorkspace {
 public:
  explicit NetworkWorkspace(const PoseNetworkRuntime& runtime);
  // Forget the incremental cache (the next incremental Run recomputes it).
  void Invalidate() { cached_epoch_ = ~uint64_t{0}; }

 private:
  friend class PoseNetworkRuntime;
  const PoseNetworkRuntime* runtime_;
  // Normalised local features and their first-convolution contributions, one
  // row per pose / output column, in a buffer of 2H rows that is compacted
  // when full (the window's last H poses always contiguous).
  std::vector<float> local_, local_columns_;
  int rows_ = 0;  // rows of local_ in use; the window's poses are the last H
  uint64_t cached_epoch_ = ~uint64_t{0}, cached_pushed_ = 0;
  std::vector<float> dependent_, conv0_, pool0_, conv1_, pool1_, conv2_, features_, hidden_;
  std::vector<float> full_local_;  // Run(history): the history's local channels
};

class PoseNetworkRuntime {
 public:
  // Prepares the model's network (its tensors must be as ExpectedTensors).
  explicit PoseNetworkRuntime(const Model& model);

  const FeatureLayout& layout() const { return layout_; }
  const NetworkShape& shape() const { return shape_; }

  // The whole network: history [H][P] raw features in the body frame,
  // control [C] raw -> out [O] raw.
  void Run(const float* history, const float* control, float* out,
           NetworkWorkspace* workspace) const;
  // Incremental: the window's H poses (it must be full) seen from `frame`.
  void Run(const HistoryWindow& window, const BodyFrame& frame, const float* control, float* out,
           NetworkWorkspace* workspace) const;

  // Multiply-adds of one step: the whole network, and the incremental step
  // once the cache is warm (one new pose).
  int64_t MultiplyAddsFull() const;
  int64_t MultiplyAddsIncremental() const;
  // The instruction set the kernels run with on this CPU ("AVX-512",
  // "AVX2+FMA", "x86-64 (SSE2)"; "portable" on other CPUs).
  static const char* Instructions();

 private:
  void Validate(const NetworkWorkspace& workspace) const;
  // From the first convolution's output columns (in workspace->conv0_, bias
  // included) to the raw outputs.
  void RunTrunk(const float* control, float* out, NetworkWorkspace* workspace) const;
  // One output column of the first convolution's local part, for the K
  // normalised local rows starting at `rows`.
  void LocalColumn(const float* rows, float* column) const;
  void NormaliseLocal(const float* pose_features, float* out) const;

  FeatureLayout layout_;
  NetworkShape shape_;
  std::vector<int> local_channels_, dependent_channels_;
  // Transposed weights, [inputs][outputs]: row i is what input i adds to
  // every output. Windows of K frame-major rows are contiguous inputs.
  std::vector<float> conv0_local_, conv0_dependent_, conv1_, conv2_, fc0_, fc1_;
  std::vector<float> conv0_bias_, conv1_bias_, conv2_bias_, fc0_bias_, fc1_bias_;
  std::vector<float> pose_mean_, pose_inv_std_, com_mean_, com_inv_std_, out_mean_, out_std_;
};

}  // namespace poise
