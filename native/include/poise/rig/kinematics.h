// Forward kinematics on the rig.
//
// Global rotation G[j] = G[parent] * local[j] (Hips: local[Hips]);
// joint position  p[j] = p[parent] + G[parent] * offsets[j]
//                 (Hips: p = root_position);
// tail position   t[j] = p[j] + G[j] * TailOffset(j).
// All in metres, Blender world (Z up).
//
// The iterative version is a single forward loop because RigParent(j) < j for
// every joint (checked by the rig tests). ForwardKinematicsRecursive walks the
// tree from the root and is kept as the independent test oracle.
#pragma once

#include <array>

#include "poise/rig/rig.h"

namespace poise {

struct RigGlobalPose {
  std::array<Eigen::Quaterniond, kRigJointCount> rotations;  // joint -> world
  std::array<Eigen::Vector3d, kRigJointCount> joint_positions;
  std::array<Eigen::Vector3d, kRigJointCount> tail_positions;
};

// Writes the world rotations and positions of `pose` into `out`.
void ForwardKinematics(const RigSkeleton& skeleton, const RigPose& pose, RigGlobalPose* out);
RigGlobalPose ForwardKinematics(const RigSkeleton& skeleton, const RigPose& pose);
// The posed track of a clip: ForwardKinematics of every frame, computed once
// by whoever needs several measures of the same motion (bake.h).
std::vector<RigGlobalPose> PosedTrack(const RigClip& clip);

// The lowest point of a foot (kLeftFoot or kRightFoot): the lower of its
// joint (the ankle) and its tail (the toe tip). Code that follows that point
// over frames asks which one it is, then reads the same point in each frame.
enum class FootPoint { kAnkle, kToe };
FootPoint LowestFootPoint(const RigGlobalPose& pose, int foot);
const Eigen::Vector3d& FootPointPosition(const RigGlobalPose& pose, int foot, FootPoint point);
// Height above z = 0 of the lowest point of a foot.
double LowestFootPointHeight(const RigGlobalPose& pose, int foot);

// Heading of a Hips world rotation on the floor: the yaw (radians, about Z)
// of its forward axis, 0 when it faces -Y as the rig rests, pi/2 facing +X.
double HeadingOf(const Eigen::Quaterniond& hips);

// Same result, computed by recursion over the children of each joint.
RigGlobalPose ForwardKinematicsRecursive(const RigSkeleton& skeleton, const RigPose& pose);

}  // namespace poise
