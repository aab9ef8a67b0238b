// Foot planting: takes the slide out of feet that should stand still.
//
// Works on a whole clip, so both ends of every contact are known (a bake, or
// `poise generate`, has the whole path):
//  - a foot is in contact on the frames where contacts.h's rule says so
//    (`contact`: a foot point near the floor, z = 0, and slow), or where its
//    lowest point is that near the floor and the model's contact output for
//    that frame (optional) is above one half;
//  - gaps of up to `max_gap` frames inside a contact are closed; a contact
//    that starts within `max_tap_frames` of the previous one of that foot,
//    its lowest point within `max_tap_distance` of where that one's stood,
//    joins it (a tap, or a heel or toe grazing the floor, is not a step);
//    then contacts shorter than `min_contact_frames` are dropped;
//  - during a contact the foot is held rigid: its ankle stays at the
//    contact's mean horizontal position, with the world rotation of its
//    stillest frame (so the toe stays too), at the height that puts the
//    lowest point of that frame's foot on the floor (a stance foot that
//    hovers a centimetre or two stands on the floor);
//  - the hold is blended in before and out after a contact over
//    `blend_frames` frames (smoothstep), so a foot never snaps;
//  - the legs reach the held ankles with two-bone IK (leg_ik.h); a leg that
//    cannot reach gets as close as it can. Moving the legs moves the COM, so
//    the root is then shifted to put the COM back where it was and the legs
//    are solved again, until the COM is back within half a millimetre (at
//    most 8 rounds; checked by the tests). A free foot the root's move pushed
//    into the floor is lifted onto it (com_constraint.h LiftFeetOntoFloor).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "poise/motion/contacts.h"
#include "poise/rig/rig.h"

namespace poise {

struct FootPlantingOptions {
  ContactRule contact;  // contacts.h's, shared with the data set's labels
  int max_gap = 2;      // frames
  int min_contact_frames = 4;
  int blend_frames = 4;
  int max_tap_frames = 15;         // frames (0.5 s)
  double max_tap_distance = 0.12;  // m, horizontal, between the mean lowest foot points
};

struct FootPlantingStats {
  int contacts = 0;  // both feet
  // Per frame, left and right: inside a contact that planting held (the
  // bake's contact F-curves when footsteps are off).
  std::vector<std::array<bool, 2>> held;
};

// Plants the feet of `clip` in place. `contacts` is empty or holds one
// (left, right) contact probability per frame. Throws std::invalid_argument
// when `contacts` is neither empty nor one per frame.
FootPlantingStats PlantFootContacts(RigClip* clip, const std::vector<Eigen::Vector2d>& contacts,
                                    const FootPlantingOptions& options = {});

}  // namespace poise
