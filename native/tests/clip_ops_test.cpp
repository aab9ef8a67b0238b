// Whole-clip operations: mirroring, putting a clip on the floor, conforming to another body.

#include "poise/rig/clip_ops.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "poise/measure/motion_metrics.h"
#include "poise/rig/center_of_mass.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

using V = Eigen::Vector3d;

Eigen::Quaterniond SmallRotation(std::mt19937* rng, double max_radians) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const V axis = V(u(*rng), u(*rng), u(*rng)).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(max_radians * u(*rng), axis));
}

// A clip of random plausible poses on a deliberately asymmetric skeleton.
RigClip RandomClip(int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  clip.skeleton.offsets[kLeftForeArm].x() += 0.03;  // left and right differ
  clip.skeleton.end_offsets[kRightFoot].y() -= 0.02;
  for (int f = 0; f < frames; ++f) {
    RigPose pose;
    pose.root_position = {u(rng), u(rng), 0.9 + 0.1 * u(rng)};
    for (auto& q : pose.local_rotations) q = SmallRotation(&rng, 0.8);
    clip.poses.push_back(pose);
  }
  return clip;
}

V Mirror(const V& v) { return {-v.x(), v.y(), v.z()}; }

TEST(MirrorClip, EmptyClipStaysEmpty) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  EXPECT_EQ(MirrorClip(clip).frame_count(), 0);
}

TEST(MirrorClip, TwiceIsIdentity) {
  const RigClip clip = RandomClip(10, 1);
  const RigClip twice = MirrorClip(MirrorClip(clip));
  ASSERT_EQ(twice.frame_count(), clip.frame_count());
  for (int j = 0; j < kRigJointCount; ++j) {
    EXPECT_LT((twice.skeleton.offsets[j] - clip.skeleton.offsets[j]).norm(), 1e-15);
    EXPECT_LT((twice.skeleton.end_offsets[j] - clip.skeleton.end_offsets[j]).norm(), 1e-15);
  }
  for (int f = 0; f < clip.frame_count(); ++f) {
    EXPECT_LT((twice.poses[f].root_position - clip.poses[f].root_position).norm(), 1e-15);
    for (int j = 0; j < kRigJointCount; ++j) {
      EXPECT_LT(twice.poses[f].local_rotations[j].angularDistance(clip.poses[f].local_rotations[j]),
                1e-12);
    }
  }
}

TEST(MirrorClip, EveryJointLandsOnTheMirrorImageOfItsPartner) {
  const RigClip clip = RandomClip(10, 2);
  const RigClip mirrored = MirrorClip(clip);
  for (int f = 0; f < clip.frame_count(); ++f) {
    const RigGlobalPose a = ForwardKinematics(clip.skeleton, clip.poses[f]);
    const RigGlobalPose b = ForwardKinematics(mirrored.skeleton, mirrored.poses[f]);
    for (int j = 0; j < kRigJointCount; ++j) {
      const int m = RigMirror(j);
      EXPECT_LT((b.joint_positions[m] - Mirror(a.joint_positions[j])).norm(), 1e-12)
          << RigJointName(j);
      EXPECT_LT((b.tail_positions[m] - Mirror(a.tail_positions[j])).norm(), 1e-12)
          << RigJointName(j);
    }
  }
}

TEST(MirrorClip, ComOfTheMirroredClipIsTheMirroredCom) {
  const RigClip clip = RandomClip(20, 3);
  const auto com = CenterOfMassTrack(clip);
  const auto mirrored = CenterOfMassTrack(MirrorClip(clip));
  ASSERT_EQ(com.size(), mirrored.size());
  for (size_t f = 0; f < com.size(); ++f) {
    EXPECT_LT((mirrored[f] - Mirror(com[f])).norm(), 1e-12) << f;
  }
}

TEST(WithoutTwist, KeepsEveryJointAndTailPosition) {
  const RigClip clip = RandomClip(20, 11);
  const RigClip untwisted = WithoutTwist(clip);
  ASSERT_EQ(untwisted.frame_count(), clip.frame_count());
  for (int f = 0; f < clip.frame_count(); ++f) {
    const RigGlobalPose a = ForwardKinematics(clip.skeleton, clip.poses[f]);
    const RigGlobalPose b = ForwardKinematics(untwisted.skeleton, untwisted.poses[f]);
    for (int j = 0; j < kRigJointCount; ++j) {
      EXPECT_LT((a.joint_positions[j] - b.joint_positions[j]).norm(), 1e-9) << "frame " << f;
      EXPECT_LT((a.tail_positions[j] - b.tail_positions[j]).norm(), 1e-9) << "frame " << f;
    }
  }
}

TEST(WithoutTwist, RemovesTwistAboutTheBoneAxis) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  RigPose pose;
  // Twist the left forearm about its own axis (+X at rest): no position moves.
  pose.local_rotations[kLeftForeArm] =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  clip.poses = {pose};
  const RigClip untwisted = WithoutTwist(clip);
  EXPECT_LT(untwisted.poses[0].local_rotations[kLeftForeArm].angularDistance(
                Eigen::Quaterniond::Identity()),
            1e-9);
  // Hips and Spine are kept as they are.
  EXPECT_EQ(untwisted.poses[0].local_rotations[kHips].coeffs(),
            pose.local_rotations[kHips].coeffs());
}

TEST(LowestFootHeights, RestPoseOfTheDefaultRigStandsOnTheFloor) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  RigPose rest;
  rest.root_position = clip.skeleton.offsets[kHips];
  clip.poses = {rest, rest};
  const auto h = LowestFootHeights(clip);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(h[0], 0.0, 1e-12);  // the toe tips: 0.95 - 0.07 - 0.42 - 0.40 - 0.06
  EXPECT_NEAR(FloorHeight(clip), 0.0, 1e-12);
}

TEST(PutOnFloor, PutsThe5thPercentileLowestFootPointAtZero) {
  RigClip clip = RandomClip(60, 4);
  for (RigPose& pose : clip.poses) pose.root_position.z() += 0.37;
  // The lowest of ankles and toe tips per frame, computed here from FK.
  auto lowest = [](const RigClip& c) {
    std::vector<double> h;
    for (const RigPose& pose : c.poses) {
      const RigGlobalPose g = ForwardKinematics(c.skeleton, pose);
      h.push_back(std::min({g.joint_positions[kLeftFoot].z(), g.tail_positions[kLeftFoot].z(),
                            g.joint_positions[kRightFoot].z(), g.tail_positions[kRightFoot].z()}));
    }
    std::sort(h.begin(), h.end());
    return h;
  };
  const std::vector<double> before = lowest(clip);
  const RigClip original = clip;
  PutOnFloor(&clip);
  const std::vector<double> after = lowest(clip);
  // 60 frames: the 5th percentile is the 4th lowest (index 60 / 20 = 3).
  EXPECT_NEAR(after[3], 0.0, 1e-12);
  EXPECT_LT(after[2], 0.0);
  EXPECT_GT(after[4], 0.0);
  EXPECT_NEAR(FloorHeight(clip), 0.0, 1e-12);
  // Only a vertical shift of the whole clip.
  for (int f = 0; f < clip.frame_count(); ++f) {
    const V d = clip.poses[f].root_position - original.poses[f].root_position;
    EXPECT_NEAR(d.x(), 0.0, 1e-15);
    EXPECT_NEAR(d.y(), 0.0, 1e-15);
    EXPECT_NEAR(d.z(), -before[3], 1e-12);
  }
}

// A body uniformly 10% smaller performing the same motion is the motion
// scaled by 0.9 about the start's ground point: an independent expectation.
TEST(ConformToSkeleton, UniformlySmallerBodyScalesTheWholeMotion) {
  RigClip clip = RandomClip(12, 7);
  PutOnFloor(&clip);
  RigSkeleton smaller = clip.skeleton;
  for (int j = 0; j < kRigJointCount; ++j) {
    smaller.offsets[j] *= 0.9;
    smaller.end_offsets[j] *= 0.9;
  }
  EXPECT_NEAR(LegLength(smaller) / LegLength(clip.skeleton), 0.9, 1e-12);
  const RigClip conformed = ConformToSkeleton(clip, smaller);
  ASSERT_EQ(conformed.frame_count(), clip.frame_count());
  const V start = clip.poses.front().root_position;
  const V pivot(start.x(), start.y(), 0);
  for (int f = 0; f < clip.frame_count(); ++f) {
    const RigGlobalPose a = ForwardKinematics(clip.skeleton, clip.poses[f]);
    const RigGlobalPose b = ForwardKinematics(conformed.skeleton, conformed.poses[f]);
    for (int j = 0; j < kRigJointCount; ++j) {
      const V expected = pivot + 0.9 * (a.joint_positions[j] - pivot);
      EXPECT_LT((b.joint_positions[j] - expected).norm(), 1e-9) << "frame " << f << " joint " << j;
      EXPECT_TRUE(b.rotations[j].isApprox(a.rotations[j], 1e-12));
    }
  }
  EXPECT_NEAR(FloorHeight(conformed), 0, 1e-12);
}

TEST(ConformToSkeleton, OwnSkeletonOnlyPutsTheClipOnTheFloor) {
  RigClip clip = RandomClip(8, 3);
  RigClip floored = clip;
  PutOnFloor(&floored);
  const RigClip conformed = ConformToSkeleton(clip, clip.skeleton);
  for (int f = 0; f < clip.frame_count(); ++f) {
    EXPECT_LT((conformed.poses[f].root_position - floored.poses[f].root_position).norm(), 1e-12);
  }
}

TEST(ConformToSkeleton, EmptyClipStaysEmpty) {
  RigClip clip;
  EXPECT_EQ(ConformToSkeleton(clip, DefaultRigSkeleton()).frame_count(), 0);
}

TEST(SmoothClip, ZeroSigmaAndLinearMotionAreKept) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  const Eigen::Quaterniond bend(Eigen::AngleAxisd(0.7, V(1, 0, 0)));
  for (int f = 0; f < 40; ++f) {
    RigPose pose;
    pose.root_position = {0.04 * f, -0.01 * f, 0.9};
    pose.local_rotations[kLeftLeg] = bend;
    clip.poses.push_back(pose);
  }
  const RigClip same = SmoothClip(clip, 0);
  const RigClip smooth = SmoothClip(clip, 2.0);
  for (int f = 0; f < clip.frame_count(); ++f) {
    EXPECT_EQ(same.poses[f].root_position, clip.poses[f].root_position);
    EXPECT_LT((smooth.poses[f].root_position - clip.poses[f].root_position).norm(), 1e-12)
        << "frame " << f;
    EXPECT_LT(smooth.poses[f].local_rotations[kLeftLeg].angularDistance(bend), 1e-9);
  }
}

// Frame-to-frame noise is what jerk measures (motion_metrics.h): smoothing
// must cut it by far more than it moves the pose.
TEST(SmoothClip, CutsTheJerkOfNoisyMotion) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  for (int f = 0; f < 90; ++f) {
    RigPose pose;
    pose.root_position = {0.04 * f + noise(rng), noise(rng), 0.9 + noise(rng)};
    for (int j = 1; j < kRigJointCount; ++j) {
      pose.local_rotations[j] =
          Eigen::AngleAxisd(0.3 * std::sin(0.2 * f) + 2 * noise(rng), V(1, 0, 0));
    }
    clip.poses.push_back(pose);
  }
  const RigClip smooth = SmoothClip(clip, 1.5);
  EXPECT_LT(MeanJerk(smooth), 0.1 * MeanJerk(clip))
      << "jerk " << MeanJerk(clip) << " -> " << MeanJerk(smooth);
  double moved = 0;
  for (int f = 0; f < clip.frame_count(); ++f) {
    moved += (smooth.poses[f].root_position - clip.poses[f].root_position).norm();
  }
  EXPECT_LT(moved / clip.frame_count(), 0.03) << "the root stays within the noise";
}

}  // namespace
}  // namespace poise
