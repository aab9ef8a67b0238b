// When a foot is on the floor: the one definition of contact that the
// generator's side of Poise shares.
//
// A foot is in contact in frame f when one of its two foot points (the
// ankle, the Foot joint; or the toe tip, the Foot bone's tail) is within
// `height` of the floor (z = 0) and moves horizontally slower than `speed`
// (central difference over frames f - 1 and f + 1, one-sided at the ends).
//
// Who uses it:
//  - the data set's contact labels (gait_phase.h FootContacts), so the gait
//    phase the network reads and the contact outputs it learns;
//  - foot planting (foot_planting.h), the bake's clean-up when footsteps
//    are off, which also holds feet the network's contact output calls
//    planted when they are low;
//  - the contact F-curves a bake writes: with footsteps (the default) they
//    are the footstep plan's stances (footstep_plan.h), held still on the
//    floor, so this rule holds on them by construction; with footsteps off
//    they are the contacts planting held, or this rule on the baked poses.
//
// Who does not, on purpose: the gait measures (gait_metrics.h
// GaitContacts) judge the generator, so they keep their own fixed, stricter
// definition (2.5 cm, no speed gate: the speed of a contact is what skating
// measures), independent of anything the generator decides. FootLock
// (foot_lock.h, an experiment) thresholds the network's contact output,
// which was trained on this rule's labels.
#pragma once

#include <array>
#include <vector>

#include "poise/rig/kinematics.h"

namespace poise {

struct ContactRule {
  double height = 0.04;  // m, a foot point above the floor
  double speed = 0.5;    // m/s, that point's horizontal speed
};

// Per frame and foot (0 left, 1 right): in contact by `rule`, from the
// global poses of a 30 fps clip.
std::vector<std::array<bool, 2>> DetectFootContacts(const std::vector<RigGlobalPose>& globals,
                                                    const ContactRule& rule = {});

}  // namespace poise
