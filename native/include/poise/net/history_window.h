// The last H poses a network reads, kept the way it reads them.
//
// A pose's features in a body frame (pose_features.h) are of two kinds: the
// local joint rotations, the same in every frame, and the root and the Hips
// (FrameDependentChannels), which must be re-expressed in the body frame of
// every step. A window encodes each pose once, when it is pushed (its
// features in the identity frame), and re-expresses only the root and the
// Hips on demand. It is a ring: pushing allocates nothing once H poses are
// held, and the oldest pose drops out.
//
// pushed() counts every pose ever pushed and epoch() every Clear(), so a
// cache built from the window (network_runtime.h) can tell which poses are
// new since it last looked.
#pragma once

#include <cstdint>
#include <vector>

#include "poise/net/pose_features.h"
#include "poise/rig/rig.h"

namespace poise {

class HistoryWindow {
 public:
  explicit HistoryWindow(const FeatureLayout& layout);

  const FeatureLayout& layout() const { return layout_; }
  int capacity() const { return layout_.history; }  // H
  int size() const { return size_; }                // poses held, <= H
  bool full() const { return size_ == capacity(); }

  void Clear();
  // Appends a pose (world, metres); the oldest drops out once H are held.
  void Push(const RigPose& pose);

  // Pose k, 0 the oldest held, size() - 1 the newest.
  const RigPose& pose(int k) const { return poses_[Slot(k)]; }
  const RigPose& back() const { return pose(size_ - 1); }
  // Its features in the identity frame (pose_size() values).
  const float* world_features(int k) const {
    return world_features_.data() + static_cast<size_t>(Slot(k)) * layout_.pose_size();
  }

  // All held poses' features in `frame`, oldest first: out[size()][pose_size()],
  // the numbers EncodePose(layout, pose(k), frame) writes.
  void Encode(const BodyFrame& frame, float* out) const;
  // Only the frame-dependent channels: out[size()][FrameDependentChannels().size()].
  void EncodeFrameDependent(const BodyFrame& frame, float* out) const;

  uint64_t pushed() const { return pushed_; }
  uint64_t epoch() const { return epoch_; }

 private:
  int Slot(int k) const { return (start_ + k) % capacity(); }
  FeatureLayout layout_;
  std::vector<RigPose> poses_;         // ring of H
  std::vector<float> world_features_;  // ring of H * pose_size
  int start_ = 0, size_ = 0;
  uint64_t pushed_ = 0, epoch_ = 0;
};

}  // namespace poise
