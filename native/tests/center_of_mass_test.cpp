// Centre of mass of the rig: against a brute-force sum written here (with its
// own forward kinematics on rotation matrices), a pose computed on paper, and
// the invariances of a rigid motion of the whole body.

#include "poise/rig/center_of_mass.h"

#include <gtest/gtest.h>

#include <random>

namespace poise {
namespace {

Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized();
}

RigPose RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  RigPose pose;
  pose.root_position = {u(*rng), u(*rng), u(*rng)};
  for (auto& q : pose.local_rotations) q = RandomRotation(rng);
  return pose;
}

// Table 1 of the paper, in rig order, typed in again for the oracle.
constexpr double kMass[kRigJointCount] = {10,  20, 5, 2,   1.5, 0.5, 2,  1.5,
                                          0.5, 5,  4, 0.5, 5,   4,   0.5};

// The brute-force oracle: world transforms by walking each joint's ancestor
// chain with 3x3 matrices (no use of ForwardKinematics), then the mass-weighted
// mean of the bone midpoints.
Eigen::Vector3d BruteForceCom(const RigSkeleton& s, const RigPose& pose) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double total = 0;
  for (int j = 0; j < kRigJointCount; ++j) {
    // Chain from the root down to j.
    std::vector<int> chain;
    for (int a = j; a >= 0; a = RigParent(a)) chain.insert(chain.begin(), a);
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = pose.root_position;
    for (size_t k = 0; k < chain.size(); ++k) {
      if (k > 0) p += r * s.offsets[chain[k]];
      r = r * pose.local_rotations[chain[k]].toRotationMatrix();
    }
    const int child = RigTailChild(j);
    const Eigen::Vector3d tail = p + r * (child >= 0 ? s.offsets[child] : s.end_offsets[j]);
    weighted += kMass[j] * (p + tail) / 2;
    total += kMass[j];
  }
  return weighted / total;
}

TEST(CenterOfMass, MatchesBruteForceWeightedSumOnRandomPoses) {
  std::mt19937 rng(2024);
  const RigSkeleton s = DefaultRigSkeleton();
  for (int trial = 0; trial < 200; ++trial) {
    const RigPose pose = RandomPose(&rng);
    const Eigen::Vector3d expected = BruteForceCom(s, pose);
    EXPECT_LT((CenterOfMass(s, pose) - expected).norm(), 1e-12) << "trial " << trial;
    EXPECT_LT((CenterOfMass(ForwardKinematicsRecursive(s, pose)) - expected).norm(), 1e-12);
  }
}

TEST(CenterOfMass, HandComputedTinySkeleton) {
  // Every offset zero except Spine 1 m above the hips and a 1 m left toe.
  //   Hips bone (0,0,0)->(0,0,1): midpoint z 0.5, mass 10
  //   Spine, Head, both arms collapse onto (0,0,1): mass 20 + 5 + 2 * 4 = 33
  //   legs collapse onto the origin, except LeftFoot's midpoint (0.5, 0, 0)
  //   COM = (0.5 * 0.5 / 62, 0, (10 * 0.5 + 33) / 62) = (0.25/62, 0, 38/62)
  RigSkeleton s;
  s.offsets[kSpine] = {0, 0, 1};
  s.end_offsets[kLeftFoot] = {1, 0, 0};
  const RigPose rest;
  const Eigen::Vector3d com = CenterOfMass(s, rest);
  EXPECT_NEAR(com.x(), 0.25 / 62, 1e-15);
  EXPECT_NEAR(com.y(), 0.0, 1e-15);
  EXPECT_NEAR(com.z(), 38.0 / 62, 1e-15);

  // Bend the hips 90 degrees about Y: +Z turns to +X, the toe (+X) to -Z.
  RigPose bent;
  bent.local_rotations[kHips] =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d com_bent = CenterOfMass(s, bent);
  EXPECT_NEAR(com_bent.x(), 38.0 / 62, 1e-12);
  EXPECT_NEAR(com_bent.y(), 0.0, 1e-12);
  EXPECT_NEAR(com_bent.z(), -0.25 / 62, 1e-12);
}

TEST(CenterOfMass, ShiftingTheRootShiftsTheComBySameAmount) {
  std::mt19937 rng(11);
  const RigSkeleton s = DefaultRigSkeleton();
  for (int trial = 0; trial < 20; ++trial) {
    RigPose pose = RandomPose(&rng);
    const Eigen::Vector3d before = CenterOfMass(s, pose);
    const Eigen::Vector3d shift(0.3 * trial, -1.7, 0.25);
    pose.root_position += shift;
    EXPECT_LT((CenterOfMass(s, pose) - (before + shift)).norm(), 1e-12);
  }
}

TEST(CenterOfMass, RotatingTheWholeBodyAboutTheRootRotatesTheCom) {
  std::mt19937 rng(12);
  const RigSkeleton s = DefaultRigSkeleton();
  for (int trial = 0; trial < 20; ++trial) {
    RigPose pose = RandomPose(&rng);
    const Eigen::Vector3d before = CenterOfMass(s, pose);
    const Eigen::Quaterniond turn = RandomRotation(&rng);
    pose.local_rotations[kHips] = turn * pose.local_rotations[kHips];
    const Eigen::Vector3d expected = pose.root_position + turn * (before - pose.root_position);
    EXPECT_LT((CenterOfMass(s, pose) - expected).norm(), 1e-12);
  }
}

TEST(CenterOfMassTrack, EmptyClipGivesEmptyTrack) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  EXPECT_TRUE(CenterOfMassTrack(clip).empty());
}

TEST(CenterOfMassTrack, IsTheComOfEveryFrame) {
  std::mt19937 rng(13);
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  for (int f = 0; f < 10; ++f) clip.poses.push_back(RandomPose(&rng));
  const auto track = CenterOfMassTrack(clip);
  ASSERT_EQ(track.size(), clip.poses.size());
  for (int f = 0; f < 10; ++f) {
    EXPECT_LT((track[f] - BruteForceCom(clip.skeleton, clip.poses[f])).norm(), 1e-12) << f;
  }
}

}  // namespace
}  // namespace poise
