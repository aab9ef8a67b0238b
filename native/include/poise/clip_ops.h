// Whole-clip operations used by the data set and the evaluation.
#pragma once

#include "poise/rig.h"

namespace poise {

// Height of the lowest foot point (ankle or toe tip of either foot) per frame.
std::vector<double> LowestFootHeights(const RigClip& clip);

// The clip's floor: the 5th percentile of LowestFootHeights (metres).
double FloorHeight(const RigClip& clip);

// Moves the clip vertically so that its floor is at z = 0.
void PutOnFloor(RigClip* clip);

// The clip reflected through the world's X = 0 plane, with left and right
// joints swapped (x -> -x); a valid capture of the mirror-image motion.
RigClip MirrorClip(const RigClip& clip);

}  // namespace poise
