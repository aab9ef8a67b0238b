#include "poise/resample.h"

#include <cmath>

namespace poise {

RigPose InterpolatePose(const RigPose& a, const RigPose& b, double t) {
  RigPose out;
  out.root_position = (1.0 - t) * a.root_position + t * b.root_position;
  for (int j = 0; j < kRigJointCount; ++j) {
    // Eigen's slerp takes the shorter arc.
    out.local_rotations[j] = a.local_rotations[j].slerp(t, b.local_rotations[j]).normalized();
  }
  return out;
}

std::vector<RigPose> ResamplePoses(const std::vector<RigPose>& poses, double from_fps,
                                   double to_fps) {
  if (poses.empty()) return {};
  // Frame times are written rounded (0.0333333 s): rates within 0.01% are equal.
  if (std::abs(from_fps - to_fps) < 1e-4 * to_fps) return poses;
  const double last = static_cast<double>(poses.size() - 1);
  const int count = static_cast<int>(std::floor(last * to_fps / from_fps + 1e-6)) + 1;
  std::vector<RigPose> out;
  out.reserve(count);
  for (int k = 0; k < count; ++k) {
    const double u = std::min(last, k * from_fps / to_fps);
    const int i = static_cast<int>(std::floor(u));
    const double t = u - i;
    out.push_back(i + 1 < static_cast<int>(poses.size())
                      ? InterpolatePose(poses[i], poses[i + 1], t)
                      : poses[i]);
  }
  return out;
}

}  // namespace poise
