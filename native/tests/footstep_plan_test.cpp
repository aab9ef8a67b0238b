// Footsteps by construction: the plan's clock follows the captured cadence,
// settles when the path stops, holds every foothold still; following it puts
// the feet there with the COM kept. Skating and steps are measured with the
// gait measures (gait_metrics.h), which know nothing of the plan.

#include "poise/motion/footstep_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "poise/measure/gait_metrics.h"
#include "poise/motion/gait_phase.h"
#include "poise/motion/leg_ik.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

using V = Eigen::Vector3d;

// The default rig standing on the floor with its knees a little bent (the
// hips 5 cm below the straight-legged rest pose), as a body stands.
RigPose Standing(const RigSkeleton& skeleton) {
  RigPose pose;
  pose.root_position.z() = -LowestFootPointHeight(ForwardKinematics(skeleton, pose), kLeftFoot);
  const RigGlobalPose rest = ForwardKinematics(skeleton, pose);
  pose.root_position.z() -= 0.05;
  for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
    SolveLegIk(skeleton, upleg, rest.joint_positions[upleg + 2], &pose);
  }
  return pose;
}

// A straight path along +X: `stand` s still, then `speed` m/s for `move` s
// (a 0.5 s linear ramp), then still again for `stand` s; COM height `dz`
// above the standing pose's.
std::vector<V> StraightPath(const RigSkeleton& skeleton, double speed, double stand, double move,
                            double dz = 0) {
  const V start = CenterOfMass(skeleton, Standing(skeleton));
  std::vector<V> com;
  double x = 0;
  const int frames = static_cast<int>((2 * stand + move + 1) * RigClip::kFps);
  for (int f = 0; f < frames; ++f) {
    const double t = f / RigClip::kFps;
    double v = 0;
    if (t >= stand && t < stand + move + 1) {
      const double in = std::min(1.0, (t - stand) / 0.5);
      const double out = std::min(1.0, (stand + move + 1 - t) / 0.5);
      v = speed * std::min(in, out);
    }
    x += v / RigClip::kFps;
    com.push_back(start + V(x, 0, dz));
  }
  return com;
}

struct Planned {
  RigSkeleton skeleton = DefaultRigSkeleton();
  FootstepPlan plan;
  RigClip clip;  // the standing pose carried along the path, then made to follow
  FootstepStats stats;
};

Planned PlanAndFollow(const std::vector<V>& com, double heading = M_PI / 2) {
  Planned p;
  const RigPose standing = Standing(p.skeleton);
  const FootstepBody body = FootstepBodyOf(p.skeleton, standing);
  // Face +X (heading pi/2), the way the path goes.
  RigPose turned = standing;
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(heading, V::UnitZ()));
  turned.local_rotations[kHips] = yaw * turned.local_rotations[kHips];
  const V c0 = CenterOfMass(p.skeleton, turned);
  turned.root_position += V(com[0].x() - c0.x(), com[0].y() - c0.y(), 0);
  const std::vector<double> headings(com.size(), heading);
  p.plan =
      PlanFootsteps(com, headings, ForwardKinematics(p.skeleton, turned), kGaitStandingPhase, body);
  p.clip.skeleton = p.skeleton;
  for (const V& c : com) {
    RigPose pose = turned;
    const V here = CenterOfMass(p.skeleton, pose);
    pose.root_position += c - here;
    p.clip.poses.push_back(pose);
  }
  p.stats = FollowFootsteps(p.plan, &p.clip);
  return p;
}

TEST(FootstepPlanValidity, RefusesAnEmptyPathAndMismatchedHeadings) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const RigPose standing = Standing(skeleton);
  const FootstepBody body = FootstepBodyOf(skeleton, standing);
  const RigGlobalPose g = ForwardKinematics(skeleton, standing);
  EXPECT_THROW(PlanFootsteps({}, {}, g, kGaitStandingPhase, body), std::invalid_argument);
  EXPECT_THROW(PlanFootsteps({V(0, 0, 1), V(0, 0, 1)}, {0.0}, g, kGaitStandingPhase, body),
               std::invalid_argument);
  RigClip clip;
  clip.skeleton = skeleton;
  clip.poses = {standing};
  const FootstepPlan plan =
      PlanFootsteps({V(0, 0, 1), V(0, 0, 1)}, {0.0, 0.0}, g, kGaitStandingPhase, body);
  EXPECT_THROW(FollowFootsteps(plan, &clip), std::invalid_argument);
}

TEST(StepsPerMetre, IsTheCapturedCadenceWithTheStepHeldBelowTheSlowestWalk) {
  EXPECT_NEAR(StepsPerMetre(1.1), 1.89, 1e-9);
  EXPECT_NEAR(StepsPerMetre(0.5), 2.92, 1e-9);
  EXPECT_NEAR(StepsPerMetre(0.0), 2.92, 1e-9);
  EXPECT_NEAR(StepsPerMetre(9.0), 0.66, 1e-9);
  // Step length never shrinks as speed rises (the captured cadence itself
  // wavers: 1.88 steps a second at 0.7 m/s, 1.84 at 0.9).
  double length = 0;
  for (double v = 0.05; v < 5; v += 0.05) {
    const double spm = StepsPerMetre(v);
    ASSERT_TRUE(std::isfinite(spm) && spm > 0) << v;
    EXPECT_GE(1 / spm, length - 1e-12) << "step length at " << v << " m/s";
    length = 1 / spm;
  }
  EXPECT_GT(1.7 * StepsPerMetre(1.7), 1.5 * 0.5 * StepsPerMetre(0.5)) << "cadence rises";
}

TEST(FootstepPlan, StepsAtTheCapturedCadenceAndHoldsEveryFoothold) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const std::vector<V> com = StraightPath(skeleton, 1.2, 1, 6);
  const Planned p = PlanAndFollow(com);
  // Touch-downs over the steady 5 s in the middle, against the cadence.
  int downs = 0;
  const int from = static_cast<int>(2 * RigClip::kFps), to = static_cast<int>(7 * RigClip::kFps);
  for (int side = 0; side < 2; ++side) {
    for (const FootStance& s : p.plan.stances[side]) downs += s.begin >= from && s.begin < to;
  }
  const double metres = com[to].x() - com[from].x();
  EXPECT_NEAR(downs / metres, StepsPerMetre(1.2), 0.2 * StepsPerMetre(1.2));
  for (int side = 0; side < 2; ++side) {
    const auto& stances = p.plan.stances[side];
    for (size_t k = 1; k < stances.size(); ++k) {
      // A walk's swing: at most max_swing_s, and the foot lands ahead.
      EXPECT_LE(stances[k].begin - stances[k - 1].end, 16);
      EXPECT_GT(stances[k].ankle.x(), stances[k - 1].ankle.x() - 1e-9);
    }
  }
  for (size_t f = 1; f < com.size(); ++f) {
    for (int side = 0; side < 2; ++side) {
      if (p.plan.planted[f][side] && p.plan.planted[f - 1][side]) {
        ASSERT_LT((p.plan.ankle[f][side] - p.plan.ankle[f - 1][side]).norm(), 1e-12)
            << "a planted foothold moved at frame " << f;
      }
    }
    // A walk always has a foot down.
    ASSERT_TRUE(p.plan.planted[f][0] || p.plan.planted[f][1]) << "frame " << f;
  }
}

TEST(FootstepPlan, SettlesInDoubleStanceWhenThePathStops) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const std::vector<V> com = StraightPath(skeleton, 1.0, 1, 3);
  const Planned p = PlanAndFollow(com);
  const int n = static_cast<int>(com.size());
  const double settled = p.plan.phase[n - 1];
  const double frac = settled - std::floor(settled);
  EXPECT_TRUE(std::abs(frac - 0.1) < 1e-9 || std::abs(frac - 0.6) < 1e-9) << settled;
  // The last half second: the clock holds, both feet stand, side by side.
  for (int f = n - 15; f < n; ++f) {
    EXPECT_EQ(p.plan.phase[f], settled);
    EXPECT_TRUE(p.plan.planted[f][0] && p.plan.planted[f][1]) << f;
  }
  const double apart = (p.plan.ankle[n - 1][0] - p.plan.ankle[n - 1][1]).head<2>().norm();
  EXPECT_LT(std::abs(p.plan.ankle[n - 1][0].x() - p.plan.ankle[n - 1][1].x()), 0.05);
  EXPECT_GT(apart, 0.08);
  // Standing still from the start: no step at all.
  const Planned still = PlanAndFollow(std::vector<V>(90, com[0]));
  EXPECT_EQ(still.stats.steps, 0);
}

TEST(FootstepPlan, StartsAFootOffTheFloorFromWhereItIs) {
  // A bake that continues a walk starts mid-step: the left foot 10 cm up.
  // The plan must not drop it onto the floor on the first frame (a jump at
  // the seam) but carry it from where it is to its foothold.
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const RigPose standing = Standing(skeleton);
  const FootstepBody body = FootstepBodyOf(skeleton, standing);
  RigPose start = standing;
  const RigGlobalPose stood = ForwardKinematics(skeleton, standing);
  SolveLegIk(skeleton, kLeftUpLeg, stood.joint_positions[kLeftFoot] + V(0, 0, 0.10), &start);
  const RigGlobalPose g = ForwardKinematics(skeleton, start);
  ASSERT_NEAR(g.joint_positions[kLeftFoot].z() - stood.joint_positions[kLeftFoot].z(), 0.10, 1e-6);
  const V com0 = CenterOfMass(skeleton, start);
  // Standing still (the path stops where the last bake ended) and walking on
  // at 1 m/s; a clock at 0.8 cycles has the left foot's touch-down next.
  const std::vector<V> still(60, com0);
  std::vector<V> walk;
  for (int f = 0; f < 60; ++f) walk.push_back(com0 + V(0, -1.0 * f / RigClip::kFps, 0));
  for (const std::vector<V>* path : std::vector<const std::vector<V>*>{&still, &walk}) {
    const FootstepPlan plan =
        PlanFootsteps(*path, std::vector<double>(path->size(), 0.0), g, 0.8, body);
    EXPECT_NEAR((plan.ankle[0][0] - g.joint_positions[kLeftFoot]).norm(), 0, 1e-9)
        << "the first frame keeps the raised foot";
    EXPECT_FALSE(plan.planted[0][0]) << "a foot in the air is not planted";
    EXPECT_TRUE(plan.planted[0][1]);
    int landed = -1;
    for (int f = 0; f < 60 && landed < 0; ++f) {
      if (plan.planted[f][0]) landed = f;
    }
    ASSERT_GE(landed, 2);
    EXPECT_LE(landed, 16) << "it lands within about half a second";
    EXPECT_NEAR(plan.ankle[landed][0].z(), body.ankle_height, 1e-9) << "on the floor";
    if (path == &still) {
      // Set down about where it is, without a jump: the 10 cm over no fewer
      // than 5 frames (a minimum-jerk move peaks at 1.9 x its mean speed).
      EXPECT_LT((plan.ankle[landed][0] - g.joint_positions[kLeftFoot]).head<2>().norm(), 0.02);
      for (int f = 1; f <= landed; ++f) {
        EXPECT_LT((plan.ankle[f][0] - plan.ankle[f - 1][0]).norm(), 0.04) << f;
      }
    }
  }
}

TEST(FootstepPlan, SidestepsCloseInWithoutCrossing) {
  // Facing -Y (heading 0, the left side towards +X) while the path goes
  // along +X at 1.1 m/s: a sidestep to the left. Every foothold of the left
  // foot lands to the left (+X) of the right foot standing then.
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const std::vector<V> com = StraightPath(skeleton, 1.1, 1, 6);
  const Planned p = PlanAndFollow(com, 0.0);
  const FootstepBody body = FootstepBodyOf(skeleton, Standing(skeleton));
  const double spread = std::abs(body.ankle_offset[0].x() - body.ankle_offset[1].x());
  int landings = 0;
  for (int side = 0; side < 2; ++side) {
    for (size_t k = 1; k < p.plan.stances[side].size(); ++k) {
      const FootStance& s = p.plan.stances[side][k];
      if (s.begin >= static_cast<int>(com.size())) continue;
      const V& other = p.plan.ankle[s.begin][1 - side];
      const double left_of_right = side == 0 ? s.ankle.x() - other.x() : other.x() - s.ankle.x();
      EXPECT_GE(left_of_right, 0.35 * spread - 1e-9) << "side " << side << " landing " << k;
      ++landings;
    }
  }
  EXPECT_GT(landings, 10);
}

TEST(FollowFootsteps, PutsTheFeetOnThePlanAndKeepsTheCom) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const std::vector<V> com = StraightPath(skeleton, 1.2, 1, 6, -0.04);
  const Planned p = PlanAndFollow(com);
  EXPECT_TRUE(p.stats.unreached.empty());
  RigGlobalPose g;
  for (int f = 0; f < p.clip.frame_count(); ++f) {
    ForwardKinematics(skeleton, p.clip.poses[f], &g);
    ASSERT_LT((CenterOfMass(g) - com[f]).norm(), 1e-3) << "COM at frame " << f;
    for (int side = 0; side < 2; ++side) {
      const int foot = side == 0 ? kLeftFoot : kRightFoot;
      // Planted feet stand exactly on their footholds; a swing foot may be
      // held at the leg's reach for a frame or two of a long stride.
      ASSERT_LT((g.joint_positions[foot] - p.plan.ankle[f][side]).norm(),
                p.plan.planted[f][side] ? 2e-3 : 1e-2)
          << "ankle " << side << " at frame " << f;
    }
  }
  // Measured independently: the feet do not slide, and the steps lift. The
  // measure's contacts (foot point under 2.5 cm) include the first and last
  // frames of each swing, where the foot moves near the floor: about 6 cm/s
  // (captured walking: 17 cm/s, gait_reference.json).
  const GaitMeasures m = MeasureGait(p.clip, &com);
  EXPECT_LT(m.skating_cm_s, 8.0);
  EXPECT_GE(m.swing_clearance_cm, 4.0);
  EXPECT_NEAR(m.steps_per_m, StepsPerMetre(1.2), 0.25 * StepsPerMetre(1.2));
}

// A foot turns as a foot does: at most 20 degrees from one frame to the next
// (600 degrees a second at 30 fps; the demo bake's feet: 12.5 at most), at
// walking speeds and COM heights from standing. A leading foot out
// of reach once rose onto its toes and snapped to 75 degrees in one frame,
// pointing at the floor until it landed.
TEST(FollowFootsteps, FeetTurnSmoothlyWhenTheStepOutreachesTheLeg) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  for (double speed : {1.2, 1.5, 1.8}) {
    for (double dz : {0.0, 0.03}) {
      const Planned p = PlanAndFollow(StraightPath(skeleton, speed, 1, 5, dz));
      double worst = 0;
      int worst_frame = 0;
      RigGlobalPose before = ForwardKinematics(skeleton, p.clip.poses[0]), now;
      for (int f = 1; f < p.clip.frame_count(); ++f) {
        ForwardKinematics(skeleton, p.clip.poses[f], &now);
        for (int foot : {kLeftFoot, kRightFoot}) {
          const double turn = now.rotations[foot].angularDistance(before.rotations[foot]);
          if (turn > worst) worst = turn, worst_frame = f;
        }
        std::swap(before, now);
      }
      EXPECT_LT(worst * 180 / M_PI, 20.0)
          << speed << " m/s, COM " << dz << " m above standing: frame " << worst_frame;
    }
  }
}

TEST(FollowFootsteps, RisesOntoTheToesThenCountsFramesItCannotReach) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  // Standing with the COM 8 cm above the bent-kneed stance (3 cm above the
  // straight-legged one): on the toes.
  const V top = CenterOfMass(skeleton, Standing(skeleton));
  std::vector<V> high(30, top + V(0, 0, 0.08));
  const Planned toes = PlanAndFollow(high);
  EXPECT_TRUE(toes.stats.unreached.empty());
  const RigGlobalPose g = ForwardKinematics(skeleton, toes.clip.poses[10]);
  EXPECT_LT(LowestFootPointHeight(g, kLeftFoot), 0.005);
  EXPECT_GT(g.joint_positions[kLeftFoot].z(), toes.plan.ankle[10][0].z() + 0.02)
      << "the heel should be up";
  EXPECT_LT((CenterOfMass(g) - high[10]).norm(), 1e-3);
  // 40 cm above: no foot can stand; every frame is reported.
  std::vector<V> air(30, top + V(0, 0, 0.4));
  const Planned up = PlanAndFollow(air);
  EXPECT_EQ(up.stats.unreached.size(), 30u);
}

}  // namespace
}  // namespace poise
