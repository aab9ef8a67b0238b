// One contact rule (contacts.h): what it calls contact, and that the data
// set's labels (gait_phase.h FootContacts) and foot planting
// (foot_planting.h) both follow it, so the phase the network learns and the
// feet a bake holds agree. Speeds are set by moving a known body at a known
// speed, independent of the rule's own finite differences.

#include "poise/motion/contacts.h"

#include <gtest/gtest.h>

#include <vector>

#include "poise/motion/foot_planting.h"
#include "poise/motion/gait_phase.h"
#include "poise/motion/leg_ik.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

using V = Eigen::Vector3d;

// 30 frames of the default rig standing on the floor (its lowest foot
// point at z = 0), then raised by `lift` metres, moved along +X at `speed`
// m/s. With `crouch` > 0 the hips are that much lower and the ankles solved
// back to where they stood (bent knees, so legs can reach a held foot).
RigClip MovingBody(double speed, double lift, double crouch = 0) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  RigPose standing;
  standing.root_position.z() =
      -LowestFootPointHeight(ForwardKinematics(clip.skeleton, standing), kLeftFoot);
  const RigGlobalPose rest = ForwardKinematics(clip.skeleton, standing);
  for (int f = 0; f < 30; ++f) {
    const V travel(speed * f / RigClip::kFps, 0, lift);
    RigPose pose = standing;
    pose.root_position += travel - V(0, 0, crouch);
    if (crouch > 0) {
      for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
        SolveLegIk(clip.skeleton, upleg, rest.joint_positions[upleg + 2] + travel, &pose);
      }
    }
    clip.poses.push_back(pose);
  }
  return clip;
}

std::vector<RigGlobalPose> Globals(const RigClip& clip) {
  std::vector<RigGlobalPose> g(clip.poses.size());
  for (size_t f = 0; f < g.size(); ++f) ForwardKinematics(clip.skeleton, clip.poses[f], &g[f]);
  return g;
}

int ContactFrames(const std::vector<std::array<bool, 2>>& contacts) {
  int count = 0;
  for (const auto& c : contacts) count += c[0] + c[1];
  return count;
}

TEST(Contacts, AFootPointWithinFourCentimetresMovingUnderHalfAMetreASecond) {
  // The rest pose's ankle is above the rule's height; its toe is on the floor.
  const RigGlobalPose rest = Globals(MovingBody(0, 0))[0];
  ASSERT_GT(FootPointPosition(rest, kLeftFoot, FootPoint::kAnkle).z(), 0.05);
  ASSERT_NEAR(FootPointPosition(rest, kLeftFoot, FootPoint::kToe).z(), 0, 1e-9);

  EXPECT_EQ(ContactFrames(DetectFootContacts(Globals(MovingBody(0, 0)))), 60)
      << "the toe alone makes a contact";
  EXPECT_EQ(ContactFrames(DetectFootContacts(Globals(MovingBody(0.45, 0.035)))), 60);
  EXPECT_EQ(ContactFrames(DetectFootContacts(Globals(MovingBody(0.55, 0)))), 0) << "too fast";
  EXPECT_EQ(ContactFrames(DetectFootContacts(Globals(MovingBody(0, 0.045)))), 0) << "too high";
  const ContactRule strict{0.02, 0.3};
  EXPECT_EQ(ContactFrames(DetectFootContacts(Globals(MovingBody(0.25, 0.015)), strict)), 60);
  EXPECT_EQ(ContactFrames(DetectFootContacts(Globals(MovingBody(0.35, 0.015)), strict)), 0);
}

TEST(Contacts, LabelsAndPlantingHoldTheSameFeet) {
  // 0.45 m/s on the floor: a contact by the rule (a foot planting once held
  // only under 0.35 m/s, so it let this slide go while the labels called it
  // planted). Planting holds exactly the frames the labels mark, and holds
  // them still.
  for (double speed : {0.45, 0.55}) {
    RigClip clip = MovingBody(speed, 0, 0.06);
    const std::vector<std::array<float, 2>> labels = FootContacts(clip);
    const FootPlantingStats planting = PlantFootContacts(&clip, {});
    ASSERT_EQ(planting.held.size(), labels.size());
    for (size_t f = 0; f < labels.size(); ++f) {
      for (int side = 0; side < 2; ++side) {
        EXPECT_EQ(planting.held[f][side], labels[f][side] > 0.5f)
            << speed << " m/s, frame " << f << " side " << side;
      }
    }
    const std::vector<RigGlobalPose> g = Globals(clip);
    const double toe_travel = (FootPointPosition(g.back(), kRightFoot, FootPoint::kToe) -
                               FootPointPosition(g.front(), kRightFoot, FootPoint::kToe))
                                  .head<2>()
                                  .norm();
    if (speed < 0.5) {
      EXPECT_EQ(planting.contacts, 2);
      EXPECT_LT(toe_travel, 0.005) << "the held toe stays (the body moves 44 cm)";
    } else {
      EXPECT_EQ(planting.contacts, 0);
      EXPECT_NEAR(toe_travel, speed * 29 / RigClip::kFps, 1e-6) << "a fast foot is left alone";
    }
  }
}

}  // namespace
}  // namespace poise
