#include "poise/measure/motion_metrics.h"

#include <algorithm>
#include <cmath>

#include "poise/rig/center_of_mass.h"
#include "poise/rig/clip_ops.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

std::vector<RigGlobalPose> AllGlobals(const RigClip& clip) {
  std::vector<RigGlobalPose> out(clip.poses.size());
  for (size_t f = 0; f < clip.poses.size(); ++f)
    ForwardKinematics(clip.skeleton, clip.poses[f], &out[f]);
  return out;
}

}  // namespace

double FootSkatingCmPerS(const RigClip& clip, double contact_height, double floor) {
  if (std::isnan(floor)) floor = FloorHeight(clip);
  const auto g = AllGlobals(clip);
  double sum = 0;
  long count = 0;
  for (size_t f = 1; f < g.size(); ++f) {
    for (int foot : {kLeftFoot, kRightFoot}) {
      // The lower of ankle and toe tip, the same point in both frames.
      const FootPoint point = LowestFootPoint(g[f], foot);
      const Eigen::Vector3d& now = FootPointPosition(g[f], foot, point);
      const Eigen::Vector3d& before = FootPointPosition(g[f - 1], foot, point);
      if (now.z() - floor > contact_height) continue;
      sum += std::hypot(now.x() - before.x(), now.y() - before.y()) * RigClip::kFps;
      ++count;
    }
  }
  return count ? 100.0 * sum / count : 0.0;
}

double MeanJerk(const RigClip& clip) {
  const auto g = AllGlobals(clip);
  if (g.size() < 4) return 0;
  const double fps3 = std::pow(RigClip::kFps, 3);
  double sum = 0;
  long count = 0;
  for (size_t f = 3; f < g.size(); ++f) {
    for (int j = 0; j < kRigJointCount; ++j) {
      const Eigen::Vector3d d3 = g[f].joint_positions[j] - 3 * g[f - 1].joint_positions[j] +
                                 3 * g[f - 2].joint_positions[j] - g[f - 3].joint_positions[j];
      sum += d3.norm() * fps3;
      ++count;
    }
  }
  return sum / count;
}

void ComTrackingError(const RigClip& clip, const std::vector<Eigen::Vector3d>& com_path,
                      double* out_mean, double* out_max) {
  ComTrackingError(CenterOfMassTrack(clip), com_path, out_mean, out_max);
}

void ComTrackingError(const std::vector<Eigen::Vector3d>& track,
                      const std::vector<Eigen::Vector3d>& com_path, double* out_mean,
                      double* out_max) {
  const size_t n = std::min(track.size(), com_path.size());
  double sum = 0, max = 0;
  for (size_t f = 0; f < n; ++f) {
    const double e = (track[f] - com_path[f]).norm();
    sum += e;
    max = std::max(max, e);
  }
  *out_mean = n ? sum / n : 0;
  *out_max = max;
}

PoseErrors ComparePoses(const RigClip& a, const RigClip& b) {
  PoseErrors e;
  const size_t n = std::min(a.poses.size(), b.poses.size());
  if (n == 0) return e;
  RigGlobalPose ga, gb;
  for (size_t f = 0; f < n; ++f) {
    ForwardKinematics(a.skeleton, a.poses[f], &ga);
    ForwardKinematics(b.skeleton, b.poses[f], &gb);
    for (int j = 0; j < kRigJointCount; ++j) {
      e.joint_angle_deg +=
          a.poses[f].local_rotations[j].angularDistance(b.poses[f].local_rotations[j]);
      e.position_cm += (ga.joint_positions[j] - gb.joint_positions[j]).norm();
      e.root_relative_cm += ((ga.joint_positions[j] - ga.joint_positions[kHips]) -
                             (gb.joint_positions[j] - gb.joint_positions[kHips]))
                                .norm();
    }
  }
  const double count = static_cast<double>(n) * kRigJointCount;
  e.joint_angle_deg *= 180.0 / M_PI / count;
  e.position_cm *= 100.0 / count;
  e.root_relative_cm *= 100.0 / count;
  return e;
}

}  // namespace poise
