// Motion quality measures on clips whose answer is known in closed form.

#include "poise/measure/motion_metrics.h"

#include <gtest/gtest.h>

#include "poise/rig/center_of_mass.h"
#include "poise/rig/rotation.h"

namespace poise {
namespace {

using V = Eigen::Vector3d;

// The default rig standing at rest (toe tips on z = 0), root moved by `path`.
template <typename Path>
RigClip StandingClip(int frames, Path path) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  for (int f = 0; f < frames; ++f) {
    RigPose pose;
    pose.root_position = clip.skeleton.offsets[kHips] + path(f / RigClip::kFps);
    clip.poses.push_back(pose);
  }
  return clip;
}

TEST(FootSkating, EmptyOrSingleFrameClipIsZero) {
  RigClip clip;
  clip.skeleton = DefaultRigSkeleton();
  EXPECT_EQ(FootSkatingCmPerS(clip), 0.0);
  clip.poses.resize(1);
  EXPECT_EQ(FootSkatingCmPerS(clip), 0.0);
}

TEST(FootSkating, StaticStandingClipIsZero) {
  const RigClip clip = StandingClip(30, [](double) { return V::Zero(); });
  EXPECT_NEAR(FootSkatingCmPerS(clip), 0.0, 1e-12);
}

TEST(FootSkating, FeetSlidingOnTheFloorAtConstantSpeedGiveThatSpeed) {
  // 0.6 m/s along X and 0.8 m/s along -Y: 1 m/s = 100 cm/s horizontally.
  const RigClip clip = StandingClip(30, [](double t) { return V(0.6 * t, -0.8 * t, 0); });
  EXPECT_NEAR(FootSkatingCmPerS(clip), 100.0, 1e-9);
}

TEST(FootSkating, FeetAboveTheContactHeightAreNotCounted) {
  // Sliding at 1 m/s, but 10 cm above the floor the clip is told about.
  const RigClip clip = StandingClip(30, [](double t) { return V(t, 0, 0.10); });
  EXPECT_EQ(FootSkatingCmPerS(clip, 0.025, 0.0), 0.0);
  // The clip's own floor (its 5th percentile) puts the feet back in contact.
  EXPECT_NEAR(FootSkatingCmPerS(clip), 100.0, 1e-9);
}

TEST(MeanJerk, TooShortClipIsZero) {
  const RigClip clip = StandingClip(3, [](double t) { return V(t * t * t, 0, 0); });
  EXPECT_EQ(MeanJerk(clip), 0.0);
}

TEST(MeanJerk, ConstantVelocityAndConstantAccelerationHaveNone) {
  EXPECT_NEAR(MeanJerk(StandingClip(30, [](double t) { return V(1.3 * t, -0.2 * t, 0.1 * t); })),
              0.0, 1e-6);
  EXPECT_NEAR(MeanJerk(StandingClip(30, [](double t) { return V(2 * t * t, 0, 0); })), 0.0, 1e-6);
}

TEST(MeanJerk, CubicMotionHasTheAnalyticJerk) {
  // x = c t^3 has jerk 6c everywhere; third differences are exact on a cubic.
  const double c = 0.5;
  EXPECT_NEAR(MeanJerk(StandingClip(30, [c](double t) { return V(c * t * t * t, 0, 0); })), 6 * c,
              1e-6);
}

TEST(ComTrackingError, IsTheDistanceToThePath) {
  const RigClip clip = StandingClip(20, [](double t) { return V(t, 0, 0); });
  std::vector<V> path = CenterOfMassTrack(clip);
  double mean = -1, max = -1;
  ComTrackingError(clip, path, &mean, &max);
  EXPECT_NEAR(mean, 0.0, 1e-12);
  EXPECT_NEAR(max, 0.0, 1e-12);
  for (size_t f = 0; f < path.size(); ++f)
    path[f] += V(0, 0.03 * (f < 10 ? 1 : 2), 0.04 * (f < 10 ? 1 : 2));
  path.resize(15);  // only the first min(n, m) frames count
  ComTrackingError(clip, path, &mean, &max);
  EXPECT_NEAR(max, 0.10, 1e-12);
  EXPECT_NEAR(mean, (10 * 0.05 + 5 * 0.10) / 15, 1e-12);
}

TEST(ComparePoses, IdenticalClipsHaveNoErrorAndAShiftIsSeenOnlyInWorldPositions) {
  const RigClip a = StandingClip(10, [](double t) { return V(t, 0, 0); });
  PoseErrors e = ComparePoses(a, a);
  EXPECT_EQ(e.joint_angle_deg, 0.0);
  EXPECT_EQ(e.position_cm, 0.0);
  RigClip b = a;
  for (RigPose& pose : b.poses) pose.root_position += V(0.06, 0.08, 0);
  e = ComparePoses(a, b);
  EXPECT_NEAR(e.position_cm, 10.0, 1e-9);
  EXPECT_NEAR(e.root_relative_cm, 0.0, 1e-9);
  EXPECT_NEAR(e.joint_angle_deg, 0.0, 1e-9);
  // One joint of fifteen turned by 30 degrees in every frame: mean 2 degrees.
  RigClip c = a;
  for (RigPose& pose : c.poses) pose.local_rotations[kHead] = AxisRotation(0, 30);
  EXPECT_NEAR(ComparePoses(a, c).joint_angle_deg, 2.0, 1e-9);
}

}  // namespace
}  // namespace poise
