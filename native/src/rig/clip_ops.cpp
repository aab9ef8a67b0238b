#include "poise/rig/clip_ops.h"

#include <algorithm>
#include <cmath>

#include "poise/rig/kinematics.h"

namespace poise {

std::vector<double> LowestFootHeights(const RigClip& clip) {
  std::vector<double> heights;
  heights.reserve(clip.poses.size());
  RigGlobalPose g;
  for (const RigPose& pose : clip.poses) {
    ForwardKinematics(clip.skeleton, pose, &g);
    double low = INFINITY;
    for (int foot : {kLeftFoot, kRightFoot}) {
      low = std::min(low, LowestFootPointHeight(g, foot));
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

RigPose WithoutTwist(const RigSkeleton& skeleton, const RigPose& pose) {
  const RigGlobalPose g = ForwardKinematics(skeleton, pose);
  std::array<Eigen::Quaterniond, kRigJointCount> world = g.rotations;
  RigPose out = pose;
  for (int j = 0; j < kRigJointCount; ++j) {
    const int parent = RigParent(j);
    if (j == kHips || j == kSpine) continue;
    // At rest every frame is the world's, so the rest bone is TailOffset(j).
    const Eigen::Vector3d rest_bone = world[parent] * skeleton.TailOffset(j);
    const Eigen::Vector3d bone = g.tail_positions[j] - g.joint_positions[j];
    world[j] = (Eigen::Quaterniond::FromTwoVectors(rest_bone, bone) * world[parent]).normalized();
    out.local_rotations[j] = (world[parent].conjugate() * world[j]).normalized();
  }
  return out;
}

RigClip WithoutTwist(const RigClip& clip) {
  RigClip out;
  out.skeleton = clip.skeleton;
  out.poses.reserve(clip.poses.size());
  for (const RigPose& pose : clip.poses) out.poses.push_back(WithoutTwist(clip.skeleton, pose));
  // Keep quaternion signs continuous in time.
  for (size_t f = 1; f < out.poses.size(); ++f) {
    for (int j = 0; j < kRigJointCount; ++j) {
      auto& q = out.poses[f].local_rotations[j];
      if (q.coeffs().dot(out.poses[f - 1].local_rotations[j].coeffs()) < 0) q.coeffs() *= -1;
    }
  }
  return out;
}

double LegLength(const RigSkeleton& s) {
  return 0.5 * (s.offsets[kLeftLeg].norm() + s.offsets[kLeftFoot].norm() +
                s.offsets[kRightLeg].norm() + s.offsets[kRightFoot].norm());
}

RigClip ConformToSkeleton(const RigClip& clip, const RigSkeleton& skeleton) {
  RigClip out;
  out.skeleton = skeleton;
  out.poses = clip.poses;
  const double from = LegLength(clip.skeleton), to = LegLength(skeleton);
  if (out.poses.empty() || !(from > 1e-6) || !(to > 1e-6)) return out;
  const double scale = to / from;
  const Eigen::Vector3d start = clip.poses.front().root_position;
  for (RigPose& pose : out.poses) {
    Eigen::Vector3d& r = pose.root_position;
    r.x() = start.x() + scale * (r.x() - start.x());
    r.y() = start.y() + scale * (r.y() - start.y());
    r.z() *= scale;
  }
  PutOnFloor(&out);
  return out;
}

RigClip SmoothClip(const RigClip& clip, double sigma_frames) {
  if (!(sigma_frames > 0) || clip.poses.size() < 3) return clip;
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma_frames)));
  std::vector<double> kernel(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) {
    kernel[k + radius] = std::exp(-0.5 * k * k / (sigma_frames * sigma_frames));
  }
  const int n = clip.frame_count();
  RigClip out;
  out.skeleton = clip.skeleton;
  out.poses.resize(n);
  for (int f = 0; f < n; ++f) {
    const int lo = std::max(0, f - radius), hi = std::min(n - 1, f + radius);
    // Symmetric weights at the ends too (the window shrinks to the nearer
    // end), so that a linear path stays linear up to the last frame.
    const int reach = std::min(f - lo, hi - f);
    Eigen::Vector3d root = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector4d, kRigJointCount> sums;
    for (auto& q : sums) q.setZero();
    double total = 0;
    for (int i = f - reach; i <= f + reach; ++i) {
      const double w = kernel[i - f + radius];
      total += w;
      root += w * clip.poses[i].root_position;
      for (int j = 0; j < kRigJointCount; ++j) {
        Eigen::Vector4d q = clip.poses[i].local_rotations[j].coeffs();
        if (q.dot(clip.poses[f].local_rotations[j].coeffs()) < 0) q = -q;
        sums[j] += w * q;
      }
    }
    out.poses[f].root_position = root / total;
    for (int j = 0; j < kRigJointCount; ++j) {
      Eigen::Quaterniond q;
      q.coeffs() = sums[j].normalized();
      out.poses[f].local_rotations[j] = q;
    }
  }
  return out;
}

namespace {

Eigen::Vector3d MirrorVector(const Eigen::Vector3d& v) { return {-v.x(), v.y(), v.z()}; }

}  // namespace

RigSkeleton MirrorSkeleton(const RigSkeleton& skeleton) {
  RigSkeleton out;
  for (int j = 0; j < kRigJointCount; ++j) {
    out.offsets[RigMirror(j)] = MirrorVector(skeleton.offsets[j]);
    out.end_offsets[RigMirror(j)] = MirrorVector(skeleton.end_offsets[j]);
  }
  return out;
}

RigClip MirrorClip(const RigClip& clip) {
  // Reflection x -> -x maps a rotation (w, x, y, z) to (w, x, -y, -z).
  auto mirror_rotation = [](const Eigen::Quaterniond& q) {
    return Eigen::Quaterniond(q.w(), q.x(), -q.y(), -q.z());
  };
  RigClip out;
  out.skeleton = MirrorSkeleton(clip.skeleton);
  out.poses.resize(clip.poses.size());
  for (size_t f = 0; f < clip.poses.size(); ++f) {
    out.poses[f].root_position = MirrorVector(clip.poses[f].root_position);
    for (int j = 0; j < kRigJointCount; ++j) {
      out.poses[f].local_rotations[RigMirror(j)] =
          mirror_rotation(clip.poses[f].local_rotations[j]);
    }
  }
  return out;
}

}  // namespace poise
