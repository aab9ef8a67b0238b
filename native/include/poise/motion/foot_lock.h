// Foot locking: while the model says a foot is planted, it stays where it
// landed (ankle position and foot orientation, so the toe stays too), with a
// two-bone leg IK; when the foot lifts, the correction fades out over a few
// frames instead of snapping.
#pragma once

#include <array>

#include "poise/rig/rig.h"

namespace poise {

class FootLock {
 public:
  // Contact probabilities above `on` plant a foot, below `off` release it.
  FootLock(double on = 0.6, double off = 0.4, int release_frames = 6)
      : on_(on), off_(off), release_frames_(release_frames) {}

  void Reset() { feet_ = {}; }
  // Adjusts the legs of `pose` (already at its final root) in place.
  void Apply(const RigSkeleton& skeleton, const Eigen::Vector2d& contacts, RigPose* pose);

 private:
  struct Foot {
    bool locked = false;
    Eigen::Vector3d ankle{0, 0, 0};
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // foot, world
    int release_left = 0;
    Eigen::Vector3d release_offset{0, 0, 0};
    Eigen::Quaterniond release_rotation = Eigen::Quaterniond::Identity();
  };
  double on_, off_;
  int release_frames_;
  std::array<Foot, 2> feet_;
};

}  // namespace poise
