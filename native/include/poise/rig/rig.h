// The 15-joint rig of Park et al. 2020 ("Motion generation using Center of
// Mass"), which every clip is retargeted onto and every model predicts.
//
// Units and axes, everywhere in the rig: metres, Blender's world (Z up,
// right-handed; a character at rest faces -Y with its left side towards +X).
//
// Joint order is fixed (it is also the order of a written rig BVH and of a
// model's outputs) and lists every parent before its children:
//
//   Hips (root) -> Spine -> Head
//                  Spine -> LeftArm  -> LeftForeArm  -> LeftHand
//                  Spine -> RightArm -> RightForeArm -> RightHand
//   Hips -> LeftUpLeg  -> LeftLeg  -> LeftFoot
//   Hips -> RightUpLeg -> RightLeg -> RightFoot
//
// Every joint has a *tail*: the child joint for chain joints (Hips -> Spine,
// Spine -> Head, Arm -> ForeArm -> Hand, UpLeg -> Leg -> Foot) and an end
// point for Head, Hands and Feet (top of the head, hand tip, toe tip). A bone
// is the segment joint -> tail.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string_view>
#include <vector>

namespace poise {

inline constexpr int kRigJointCount = 15;

enum RigJoint : int {
  kHips = 0,
  kSpine,
  kHead,
  kLeftArm,
  kLeftForeArm,
  kLeftHand,
  kRightArm,
  kRightForeArm,
  kRightHand,
  kLeftUpLeg,
  kLeftLeg,
  kLeftFoot,
  kRightUpLeg,
  kRightLeg,
  kRightFoot,
};

// Joint names as written in rig BVH files and used as Blender bone names.
const char* RigJointName(int joint);
// The joint called `name` (exact, case-sensitive), or -1.
int FindRigJoint(std::string_view name);
// Parent of `joint`, -1 for Hips. Always parent < joint.
int RigParent(int joint);
// The chain child whose joint is this joint's tail, or -1 for the end joints
// (Head, LeftHand, RightHand, LeftFoot, RightFoot) whose tail is an end point.
int RigTailChild(int joint);
// The mirror image joint (LeftArm <-> RightArm, ...); itself for the centre.
int RigMirror(int joint);

// Mass of each body part, Table 1 of the paper (arbitrary units, total 62):
// Hips 10, Spine 20, Head 5, Arm 2, ForeArm 1.5, Hand 0.5, UpLeg 5, Leg 4,
// Foot 0.5.
double RigMass(int joint);
double RigTotalMass();

// The rig's constant description: bone offsets at rest.
//
// At rest every local rotation is the identity, so every joint frame is
// parallel to the world frame; `offsets` are therefore also world-space
// vectors in the rest pose.
struct RigSkeleton {
  // offsets[j]: position of joint j in its parent's frame, metres. For Hips it
  // is the rest position of the root in the world (only used for display).
  std::array<Eigen::Vector3d, kRigJointCount> offsets;
  // end_offsets[j]: the end point of an end joint in its own frame, metres.
  // Zero and unused for chain joints (their tail is offsets[child]).
  std::array<Eigen::Vector3d, kRigJointCount> end_offsets;

  RigSkeleton();
  // The tail of `joint` in the joint's own frame.
  Eigen::Vector3d TailOffset(int joint) const;
  // Length of the bone joint -> tail, metres.
  double BoneLength(int joint) const;
  // True when every offset is finite.
  bool IsFinite() const;
};

// A default adult rig (hips 0.95 m above the floor, T-pose), for tests and for
// the standing start when nothing better is known.
RigSkeleton DefaultRigSkeleton();

// One frame of rig animation.
struct RigPose {
  // World position of the Hips joint, metres.
  Eigen::Vector3d root_position{0, 0, 0};
  // Rotation of each joint relative to its parent (Hips: relative to the
  // world). Unit quaternions; identity everywhere is the rest pose.
  std::array<Eigen::Quaterniond, kRigJointCount> local_rotations;

  RigPose();
};

// A clip on the rig: always 30 frames per second inside the core.
struct RigClip {
  static constexpr double kFps = 30.0;
  RigSkeleton skeleton;
  std::vector<RigPose> poses;

  int frame_count() const { return static_cast<int>(poses.size()); }
};

}  // namespace poise
