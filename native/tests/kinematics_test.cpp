// Forward kinematics on the rig: the iterative loop against the recursive
// oracle, the rest pose against summed offsets, and a pose worked out by hand.

#include "poise/rig/kinematics.h"

#include <gtest/gtest.h>

#include <random>

namespace poise {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(*rng), n(*rng), n(*rng), n(*rng));
  return q.normalized();
}

RigPose RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  RigPose pose;
  pose.root_position = {u(*rng), u(*rng), u(*rng)};
  for (auto& q : pose.local_rotations) q = RandomRotation(rng);
  return pose;
}

// A skeleton with every offset random, so no coincidence of the default
// proportions can hide a wrong index.
RigSkeleton RandomSkeleton(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  RigSkeleton s;
  for (int j = 0; j < kRigJointCount; ++j) {
    s.offsets[j] = {u(*rng), u(*rng), u(*rng)};
    if (RigTailChild(j) < 0) s.end_offsets[j] = {u(*rng), u(*rng), u(*rng)};
  }
  return s;
}

void ExpectSamePose(const RigGlobalPose& a, const RigGlobalPose& b, double tolerance) {
  for (int j = 0; j < kRigJointCount; ++j) {
    EXPECT_LT((a.joint_positions[j] - b.joint_positions[j]).norm(), tolerance) << RigJointName(j);
    EXPECT_LT((a.tail_positions[j] - b.tail_positions[j]).norm(), tolerance) << RigJointName(j);
    EXPECT_LT(a.rotations[j].angularDistance(b.rotations[j]), tolerance) << RigJointName(j);
  }
}

TEST(ForwardKinematics, IterativeMatchesRecursiveOnRandomPoses) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 200; ++trial) {
    const RigSkeleton skeleton = trial % 2 ? RandomSkeleton(&rng) : DefaultRigSkeleton();
    const RigPose pose = RandomPose(&rng);
    SCOPED_TRACE(trial);
    ExpectSamePose(ForwardKinematics(skeleton, pose), ForwardKinematicsRecursive(skeleton, pose),
                   1e-12);
  }
}

TEST(ForwardKinematics, OutParameterOverloadOverwritesEveryField) {
  std::mt19937 rng(7);
  const RigSkeleton skeleton = RandomSkeleton(&rng);
  const RigPose pose = RandomPose(&rng);
  RigGlobalPose out;
  out.rotations.fill(Eigen::Quaterniond(0, 1, 0, 0));
  out.joint_positions.fill(Eigen::Vector3d::Constant(NAN));
  out.tail_positions.fill(Eigen::Vector3d::Constant(NAN));
  ForwardKinematics(skeleton, pose, &out);
  ExpectSamePose(out, ForwardKinematicsRecursive(skeleton, pose), 1e-12);
}

TEST(ForwardKinematics, GlobalsComposeFromLocalsAsTheHeaderStates) {
  std::mt19937 rng(99);
  const RigSkeleton skeleton = RandomSkeleton(&rng);
  const RigPose pose = RandomPose(&rng);
  const RigGlobalPose g = ForwardKinematics(skeleton, pose);
  EXPECT_LT((g.joint_positions[kHips] - pose.root_position).norm(), 1e-12);
  EXPECT_LT(g.rotations[kHips].angularDistance(pose.local_rotations[kHips]), 1e-12);
  for (int j = 1; j < kRigJointCount; ++j) {
    const int p = RigParent(j);
    const Eigen::Matrix3d parent = g.rotations[p].toRotationMatrix();
    EXPECT_LT(
        (g.rotations[j].toRotationMatrix() - parent * pose.local_rotations[j].toRotationMatrix())
            .norm(),
        1e-12);
    EXPECT_LT((g.joint_positions[j] - (g.joint_positions[p] + parent * skeleton.offsets[j])).norm(),
              1e-12);
  }
  for (int j = 0; j < kRigJointCount; ++j) {
    const Eigen::Vector3d tail =
        g.joint_positions[j] + g.rotations[j].toRotationMatrix() * skeleton.TailOffset(j);
    EXPECT_LT((g.tail_positions[j] - tail).norm(), 1e-12) << RigJointName(j);
    const int child = RigTailChild(j);
    if (child >= 0) {
      EXPECT_LT((g.tail_positions[j] - g.joint_positions[child]).norm(), 1e-12) << RigJointName(j);
    }
  }
}

TEST(ForwardKinematics, RestPoseJointsAreCumulativeOffsets) {
  const RigSkeleton s = DefaultRigSkeleton();
  RigPose rest;
  rest.root_position = s.offsets[kHips];
  const RigGlobalPose g = ForwardKinematics(s, rest);
  for (int j = 0; j < kRigJointCount; ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int a = j; a >= 0; a = RigParent(a)) sum += s.offsets[a];
    EXPECT_LT((g.joint_positions[j] - sum).norm(), 1e-12) << RigJointName(j);
    EXPECT_LT(g.rotations[j].angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  }
  // Written out from DefaultRigSkeleton's proportions: T-pose, left hand
  // 0.17 + 0.28 + 0.26 m to the left, shoulders 0.95 + 0.10 + 0.42 m up.
  EXPECT_LT((g.joint_positions[kLeftHand] - Eigen::Vector3d(0.71, 0, 1.47)).norm(), 1e-12);
  EXPECT_LT((g.tail_positions[kLeftFoot] - Eigen::Vector3d(0.09, -0.17, 0.0)).norm(), 1e-12);
}

TEST(ForwardKinematics, NinetyDegreeElbowBendMovesTheHandAsWorkedOutByHand) {
  const RigSkeleton s = DefaultRigSkeleton();
  RigPose pose;
  pose.root_position = {1, 2, 0.95};
  // Left forearm +90 degrees about Z: its +X bone turns to +Y.
  pose.local_rotations[kLeftForeArm] =
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  const RigGlobalPose g = ForwardKinematics(s, pose);
  // Shoulder (1 + 0.17, 2, 0.95 + 0.10 + 0.42); elbow 0.28 further along +X;
  // hand 0.26 along +Y from the elbow; the hand tip 0.18 further along +Y.
  EXPECT_LT((g.joint_positions[kLeftForeArm] - Eigen::Vector3d(1.45, 2, 1.47)).norm(), 1e-12);
  EXPECT_LT((g.joint_positions[kLeftHand] - Eigen::Vector3d(1.45, 2.26, 1.47)).norm(), 1e-12);
  EXPECT_LT((g.tail_positions[kLeftHand] - Eigen::Vector3d(1.45, 2.44, 1.47)).norm(), 1e-12);
  // The other arm is untouched.
  EXPECT_LT((g.joint_positions[kRightHand] - Eigen::Vector3d(1 - 0.71, 2, 1.47)).norm(), 1e-12);
}

TEST(ForwardKinematics, RotatingTheRootRotatesTheWholeBodyAboutTheHips) {
  std::mt19937 rng(5);
  const RigSkeleton s = DefaultRigSkeleton();
  RigPose pose = RandomPose(&rng);
  const RigGlobalPose before = ForwardKinematics(s, pose);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  pose.local_rotations[kHips] = turn * pose.local_rotations[kHips];
  const RigGlobalPose after = ForwardKinematics(s, pose);
  for (int j = 0; j < kRigJointCount; ++j) {
    const Eigen::Vector3d expected =
        pose.root_position + turn * (before.joint_positions[j] - pose.root_position);
    EXPECT_LT((after.joint_positions[j] - expected).norm(), 1e-12) << RigJointName(j);
  }
}

TEST(LowestFootPointHeight, IsTheAnkleOrTheToeTipWhicheverIsLower) {
  const RigSkeleton s = DefaultRigSkeleton();
  RigPose pose;
  pose.root_position = {0, 0, 1};
  // Pitching the foot about X one way lifts the toe tip above the ankle, the
  // other way drops it below: each case must return its own lower point.
  int toe_lower = 0, ankle_lower = 0;
  for (double pitch : {-0.6, 0.6}) {
    pose.local_rotations[kRightFoot] = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
    const RigGlobalPose g = ForwardKinematics(s, pose);
    const double toe = g.tail_positions[kRightFoot].z(), ankle = g.joint_positions[kRightFoot].z();
    ASSERT_GT(std::abs(toe - ankle), 0.02) << "pitch " << pitch;
    if (toe < ankle) {
      ++toe_lower;
      EXPECT_EQ(LowestFootPointHeight(g, kRightFoot), toe) << "pitch " << pitch;
    } else {
      ++ankle_lower;
      EXPECT_EQ(LowestFootPointHeight(g, kRightFoot), ankle) << "pitch " << pitch;
    }
  }
  EXPECT_EQ(toe_lower, 1);
  EXPECT_EQ(ankle_lower, 1);
}

}  // namespace
}  // namespace poise
