// Resampling rig animation in time.
#pragma once

#include <vector>

#include "poise/rig/rig.h"

namespace poise {

// Frame counts across frame rates: the one rounding rule of the core and the
// add-on (bound as _poise.frame_count_at). A clip of `count` frames at
// `from_fps` lasts (count - 1) / from_fps seconds. At `to_fps` it becomes
//  - kWithin: the frames at or before its last one, nothing made up past the
//    end (reading a capture at 30 fps);
//  - kCovering: the frames that reach its last one, the last up to one frame
//    past it (a bake: the scene's last frame is generated, not held).
// A time within 1e-6 of a frame counts as on it. `count` < 1 gives 0.
enum class FrameSpan { kWithin, kCovering };
int FrameCountAt(int count, double from_fps, double to_fps, FrameSpan span);
// The same for a duration in seconds (frames at 0, 1 / fps, ...).
int FrameCountOver(double seconds, double fps, FrameSpan span);

// Poses sampled at `to_fps` from poses sampled at `from_fps`: the root is
// interpolated linearly, local rotations with quaternion slerp. The output
// covers the same duration: FrameCountAt(n, from_fps, to_fps, kWithin) frames.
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
