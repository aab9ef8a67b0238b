// Resampling rig animation in time.
#pragma once

#include <vector>

#include "poise/rig/rig.h"

namespace poise {

// Poses sampled at `to_fps` from poses sampled at `from_fps`: the root is
// interpolated linearly, local rotations with quaternion slerp. The output
// covers the same duration: floor((n - 1) * to_fps / from_fps) + 1 frames.
std::vector<RigPose> ResamplePoses(const std::vector<RigPose>& poses, double from_fps,
                                   double to_fps);

// The poses at fractional sample indices `times` of `poses` (clamped to
// [0, n - 1]): the root linearly, rotations by slerp. Throws
// std::invalid_argument when `poses` is empty or a time is not finite.
std::vector<RigPose> SamplePosesAt(const std::vector<RigPose>& poses,
                                   const std::vector<double>& times);

// The pose a fraction `t` in [0, 1] of the way from `a` to `b`.
RigPose InterpolatePose(const RigPose& a, const RigPose& b, double t);

}  // namespace poise
