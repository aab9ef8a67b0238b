// A BVH skeleton as the target of a bake (issue 20's `poise generate
// --target SKELETON.bvh`): the motion written on the file's own joints, rest
// pose, channels and units, for game and DCC pipelines outside Blender.
//
// Reading (ReadTargetBvh): the file's skeleton in its rest pose (every
// channel zero) becomes a TargetSkeleton (target_skeleton.h: metres,
// Blender's Z-up axes), its unit guessed from the legs as the BVH reader does
// (units.h) unless given, and its bone map detected (target_map.h) or read
// from a JSON map, the format of the reader's --map and of the add-on's
// presets ({"joints": {"Hips": "pelvis", ...}, "tails": {"Head": "head/end"}};
// a value may list candidates, the first the file has is taken).
//
// Writing (TargetMotionToBvh): per frame and joint, the local rotation in the
// file's axes, as Euler angles in the joint's own CHANNELS order, and the
// positions:
//  - a root's position channels hold its world position (file units and
//    axes), the convention of Blender's importer and of most exporters, or
//    that position less the root's OFFSET when the file's own motion reads
//    that way (iClone's CC3 exports; found as the BVH reader finds it,
//    retarget.h); the OFFSETs and End Sites are the file's own;
//  - a joint below the root with position channels gets its offset from its
//    parent in the motion (its OFFSET when it is rigid);
//  - when the mapped Hips joint has no position channels (a `root` joint
//    above it carries the motion), the nearest joint above it that has some
//    is moved so that the Hips land where the motion puts them.
// Written at 30 fps. A joint with 1 or 2 rotation channels gets the angles of
// its rotation about those axes only (a note names it); a joint with none
// keeps its rest.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "poise/io/bvh.h"
#include "poise/io/source_skeleton.h"
#include "poise/io/units.h"
#include "poise/target/target_map.h"
#include "poise/target/target_retarget.h"
#include "poise/target/target_skeleton.h"

namespace poise {

struct TargetBvh {
  std::string path;
  BvhDocument document;  // the file as read (its MOTION is not used)
  double metres_per_unit = 0.01;
  std::string unit_reason;  // "given" or the guess's sentence
  RootPositionMode root_mode = RootPositionMode::kAbsolute;
  std::string root_reason;
  TargetSkeleton skeleton;  // bone b is joint b of the document
  TargetMap map;
};

// Throws BvhError (the file), JointMapError (the map file) or
// std::invalid_argument (a map that cannot be baked, CheckTargetMap's
// sentence), each naming the file.
TargetBvh ReadTargetBvh(const std::string& path, const std::string& map_path = "",
                        std::optional<LengthUnit> units = std::nullopt);

// The motion (RetargetToTarget on target.skeleton and target.map) as a BVH
// document on the target's joints. `notes` (optional) receives what could
// not be written exactly. Throws std::invalid_argument when no joint at or
// above the Hips has position channels (the file cannot hold root motion).
BvhDocument TargetMotionToBvh(const TargetBvh& target, const TargetMotion& motion,
                              std::vector<std::string>* notes = nullptr);

}  // namespace poise
