// Rig clips as BVH files: what `poise retarget` and `poise generate` write and
// what every BVH tool reads.
//
// The file is Y up like every BVH (the axis conversion of rotation.h is undone
// on the way out), joints in rig order with the rig's names, Hips with six
// channels (Xposition Yposition Zposition Zrotation Xrotation Yrotation), the
// other joints with three (Zrotation Xrotation Yrotation), End Sites on Head,
// LeftHand, RightHand, LeftFoot and RightFoot holding their end points, 30 fps.
#pragma once

#include "poise/io/bvh.h"
#include "poise/io/units.h"
#include "poise/rig/rig.h"

namespace poise {

// `unit` is the length unit of the file (cm by default in the CLI).
BvhDocument RigClipToBvh(const RigClip& clip, LengthUnit unit);

// True when `doc` has exactly the rig's joints, names and hierarchy.
bool IsRigDocument(const BvhDocument& doc);

// Loads a rig document without retargeting (exact up to the file's digits).
// `unit` is the file's length unit. Poses are at the file's frame rate;
// resample them to 30 fps when it differs.
RigClip RigClipFromBvh(const BvhDocument& doc, LengthUnit unit);

}  // namespace poise
