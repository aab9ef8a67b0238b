#include "poise/rig/kinematics.h"

#include <algorithm>
#include <cmath>

namespace poise {

void ForwardKinematics(const RigSkeleton& skeleton, const RigPose& pose, RigGlobalPose* out) {
  for (int j = 0; j < kRigJointCount; ++j) {
    const int parent = RigParent(j);
    if (parent < 0) {
      out->rotations[j] = pose.local_rotations[j];
      out->joint_positions[j] = pose.root_position;
    } else {
      // parent < j, so the parent's globals are already final.
      out->rotations[j] = out->rotations[parent] * pose.local_rotations[j];
      out->joint_positions[j] =
          out->joint_positions[parent] + out->rotations[parent] * skeleton.offsets[j];
    }
  }
  for (int j = 0; j < kRigJointCount; ++j) {
    out->tail_positions[j] = out->joint_positions[j] + out->rotations[j] * skeleton.TailOffset(j);
  }
}

RigGlobalPose ForwardKinematics(const RigSkeleton& skeleton, const RigPose& pose) {
  RigGlobalPose out;
  ForwardKinematics(skeleton, pose, &out);
  return out;
}

std::vector<RigGlobalPose> PosedTrack(const RigClip& clip) {
  std::vector<RigGlobalPose> posed(clip.poses.size());
  for (size_t f = 0; f < posed.size(); ++f)
    ForwardKinematics(clip.skeleton, clip.poses[f], &posed[f]);
  return posed;
}

namespace {

void Visit(const RigSkeleton& skeleton, const RigPose& pose, int joint,
           const Eigen::Quaterniond& parent_rotation, const Eigen::Vector3d& position,
           RigGlobalPose* out) {
  const Eigen::Quaterniond rotation = parent_rotation * pose.local_rotations[joint];
  out->rotations[joint] = rotation;
  out->joint_positions[joint] = position;
  out->tail_positions[joint] = position + rotation * skeleton.TailOffset(joint);
  for (int child = 0; child < kRigJointCount; ++child) {
    if (RigParent(child) == joint) {
      Visit(skeleton, pose, child, rotation, position + rotation * skeleton.offsets[child], out);
    }
  }
}

}  // namespace

RigGlobalPose ForwardKinematicsRecursive(const RigSkeleton& skeleton, const RigPose& pose) {
  RigGlobalPose out;
  Visit(skeleton, pose, kHips, Eigen::Quaterniond::Identity(), pose.root_position, &out);
  return out;
}

FootPoint LowestFootPoint(const RigGlobalPose& pose, int foot) {
  return pose.tail_positions[foot].z() < pose.joint_positions[foot].z() ? FootPoint::kToe
                                                                        : FootPoint::kAnkle;
}

const Eigen::Vector3d& FootPointPosition(const RigGlobalPose& pose, int foot, FootPoint point) {
  return point == FootPoint::kToe ? pose.tail_positions[foot] : pose.joint_positions[foot];
}

double HeadingOf(const Eigen::Quaterniond& hips) {
  const Eigen::Vector3d forward = hips * Eigen::Vector3d(0, -1, 0);
  // Rz(yaw) * (0, -1, 0) = (sin yaw, -cos yaw, 0).
  if (std::hypot(forward.x(), forward.y()) < 1e-9) return 0;
  return std::atan2(forward.x(), -forward.y());
}

double LowestFootPointHeight(const RigGlobalPose& pose, int foot) {
  return FootPointPosition(pose, foot, LowestFootPoint(pose, foot)).z();
}

}  // namespace poise
