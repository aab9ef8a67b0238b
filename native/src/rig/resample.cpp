#include "poise/rig/resample.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace poise {

int FrameCountOver(double seconds, double fps, FrameSpan span) {
  const double frames = seconds * fps;
  return 1 + static_cast<int>(span == FrameSpan::kWithin ? std::floor(frames + 1e-6)
                                                         : std::ceil(frames - 1e-6));
}

int FrameCountAt(int count, double from_fps, double to_fps, FrameSpan span) {
  if (count < 1) return 0;
  return FrameCountOver((count - 1) / from_fps, to_fps, span);
}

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
  const int count =
      FrameCountAt(static_cast<int>(poses.size()), from_fps, to_fps, FrameSpan::kWithin);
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

std::vector<RigPose> SamplePosesAt(const std::vector<RigPose>& poses,
                                   const std::vector<double>& times) {
  if (poses.empty()) throw std::invalid_argument("there are no poses to sample");
  const double last = static_cast<double>(poses.size() - 1);
  std::vector<RigPose> out;
  out.reserve(times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) {
      throw std::invalid_argument("sample time " + std::to_string(k) + " is not a finite number");
    }
    const double u = std::clamp(times[k], 0.0, last);
    const int i = static_cast<int>(std::floor(u));
    out.push_back(i + 1 < static_cast<int>(poses.size())
                      ? InterpolatePose(poses[i], poses[i + 1], u - i)
                      : poses[i]);
  }
  return out;
}

}  // namespace poise
