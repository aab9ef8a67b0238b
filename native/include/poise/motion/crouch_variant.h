// Synthetic crouching: a lower-COM variant of a clip, for the data set.
//
// Crouching is thin in the corpus (about 16 s of crouch walk and a few
// squats), so a network trained on it alone learns little about what a low
// COM means. A crouch variant lowers the root by a smooth, slowly varying
// depth and re-solves both legs with two-bone IK so that each ankle stays
// where it was in the world (the foot keeps its world rotation, so the toes
// stay too): the feet still plant and push off exactly as captured, the body
// above them sinks and rises, and the COM follows. The upper body is
// unchanged. The depth profile is a raised cosine,
//   depth(t) = max_depth * (1 - cos(2 pi t / period + phase)) / 2,
// so one variant holds both transitions into and out of a crouch and every
// depth in between.
#pragma once

#include "poise/rig/rig.h"

namespace poise {

struct CrouchProfile {
  double max_depth = 0.2;  // metres the root is lowered at the deepest
  double period = 6.0;     // seconds for one dip and rise
  double phase = 0.0;      // radians; 0 starts upright
  double DepthAt(int frame) const;
};

RigClip CrouchVariant(const RigClip& clip, const CrouchProfile& profile);

}  // namespace poise
