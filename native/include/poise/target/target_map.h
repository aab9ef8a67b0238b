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

#include "poise/rig/rig.h"
#include "poise/target/target_skeleton.h"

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

// The map in a JSON file, the add-on's format (target_map.py, its presets):
//   {"joints": {"Hips": "pelvis", "LeftArm": "upperarm_l", ...},
//    "tails":  {"Head": "head/end", "LeftFoot": "ball_l"}}
// Bone names are exact; "BONE/end" is the bone's tail; a value may be a list
// of candidates, the first the skeleton has is taken (the shipped presets
// list several). Rig joints the file leaves out are detected
// (DetectTargetMap) and a note says which. Throws std::invalid_argument
// naming the file, the key and what is wrong: unreadable file or JSON, a key
// that is not a rig joint (or takes no tail), a bone the skeleton lacks.
TargetMap ReadTargetMap(const TargetSkeleton& skeleton, const std::string& path);

// "" when the map can be baked, else one sentence naming the rig joint, the
// bone and what to do.
std::string CheckTargetMap(const TargetSkeleton& skeleton, const TargetMap& map);

// The reference position of rig joint j's end point on the target.
Eigen::Vector3d TargetEndPoint(const TargetSkeleton& skeleton, const TargetMap& map, int joint);

}  // namespace poise
