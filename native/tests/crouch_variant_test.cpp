// Crouch variants (training augmentation, a kinematic job of the core): the
// feet stay where they were, the body lowers by the profile, the knees bend
// forward and the COM sinks.
#include "poise/motion/crouch_variant.h"

#include <gtest/gtest.h>

#include <string>

#include "poise/io/retarget.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/clip_ops.h"
#include "poise/rig/kinematics.h"
#include "poise_test_paths.h"

namespace poise {
namespace {

TEST(CrouchVariant, KeepsTheAnklesWhereTheyWereAndLowersTheBody) {
  // As the data set loads it (dataset.cpp LoadFlooredClip): twist-free, on the floor.
  RigClip walk = WithoutTwist(
      LoadRigClip(std::string(POISE_FIXTURES_DIR) + "/mocap/wd2_WalkForwardNormal00_60f.bvh").clip);
  PutOnFloor(&walk);
  CrouchProfile profile;
  profile.max_depth = 0.24;
  profile.period = 2.0;  // 60 frames: the deepest point is frame 30
  const RigClip crouch = CrouchVariant(walk, profile);
  ASSERT_EQ(crouch.frame_count(), walk.frame_count());
  EXPECT_NEAR(profile.DepthAt(30), 0.24, 1e-12);
  EXPECT_NEAR(profile.DepthAt(0), 0.0, 1e-12);
  for (int f = 0; f < walk.frame_count(); ++f) {
    const RigGlobalPose a = ForwardKinematics(walk.skeleton, walk.poses[f]);
    const RigGlobalPose b = ForwardKinematics(crouch.skeleton, crouch.poses[f]);
    for (int foot : {kLeftFoot, kRightFoot}) {
      EXPECT_LT((a.joint_positions[foot] - b.joint_positions[foot]).norm(), 1e-3) << "frame " << f;
      EXPECT_LT((a.tail_positions[foot] - b.tail_positions[foot]).norm(), 1e-3) << "toes, " << f;
    }
    EXPECT_NEAR(a.joint_positions[kHips].z() - b.joint_positions[kHips].z(), profile.DepthAt(f),
                1e-9);
    // The knees bend forward (-Y is the rig's forward at rest; the walk goes
    // along its heading): the knee is ahead of the hip-ankle line.
    for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
      const Eigen::Vector3d forward = b.rotations[kHips] * Eigen::Vector3d(0, -1, 0);
      const Eigen::Vector3d hip = b.joint_positions[upleg], knee = b.joint_positions[upleg + 1],
                            ankle = b.joint_positions[upleg + 2];
      const Eigen::Vector3d mid =
          hip + (ankle - hip).dot(knee - hip) / (ankle - hip).squaredNorm() * (ankle - hip);
      if (profile.DepthAt(f) > 0.1) EXPECT_GT((knee - mid).dot(forward), 0.0) << "frame " << f;
    }
  }
  const double drop = CenterOfMass(walk.skeleton, walk.poses[30]).z() -
                      CenterOfMass(crouch.skeleton, crouch.poses[30]).z();
  EXPECT_GT(drop, 0.15) << "the COM sinks with the body";
  EXPECT_LT(drop, 0.24) << "the legs fold below the root, so the COM sinks less than the root";
}

}  // namespace
}  // namespace poise
