// Foot planting: sliding feet are held still, the COM path is kept, feet in
// the air are left alone. Skating is measured with the evaluation's own metric
// (motion_metrics.h), an independent computation from the planting's.

#include "poise/motion/foot_planting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "poise/measure/motion_metrics.h"
#include "poise/motion/leg_ik.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

using V = Eigen::Vector3d;

// 40 frames of the default rig gliding along +X at `speed` m/s with bent
// knees; both ankles are solved onto the floor under the hips, so both feet
// slide with the body. The left foot is lifted 15 cm on frames [20, 30).
RigClip GlidingClip(double speed) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  // The rest pose, standing on the floor.
  RigPose standing;
  standing.root_position.z() =
      -LowestFootPointHeight(ForwardKinematics(clip.skeleton, standing), kLeftFoot);
  const RigGlobalPose rest = ForwardKinematics(clip.skeleton, standing);
  for (int f = 0; f < 40; ++f) {
    RigPose pose;
    pose.root_position = rest.joint_positions[kHips] + V(speed * f / RigClip::kFps, 0, -0.06);
    for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
      V ankle = rest.joint_positions[upleg + 2] + V(speed * f / RigClip::kFps, 0, 0);
      if (upleg == kLeftUpLeg && f >= 20 && f < 30) ankle.z() += 0.15;
      SolveLegIk(clip.skeleton, upleg, ankle, &pose);
    }
    clip.poses.push_back(pose);
  }
  return clip;
}

TEST(FootPlanting, HoldsSlidingFeetStillAndKeepsTheComPath) {
  RigClip clip = GlidingClip(0.3);
  const double skating_before = FootSkatingCmPerS(clip, 0.025, 0.0);
  ASSERT_GT(skating_before, 25.0) << "the feet of the test clip must slide";
  const std::vector<V> com_before = CenterOfMassTrack(clip);

  const FootPlantingStats stats = PlantFootContacts(&clip, {});
  // Right foot: one contact over the whole clip; left: before and after the lift.
  EXPECT_EQ(stats.contacts, 3);
  const double skating_after = FootSkatingCmPerS(clip, 0.025, 0.0);
  EXPECT_LT(skating_after, 0.1 * skating_before) << skating_before << " -> " << skating_after;

  const std::vector<V> com_after = CenterOfMassTrack(clip);
  double worst = 0;
  for (size_t f = 0; f < com_after.size(); ++f)
    worst = std::max(worst, (com_after[f] - com_before[f]).norm());
  EXPECT_LT(worst, 1e-3) << "the COM moves " << worst << " m";

  // Inside the right foot's contact (away from the clip's ends) the foot is
  // rigid: the ankle and the toe do not move.
  const RigGlobalPose a = ForwardKinematics(clip.skeleton, clip.poses[10]);
  const RigGlobalPose b = ForwardKinematics(clip.skeleton, clip.poses[30]);
  EXPECT_LT((a.joint_positions[kRightFoot] - b.joint_positions[kRightFoot]).norm(), 2e-3);
  EXPECT_LT((a.tail_positions[kRightFoot] - b.tail_positions[kRightFoot]).norm(), 2e-3);
  // The lifted foot stays lifted.
  const RigGlobalPose lifted = ForwardKinematics(clip.skeleton, clip.poses[25]);
  EXPECT_GT(LowestFootPointHeight(lifted, kLeftFoot), 0.12);
  for (const RigPose& p : clip.poses) {
    const RigGlobalPose g = ForwardKinematics(clip.skeleton, p);
    EXPECT_GT(LowestFootPointHeight(g, kLeftFoot), -2e-3);
    EXPECT_GT(LowestFootPointHeight(g, kRightFoot), -2e-3);
  }
}

TEST(FootPlanting, FastFeetAreContactsOnlyWhenTheModelSaysSo) {
  RigClip clip = GlidingClip(1.5);  // faster than contact_speed: no contact by speed
  RigClip unchanged = clip;
  EXPECT_EQ(PlantFootContacts(&unchanged, {}).contacts, 0);
  for (int f = 0; f < clip.frame_count(); ++f) {
    EXPECT_EQ(unchanged.poses[f].root_position, clip.poses[f].root_position);
  }
  std::vector<Eigen::Vector2d> contacts(clip.frame_count(), Eigen::Vector2d(0.0, 0.9));
  EXPECT_EQ(PlantFootContacts(&clip, contacts).contacts, 1) << "the right foot, said planted";
}

TEST(FootPlanting, FeetInTheAirAreLeftAlone) {
  RigClip clip = GlidingClip(0.3);
  for (RigPose& p : clip.poses) p.root_position.z() += 0.3;  // a jump
  const RigClip before = clip;
  EXPECT_EQ(PlantFootContacts(&clip, {}).contacts, 0);
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (int j = 0; j < kRigJointCount; ++j) {
      EXPECT_EQ(clip.poses[f].local_rotations[j].coeffs(),
                before.poses[f].local_rotations[j].coeffs());
    }
  }
}

TEST(FootPlanting, RefusesContactsThatDoNotMatchTheFrames) {
  RigClip clip = GlidingClip(0.3);
  EXPECT_THROW(PlantFootContacts(&clip, std::vector<Eigen::Vector2d>(3)), std::invalid_argument);
  RigClip empty;
  empty.skeleton = DefaultRigSkeleton();
  EXPECT_EQ(PlantFootContacts(&empty, {}).contacts, 0);
}

}  // namespace
}  // namespace poise
