// Sampling poses at fractional times (what the add-on resamples a 30 fps bake
// to the scene's rate with), against values worked out by hand.
#include "poise/rig/resample.h"

#include <gtest/gtest.h>

#include <cmath>

namespace poise {
namespace {

RigPose PoseAt(double x, double yaw_degrees) {
  RigPose p;
  p.root_position = {x, 0, 1};
  for (auto& q : p.local_rotations) {
    q = Eigen::AngleAxisd(yaw_degrees * M_PI / 180, Eigen::Vector3d::UnitZ());
  }
  return p;
}

double YawDegrees(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x()) * 180 / M_PI;
}

TEST(SamplePosesAt, InterpolatesTheRootLinearlyAndRotationsBySlerpClampedToTheClip) {
  const std::vector<RigPose> poses = {PoseAt(0, 0), PoseAt(1, 90), PoseAt(3, 90)};
  const std::vector<RigPose> out = SamplePosesAt(poses, {-1.0, 0.5, 0.25, 1.25, 2.0, 7.5});
  ASSERT_EQ(out.size(), 6u);
  const double root[] = {0, 0.5, 0.25, 1.5, 3, 3};
  const double yaw[] = {0, 45, 22.5, 90, 90, 90};  // slerp: uniform in angle
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(out[k].root_position.x(), root[k], 1e-12) << k;
    EXPECT_NEAR(out[k].root_position.z(), 1.0, 1e-12) << k;
    for (const auto& q : out[k].local_rotations) EXPECT_NEAR(YawDegrees(q), yaw[k], 1e-9) << k;
  }
}

TEST(SamplePosesAt, TakesTheShortWayRoundAndRefusesBadInput) {
  // 170 and -170 degrees: the short way passes 180, not 0.
  const std::vector<RigPose> poses = {PoseAt(0, 170), PoseAt(0, -170)};
  const RigPose mid = SamplePosesAt(poses, {0.5})[0];
  EXPECT_NEAR(std::abs(YawDegrees(mid.local_rotations[0])), 180, 1e-9);
  EXPECT_THROW(SamplePosesAt({}, {0.0}), std::invalid_argument);
  EXPECT_THROW(SamplePosesAt(poses, {0.0, NAN}), std::invalid_argument);
}

TEST(FrameCountAt, WithinStopsAtTheLastFrameAndCoveringReachesIt) {
  // 250 frames at 24 fps last 249 / 24 = 10.375 s: 311.25 frames at 30 fps.
  EXPECT_EQ(FrameCountAt(250, 24, 30, FrameSpan::kWithin), 312);    // up to 10.3667 s
  EXPECT_EQ(FrameCountAt(250, 24, 30, FrameSpan::kCovering), 313);  // up to 10.4 s
  // On a frame (within 1e-6 of one) both are the same: 10 s at 120 and 30 fps.
  EXPECT_EQ(FrameCountAt(1201, 120, 30, FrameSpan::kWithin), 301);
  EXPECT_EQ(FrameCountAt(1201, 120, 30, FrameSpan::kCovering), 301);
  EXPECT_EQ(FrameCountOver(10.0 - 1e-9, 30, FrameSpan::kWithin), 301);
  EXPECT_EQ(FrameCountOver(10.0 + 1e-9, 30, FrameSpan::kCovering), 301);
  EXPECT_EQ(FrameCountAt(1, 24, 30, FrameSpan::kCovering), 1);
  EXPECT_EQ(FrameCountAt(0, 24, 30, FrameSpan::kWithin), 0);
  // ResamplePoses keeps the frames within.
  EXPECT_EQ(ResamplePoses(std::vector<RigPose>(250), 24, 30).size(), 312u);
}

}  // namespace
}  // namespace poise
