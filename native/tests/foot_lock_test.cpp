// Foot locking, with positions worked out by hand: a planted foot stays
// where it landed while the body moves on, and on release the correction
// fades out linearly over release_frames.
#include "poise/motion/foot_lock.h"

#include <gtest/gtest.h>

#include "poise/rig/kinematics.h"

namespace poise {
namespace {

// The default rig at rest with its lowest foot point 1 cm above the floor,
// the knees slightly bent so a locked ankle can be reached from nearby.
RigPose StandingPose(const RigSkeleton& skeleton) {
  RigPose pose;
  for (int side : {kLeftUpLeg, kRightUpLeg}) {
    pose.local_rotations[side] = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX());
    pose.local_rotations[side + 1] = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX());
    pose.local_rotations[side + 2] = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX());
  }
  const RigGlobalPose g = ForwardKinematics(skeleton, pose);
  pose.root_position.z() =
      0.01 - std::min(LowestFootPointHeight(g, kLeftFoot), LowestFootPointHeight(g, kRightFoot));
  return pose;
}

Eigen::Vector3d Ankle(const RigSkeleton& s, const RigPose& p, int foot) {
  return ForwardKinematics(s, p).joint_positions[foot];
}

TEST(FootLock, APlantedFootStaysAndItsReleaseFadesOverSixFrames) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  const RigPose standing = StandingPose(skeleton);
  FootLock lock(0.6, 0.4, 6);
  RigPose pose = standing;
  lock.Apply(skeleton, {0.9, 0.0}, &pose);  // left planted, right in the air (contact 0)
  const Eigen::Vector3d landed = Ankle(skeleton, standing, kLeftFoot);
  EXPECT_LT((Ankle(skeleton, pose, kLeftFoot) - landed).norm(), 1e-9);
  // The body moves 4 cm forward (-Y) in 2 frames: the left ankle stays, the
  // right one moves with the body (not locked).
  const Eigen::Quaterniond foot_rotation =
      ForwardKinematics(skeleton, standing).rotations[kLeftFoot];
  for (int f = 1; f <= 2; ++f) {
    pose = standing;
    pose.root_position.y() -= 0.02 * f;
    lock.Apply(skeleton, {0.9, 0.0}, &pose);
    EXPECT_LT((Ankle(skeleton, pose, kLeftFoot) - landed).norm(), 1e-6) << f;
    EXPECT_LT(ForwardKinematics(skeleton, pose).rotations[kLeftFoot].angularDistance(foot_rotation),
              1e-6)
        << f;
    Eigen::Vector3d right = Ankle(skeleton, standing, kRightFoot);
    right.y() -= 0.02 * f;
    EXPECT_LT((Ankle(skeleton, pose, kRightFoot) - right).norm(), 1e-9) << f;
  }
  // Released at 4 cm from where it landed: frame k after the release keeps
  // (7 - k) / 7 of the 4 cm (6 frames, then none).
  for (int k = 1; k <= 7; ++k) {
    pose = standing;
    pose.root_position.y() -= 0.04;
    const Eigen::Vector3d predicted = Ankle(skeleton, pose, kLeftFoot);
    lock.Apply(skeleton, {0.1, 0.0}, &pose);
    const Eigen::Vector3d expected = predicted + (landed - predicted) * ((7.0 - k) / 7.0);
    EXPECT_LT((Ankle(skeleton, pose, kLeftFoot) - expected).norm(), 1e-6) << "release frame " << k;
  }
}

TEST(FootLock, AFootInTheAirIsNotLockedWhateverTheContactSays) {
  const RigSkeleton skeleton = DefaultRigSkeleton();
  RigPose lifted = StandingPose(skeleton);
  lifted.root_position.z() += 0.2;  // lowest foot point 21 cm up
  FootLock lock;
  RigPose pose = lifted;
  lock.Apply(skeleton, {0.99, 0.99}, &pose);
  pose = lifted;
  pose.root_position.y() -= 0.05;
  const RigPose moved = pose;
  lock.Apply(skeleton, {0.99, 0.99}, &pose);
  for (int foot : {kLeftFoot, kRightFoot}) {
    EXPECT_LT((Ankle(skeleton, pose, foot) - Ankle(skeleton, moved, foot)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace poise
