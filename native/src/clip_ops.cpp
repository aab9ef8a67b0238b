#include "poise/clip_ops.h"

#include <algorithm>

#include "poise/kinematics.h"

namespace poise {

std::vector<double> LowestFootHeights(const RigClip& clip) {
  std::vector<double> heights;
  heights.reserve(clip.poses.size());
  RigGlobalPose g;
  for (const RigPose& pose : clip.poses) {
    ForwardKinematics(clip.skeleton, pose, &g);
    double low = INFINITY;
    for (int foot : {kLeftFoot, kRightFoot}) {
      low = std::min({low, g.joint_positions[foot].z(), g.tail_positions[foot].z()});
    }
    heights.push_back(low);
  }
  return heights;
}

double FloorHeight(const RigClip& clip) {
  std::vector<double> h = LowestFootHeights(clip);
  if (h.empty()) return 0;
  const size_t k = h.size() / 20;  // 5th percentile
  std::nth_element(h.begin(), h.begin() + k, h.end());
  return h[k];
}

void PutOnFloor(RigClip* clip) {
  const double floor = FloorHeight(*clip);
  for (RigPose& pose : clip->poses) pose.root_position.z() -= floor;
}

RigClip MirrorClip(const RigClip& clip) {
  auto mirror_vector = [](const Eigen::Vector3d& v) { return Eigen::Vector3d(-v.x(), v.y(), v.z()); };
  // Reflection x -> -x maps a rotation (w, x, y, z) to (w, x, -y, -z).
  auto mirror_rotation = [](const Eigen::Quaterniond& q) {
    return Eigen::Quaterniond(q.w(), q.x(), -q.y(), -q.z());
  };
  RigClip out;
  for (int j = 0; j < kRigJointCount; ++j) {
    out.skeleton.offsets[RigMirror(j)] = mirror_vector(clip.skeleton.offsets[j]);
    out.skeleton.end_offsets[RigMirror(j)] = mirror_vector(clip.skeleton.end_offsets[j]);
  }
  out.poses.resize(clip.poses.size());
  for (size_t f = 0; f < clip.poses.size(); ++f) {
    out.poses[f].root_position = mirror_vector(clip.poses[f].root_position);
    for (int j = 0; j < kRigJointCount; ++j) {
      out.poses[f].local_rotations[RigMirror(j)] = mirror_rotation(clip.poses[f].local_rotations[j]);
    }
  }
  return out;
}

}  // namespace poise
