#include "poise/net/history_window.h"

#include <stdexcept>

namespace poise {

HistoryWindow::HistoryWindow(const FeatureLayout& layout) : layout_(layout) {
  if (layout.history < 1) throw std::invalid_argument("a history window needs H >= 1 frames");
  poses_.resize(layout.history);
  world_features_.resize(static_cast<size_t>(layout.history) * layout.pose_size());
}

void HistoryWindow::Clear() {
  start_ = size_ = 0;
  ++epoch_;
}

void HistoryWindow::Push(const RigPose& pose) {
  int slot;
  if (size_ < capacity()) {
    slot = Slot(size_++);
  } else {
    slot = start_;  // overwrite the oldest
    start_ = (start_ + 1) % capacity();
  }
  poses_[slot] = pose;
  EncodePose(layout_, pose, BodyFrame{},
             world_features_.data() + static_cast<size_t>(slot) * layout_.pose_size());
  ++pushed_;
}

void HistoryWindow::Encode(const BodyFrame& frame, float* out) const {
  const int p = layout_.pose_size();
  for (int k = 0; k < size_; ++k) {
    const RigPose& q = pose(k);
    FeaturesInFrame(layout_, world_features(k), q.root_position, q.local_rotations[kHips], frame,
                    out + static_cast<size_t>(k) * p);
  }
}

void HistoryWindow::EncodeFrameDependent(const BodyFrame& frame, float* out) const {
  const int d = static_cast<int>(FrameDependentChannels(layout_).size());
  for (int k = 0; k < size_; ++k) {
    const RigPose& q = pose(k);
    poise::EncodeFrameDependent(layout_, q.root_position, q.local_rotations[kHips], frame,
                                out + k * d);
  }
}

}  // namespace poise
