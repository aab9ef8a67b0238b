#include "poise/motion/seam_blend.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

namespace poise {

void BlendFromSeed(const std::vector<RigPose>& seed, std::vector<RigPose>* poses, int frames) {
  if (seed.size() < 2 || poses->empty() || frames <= 0) return;
  const RigPose& last = seed.back();
  const RigPose& previous = seed[seed.size() - 2];
  const RigPose& first = poses->front();
  std::array<Eigen::Quaterniond, kRigJointCount> offset;
  for (int j = 0; j < kRigJointCount; ++j) {
    // Where the seed was going: its last rotation, turned on by its last step.
    const Eigen::Quaterniond step =
        last.local_rotations[j] * previous.local_rotations[j].conjugate();
    const Eigen::Quaterniond expected = (step * last.local_rotations[j]).normalized();
    Eigen::Quaterniond o = expected * first.local_rotations[j].conjugate();
    if (o.w() < 0) o.coeffs() = -o.coeffs();  // the short way round
    offset[j] = o.normalized();
  }
  const int n = std::min<int>(frames, static_cast<int>(poses->size()));
  for (int f = 0; f < n; ++f) {
    const double u = static_cast<double>(f) / frames;
    const double weight = 1 - u * u * (3 - 2 * u);
    RigPose& pose = (*poses)[f];
    for (int j = 0; j < kRigJointCount; ++j) {
      const Eigen::Quaterniond o = Eigen::Quaterniond::Identity().slerp(weight, offset[j]);
      pose.local_rotations[j] = (o * pose.local_rotations[j]).normalized();
    }
  }
}

}  // namespace poise
