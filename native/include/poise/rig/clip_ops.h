// Whole-clip operations used by the data set and the evaluation.
#pragma once

#include "poise/rig/rig.h"

namespace poise {

// Height of the lowest foot point (ankle or toe tip of either foot) per frame.
std::vector<double> LowestFootHeights(const RigClip& clip);

// The clip's floor: the 5th percentile of LowestFootHeights (metres).
double FloorHeight(const RigClip& clip);

// Moves the clip vertically so that its floor is at z = 0.
void PutOnFloor(RigClip* clip);

// The same motion with every bone below Spine re-rotated by the least
// rotation from its parent that points it at its tail: joint and tail
// positions are unchanged, the twist of each bone about its own axis is
// dropped. Retargeting keeps the source's twist, but sources define it in
// their own rest conventions (CMU's all-bones-along-X rest vs a T-pose); the
// data set and the evaluation use this form so that a rotation means the same
// thing whatever skeleton it came from. Hips and Spine are kept.
RigClip WithoutTwist(const RigClip& clip);
RigPose WithoutTwist(const RigSkeleton& skeleton, const RigPose& pose);

// Leg length of a rig skeleton: thigh plus shin, mean of both sides (metres).
double LegLength(const RigSkeleton& skeleton);

// The same motion on another body: every local rotation is kept, the root's
// path is scaled by the ratio of the two leg lengths (about the first frame's
// ground position, so strides fit the new legs and the clip starts where it
// did) and the result is put on the floor. The data set conforms every clip
// to one skeleton so that a COM path means one body, and the evaluation
// conforms a held-out clip to the model's skeleton before taking its COM.
RigClip ConformToSkeleton(const RigClip& clip, const RigSkeleton& skeleton);

// The clip low-pass filtered in time with a Gaussian of `sigma_frames`
// (window +-3 sigma, truncated and renormalised at the ends): the root
// position is averaged, each local rotation is the normalised weighted sum of
// the window's quaternions (signs aligned with the centre frame's), which for
// the small angles between neighbouring frames is the weighted rotation mean.
// sigma_frames <= 0 returns the clip unchanged. A constant or a linearly
// moving root is kept as it is away from the ends.
RigClip SmoothClip(const RigClip& clip, double sigma_frames);

// The clip reflected through the world's X = 0 plane, with left and right
// joints swapped (x -> -x); a valid capture of the mirror-image motion.
RigClip MirrorClip(const RigClip& clip);
// The skeleton of MirrorClip: offsets reflected, left and right swapped.
RigSkeleton MirrorSkeleton(const RigSkeleton& skeleton);

}  // namespace poise
