// A bind pose in frame 0.
//
// iClone, Mixamo and Rokoko exports often write the skeleton's bind pose (a
// T-pose, its rotations all zero, often somewhere else) as the first frame of
// the motion. Taken as motion, the root teleports in one frame and a COM path
// extracted from it jumps by metres. The first frame is such a frame when the
// clip has at least 3 frames and either
//  - the root moves more than a quarter of the skeleton's size from frame 0
//    to frame 1 and more than 10 times its median step over the next 30
//    frames (a teleport), or
//  - every rotation channel of frame 0 is zero and some rotation channel of
//    frame 1 is more than 1 degree off zero (the rest pose before motion).
#pragma once

#include <string>

#include "poise/io/bvh.h"

namespace poise {

// Why frame 0 of `doc` is a bind pose (one sentence), or empty when it is not.
std::string LeadingBindPose(const BvhDocument& doc);

// Drops frame 0 when it is a bind pose; returns the reason (empty: kept).
std::string DropLeadingBindPose(BvhDocument* doc);

}  // namespace poise
