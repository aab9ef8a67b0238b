// Which bone of a target skeleton (target_skeleton.h) stands for each of the
// rig's 15 joints.
//
// DetectTargetMap runs the BVH reader's heuristics (joint_map.h: family
// names, side markers, synonyms, the chest where the neck and shoulders
// branch) on the skeleton's bones, then applies the hierarchy: the hips are
// the bone where the two legs and the spine meet, so a `root` bone above them
// is not taken for the hips. Rig joints nothing fits are left unmapped (-1):
// the add-on shows them as missing rows for the user to fill in.
//
// CheckTargetMap says what is wrong with a map before anything is baked: a
// rig joint without a bone, a bone used twice, a bone that is not below the
// bone of its rig parent. Its messages name the joint and the bone.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "poise/rig.h"
#include "poise/target_skeleton.h"

namespace poise {

// A point of the target skeleton: a bone's head, or its tail.
struct TargetPoint {
  int bone = -1;  // -1: the mapped bone's own tail
  bool tail = false;
};

struct TargetMap {
  std::array<int, kRigJointCount> bones;  // target bone of each rig joint, -1: none
  // The end points of Head, LeftHand, RightHand, LeftFoot and RightFoot (the
  // top of the head, the hand tip, the toe tip); unused for chain joints,
  // whose end is their child joint's bone.
  std::array<TargetPoint, kRigJointCount> ends;
  std::string family;              // as joint_map.h names it, or "user"
  std::vector<std::string> notes;  // what was guessed

  TargetMap() { bones.fill(-1); }
};

TargetMap DetectTargetMap(const TargetSkeleton& skeleton);

// "" when the map can be baked, else one sentence naming the rig joint, the
// bone and what to do.
std::string CheckTargetMap(const TargetSkeleton& skeleton, const TargetMap& map);

// The reference position of rig joint j's end point on the target.
Eigen::Vector3d TargetEndPoint(const TargetSkeleton& skeleton, const TargetMap& map, int joint);

}  // namespace poise
