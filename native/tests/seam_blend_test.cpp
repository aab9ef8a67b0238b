// Blending out of a seed: the first generated frame continues the seed's
// motion, the offset fades out, and the generated motion is untouched after.

#include "poise/motion/seam_blend.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace poise {
namespace {

Eigen::Quaterniond AboutX(double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX()));
}

double Degrees(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180 / M_PI;
}

// The left forearm turning 2 degrees a frame: the seed up to 10 degrees,
// then generated frames that go on turning but start 30 degrees off.
struct Motion {
  std::vector<RigPose> seed, generated;
};
Motion ForearmTurning(double jump_degrees) {
  Motion m;
  for (int f = 0; f <= 5; ++f) {
    RigPose p;
    p.local_rotations[kLeftForeArm] = AboutX(2.0 * f);
    m.seed.push_back(p);
  }
  for (int f = 0; f < 20; ++f) {
    RigPose p;
    p.local_rotations[kLeftForeArm] = AboutX(12.0 + 2.0 * f + jump_degrees);
    m.generated.push_back(p);
  }
  return m;
}

TEST(BlendFromSeed, StartsWhereTheSeedWasGoingAndFadesOut) {
  Motion m = ForearmTurning(30);
  const std::vector<RigPose> unblended = m.generated;
  BlendFromSeed(m.seed, &m.generated, 10);
  const auto& g = m.generated;
  // Frame 0 is the seed's 10 degrees turned on by its 2 degrees a frame.
  EXPECT_LT(Degrees(g[0].local_rotations[kLeftForeArm], AboutX(12)), 1e-6);
  // From the seam on, no frame turns more than the motion's own 2 degrees
  // plus the 30 degrees spread over the blend (at most 1.5 x its mean).
  double previous = 10;
  for (int f = 0; f < 20; ++f) {
    const double angle =
        2 *
        std::atan2(g[f].local_rotations[kLeftForeArm].x(), g[f].local_rotations[kLeftForeArm].w()) *
        180 / M_PI;
    EXPECT_LT(std::abs(angle - previous), 2 + 1.5 * 30 / 10.0) << f;
    previous = angle;
  }
  // After the blend, and for the joints that did not jump, the generated
  // motion is untouched.
  for (int f = 10; f < 20; ++f) {
    EXPECT_LT(
        Degrees(g[f].local_rotations[kLeftForeArm], unblended[f].local_rotations[kLeftForeArm]),
        1e-9)
        << f;
  }
  for (int f = 0; f < 20; ++f) {
    EXPECT_LT(Degrees(g[f].local_rotations[kHead], Eigen::Quaterniond::Identity()), 1e-9);
  }
}

TEST(BlendFromSeed, LeavesAStartFromStandingAlone) {
  Motion m = ForearmTurning(30);
  const std::vector<RigPose> unblended = m.generated;
  BlendFromSeed({m.seed.back()}, &m.generated);
  for (int f = 0; f < 20; ++f) {
    EXPECT_LT(Degrees(m.generated[f].local_rotations[kLeftForeArm],
                      unblended[f].local_rotations[kLeftForeArm]),
              1e-12);
  }
  std::vector<RigPose> none;
  BlendFromSeed(m.seed, &none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace poise
