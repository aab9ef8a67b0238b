// Footsteps by construction: where and when each foot stands, from the COM
// path alone, and the legs made to follow.
//
// The network's feet glide wherever a path leaves what it learned (a COM a
// few centimetres low, a slow walk, a run, a long take): planting can only
// catch a foot that is already nearly still. The footstep plan does not ask
// the network where the feet are. From the path it builds:
//  - a gait clock (the phase of gait_phase.h, in cycles: left touch-downs on
//    whole numbers, right ones on halves) advanced at the captured cadence
//    for the path's speed (StepsPerMetre: the steps per metre people take at
//    that speed), so cadence rises with speed as captured walking and
//    running say. Turning counts as travel (turn_metres_per_radian), so a
//    body turning on the spot steps. When the path stops, the clock runs on
//    to the next double stance (a touch-down plus kGaitSettle) and holds.
//    The network reads this clock as its phase input, so its arms and body
//    move in time with the steps;
//  - per foot, stances: a foothold (ankle position and foot rotation, world)
//    held still from touch-down to lift-off. A foothold is the COM at the
//    stance's middle plus the standing pose's ankle offset for that side,
//    turned to the facing there (its side-to-side part narrowed while
//    walking), with the lowest foot point on the floor (z = 0). Before its
//    first lift-off a foot stands where the start pose has it;
//  - swings: from one foothold to the next, in minimum-jerk time, lifted by
//    an arc whose height grows with speed and with the step's length.
//    A swing takes `swing_fraction` of the cycle (walks 0.4: both feet are
//    down between the swings; runs 0.7: both are up between the stances),
//    and never more than max_swing_s, so a creeping walk steps at a normal
//    pace and waits in double stance instead of swinging in slow motion.
// FollowFootsteps then moves each leg onto its target with two-bone IK
// (leg_ik.h) while the root keeps the COM where it was (the COM path stays a
// hard constraint). A foot whose target the leg cannot reach (the COM keyed
// above the legs' reach, a long stride) first rises onto its toes, the toe
// end kept on the foothold, no further than brings the ankle nearest the
// hip, then hangs as low as it can; planted frames left off the floor are
// counted. A swinging foot rises only under or behind the hip: one out in
// front reaches forward, turned as the plan turns it.
//
// Units: metres, seconds, Blender's Z-up world, 30 fps.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "poise/rig/kinematics.h"
#include "poise/rig/rig.h"

namespace poise {

// Steps (both feet) per metre at `speed_m_s` (m/s): the captured walking and
// running cadence (native/paths/gait_reference.json, walk_bins and
// run_bins), linear in step length between its speeds; below the slowest
// captured walk (0.5 m/s) the step length is held at its 0.34 m, as the
// reference itself holds its slowest bin. Finite and
// positive for every speed >= 0.
double StepsPerMetre(double speed_m_s);

struct FootstepOptions {
  double stop_speed = 0.04;              // m/s: slower is standing
  double turn_metres_per_radian = 0.35;  // turning counts as this much travel
  double walk_swing_fraction = 0.4;      // of a cycle
  double run_swing_fraction = 0.7;
  double run_from = 1.9, run_to = 2.3;  // m/s: the swing fraction blends between
  double max_swing_s = 0.5;
  double settle_rate = 0.9;           // cycles/s at least, while settling after a stop
  double walking_width = 0.65;        // share of the standing feet's spread kept while walking
  double closest_feet = 0.35;         // share of it a landing foot keeps from the other, sideways
  double max_stance_reference = 1.0;  // s: a foothold is the COM this far into a long stance
  // A stance foot lifts once the COM is this many step lengths past it (at
  // least 0.25 m), when the other foot stands.
  double max_stride_reach = 0.65;
  // A foot lands at most this many step lengths ahead of the COM (at least
  // 0.15 m), so that the leg reaches the floor with the heel down.
  double max_landing_reach = 0.5;
  // Steps shorten by these shares moving sideways and backwards.
  double sideways_step_shortening = 0.12;
  double backward_step_shortening = 0.1;
};

// What the plan needs of the body: the standing pose (heading 0, COM at the
// origin) seen from its COM.
struct FootstepBody {
  std::array<Eigen::Vector2d, 2> ankle_offset;      // ankle minus COM, horizontal, left and right
  double ankle_height = 0;                          // ankle z with the lowest foot point at z = 0
  std::array<Eigen::Quaterniond, 2> foot_rotation;  // world, heading 0
};
FootstepBody FootstepBodyOf(const RigSkeleton& skeleton, const RigPose& standing);

struct FootStance {
  int begin = 0, end = 0;  // frames [begin, end): touch-down to lift-off
  Eigen::Vector3d ankle{0, 0, 0};
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

struct FootstepPlan {
  std::vector<double> phase;                       // per frame, cycles
  std::array<std::vector<FootStance>, 2> stances;  // left, right; in time order
  // Per frame and foot: the target ankle and foot rotation (world), and
  // whether the foot stands (1) or swings (0).
  std::vector<std::array<Eigen::Vector3d, 2>> ankle;
  std::vector<std::array<Eigen::Quaterniond, 2>> rotation;
  std::vector<std::array<bool, 2>> planted;
};

// Plans the steps of a path: `com` per frame (world, 30 fps; the path to
// follow), `headings` per frame (radians about Z, 0 facing -Y), `start` the
// first frame's pose (its feet on the floor, by contacts.h's height, are the
// first footholds; a foot above it, as when a bake continues a walk
// mid-step, starts from where it is, unplanted, and swings to its next
// foothold or sets down under itself) and `start_phase`
// the gait clock there (kGaitStandingPhase from standing). Throws
// std::invalid_argument when the counts differ or the path is empty.
FootstepPlan PlanFootsteps(const std::vector<Eigen::Vector3d>& com,
                           const std::vector<double>& headings, const RigGlobalPose& start,
                           double start_phase, const FootstepBody& body,
                           const FootstepOptions& options = {});

struct FootstepStats {
  int steps = 0;               // touch-downs planned, both feet
  std::vector<int> unreached;  // frames where a planted foot could not reach its foothold
};

// Moves the legs of every pose of `clip` onto the plan (one plan frame per
// pose), the COM of each pose kept. Throws std::invalid_argument when the
// plan and the clip differ in length.
FootstepStats FollowFootsteps(const FootstepPlan& plan, RigClip* clip);

}  // namespace poise
