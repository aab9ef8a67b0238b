// Rotation helpers: the one axis conversion, Euler angles for every BVH
// order, swings and the Wahba fit.

#include "poise/rig/rotation.h"

#include <gtest/gtest.h>

#include <random>

namespace poise {
namespace {

Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized();
}

Eigen::Vector3d RandomVector(std::mt19937* rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(*rng), u(*rng), u(*rng)};
}

TEST(BvhToBlender, MapsXYZToXMinusZY) {
  const Eigen::Vector3d v = BvhToBlender(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(v, Eigen::Vector3d(1, -3, 2));
  // BVH's up (+Y) is Blender's up (+Z); BVH's forward (+Z) is Blender's -Y.
  EXPECT_EQ(BvhToBlender(Eigen::Vector3d::UnitY()), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(BvhToBlender(Eigen::Vector3d::UnitZ()), -Eigen::Vector3d::UnitY());
  EXPECT_EQ(BlenderToBvh(Eigen::Vector3d(1, -3, 2)), Eigen::Vector3d(1, 2, 3));
}

TEST(BvhToBlender, VectorConversionIsAProperRotationAndBlenderToBvhUndoesIt) {
  Eigen::Matrix3d m;
  for (int c = 0; c < 3; ++c) m.col(c) = BvhToBlender(Eigen::Vector3d::Unit(c));
  EXPECT_NEAR(m.determinant(), 1.0, 1e-15);
  EXPECT_LT((m * m.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d v = RandomVector(&rng, 100);
    EXPECT_LT((BlenderToBvh(BvhToBlender(v)) - v).norm(), 1e-12);
  }
}

TEST(BvhToBlender, RotationsConvertByConjugation) {
  std::mt19937 rng(4);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond r_bvh = RandomRotation(&rng);
    const Eigen::Vector3d v = RandomVector(&rng, 10);
    const Eigen::Quaterniond r_blender = BvhToBlender(r_bvh);
    EXPECT_LT((r_blender * BvhToBlender(v) - BvhToBlender(Eigen::Vector3d(r_bvh * v))).norm(),
              1e-12);
    EXPECT_LT(BlenderToBvh(r_blender).angularDistance(r_bvh), 1e-12);
    EXPECT_NEAR(r_blender.norm(), 1.0, 1e-12);
  }
}

TEST(AxisRotation, RotatesByDegreesAboutTheNamedAxis) {
  // +90 degrees about Z takes X to Y (right-handed).
  EXPECT_LT((AxisRotation(2, 90) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
            1e-15);
  EXPECT_LT((AxisRotation(0, 90) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(),
            1e-15);
  EXPECT_LT((AxisRotation(1, 90) * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(),
            1e-15);
}

const int kTaitBryanOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

Eigen::Quaterniond FromEuler(const Eigen::Vector3d& degrees, const int order[3]) {
  return AxisRotation(order[0], degrees[0]) * AxisRotation(order[1], degrees[1]) *
         AxisRotation(order[2], degrees[2]);
}

TEST(EulerDegrees, RoundTripsRandomRotationsInAllSixOrders) {
  std::mt19937 rng(5);
  for (const auto& order : kTaitBryanOrders) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Quaterniond q = RandomRotation(&rng);
      const Eigen::Vector3d a = EulerDegrees(q, order);
      SCOPED_TRACE(testing::Message()
                   << "order " << order[0] << order[1] << order[2] << " trial " << i);
      EXPECT_LT(FromEuler(a, order).angularDistance(q), 1e-9);
      // Every Tait-Bryan rotation has two angle sets, (a0, a1, a2) and
      // (a0 + 180, 180 - a1, a2 + 180); the one returned has the smaller
      // total magnitude, each angle in [-180, 180].
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(a[k]), 180.0 + 1e-9);
      const Eigen::Vector3d other(std::remainder(a[0] + 180, 360), std::remainder(180 - a[1], 360),
                                  std::remainder(a[2] + 180, 360));
      EXPECT_LT(FromEuler(other, order).angularDistance(q), 1e-9);
      EXPECT_LE(a.cwiseAbs().sum(), other.cwiseAbs().sum() + 1e-9);
    }
  }
}

TEST(EulerDegrees, RecoversSmallAnglesExactlyInEveryOrder) {
  // Angles an animator writes: the same numbers must come back, not an
  // equivalent set (e.g. with a first angle near 180).
  const Eigen::Vector3d angles(-30, 20, 45);
  for (const auto& order : kTaitBryanOrders) {
    const Eigen::Vector3d a = EulerDegrees(FromEuler(angles, order), order);
    EXPECT_LT((a - angles).norm(), 1e-9)
        << "order " << order[0] << order[1] << order[2] << " got " << a.transpose();
  }
  const int zxy[3] = {2, 0, 1};
  EXPECT_LT(EulerDegrees(Eigen::Quaterniond::Identity(), zxy).norm(), 1e-12);
}

TEST(SwingBetween, ZeroVectorsGiveIdentity) {
  EXPECT_LT(SwingBetween(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0))
                .angularDistance(Eigen::Quaterniond::Identity()),
            1e-15);
  EXPECT_LT(SwingBetween(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero())
                .angularDistance(Eigen::Quaterniond::Identity()),
            1e-15);
}

TEST(SwingBetween, TakesFromOntoToWithTheSmallestRotation) {
  std::mt19937 rng(6);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d from = RandomVector(&rng, 3), to = RandomVector(&rng, 0.2);
    const Eigen::Quaterniond q = SwingBetween(from, to);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((q * from.normalized() - to.normalized()).norm(), 1e-12);
    // Smallest: the angle is the angle between the vectors, and the axis is
    // perpendicular to both (no twist about either).
    const double angle = std::acos(std::clamp(from.normalized().dot(to.normalized()), -1.0, 1.0));
    EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond::Identity()), angle, 1e-9);
    const Eigen::Vector3d axis = Eigen::AngleAxisd(q).axis();
    EXPECT_NEAR(axis.dot(from.normalized()), 0.0, 1e-9);
    EXPECT_NEAR(axis.dot(to.normalized()), 0.0, 1e-9);
  }
}

TEST(SwingBetween, HandlesParallelAndAntiparallelDirections) {
  const Eigen::Vector3d v(0.3, -0.2, 0.9);
  EXPECT_LT(SwingBetween(v, 5 * v).angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  const Eigen::Quaterniond flip = SwingBetween(v, -v);
  EXPECT_TRUE(flip.coeffs().allFinite());
  EXPECT_LT((flip * v + v).norm(), 1e-9);
}

double WahbaCost(const Eigen::Quaterniond& r, const std::vector<Eigen::Vector3d>& a,
                 const std::vector<Eigen::Vector3d>& b, const std::vector<double>& w) {
  double cost = 0;
  for (size_t i = 0; i < a.size(); ++i) cost += w[i] * (r * a[i] - b[i]).squaredNorm();
  return cost;
}

TEST(FitRotation, RecoversAKnownRotationFromThreeVectors) {
  std::mt19937 rng(7);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond truth = RandomRotation(&rng);
    std::vector<Eigen::Vector3d> a, b;
    for (int k = 0; k < 3; ++k) {
      a.push_back(RandomVector(&rng, 0.5));
      b.push_back(truth * a.back());
    }
    const Eigen::Quaterniond fit = FitRotation(a, b, {1.0, 2.0, 0.5});
    EXPECT_LT(fit.angularDistance(truth), 1e-9) << "trial " << i;
  }
}

TEST(FitRotation, WithNoiseIsCloseToTheTruthAndNoWorseThanIt) {
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Quaterniond truth = RandomRotation(&rng);
    std::vector<Eigen::Vector3d> a, b;
    std::vector<double> w;
    for (int k = 0; k < 40; ++k) {
      a.push_back(RandomVector(&rng, 1.0));
      b.push_back(truth * a.back() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      w.push_back(1.0 + k % 3);
    }
    const Eigen::Quaterniond fit = FitRotation(a, b, w);
    EXPECT_LT(fit.angularDistance(truth), 0.02) << "trial " << i;
    // It is the least-squares optimum: no better than the truth or any
    // small perturbation of the fit.
    const double cost = WahbaCost(fit, a, b, w);
    EXPECT_LE(cost, WahbaCost(truth, a, b, w) + 1e-12);
    for (int axis = 0; axis < 3; ++axis) {
      for (double step : {-1e-3, 1e-3}) {
        const Eigen::Quaterniond nudged =
            Eigen::Quaterniond(Eigen::AngleAxisd(step, Eigen::Vector3d::Unit(axis))) * fit;
        EXPECT_LE(cost, WahbaCost(nudged, a, b, w) + 1e-12);
      }
    }
  }
}

TEST(FitRotation, ReturnsAProperRotationForMirroredTargets) {
  // b is a reflection of a: the best proper rotation, never a reflection.
  const std::vector<Eigen::Vector3d> a = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<Eigen::Vector3d> b = {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Eigen::Quaterniond fit = FitRotation(a, b, {1, 1, 1});
  EXPECT_NEAR(fit.toRotationMatrix().determinant(), 1.0, 1e-12);
  EXPECT_NEAR(fit.norm(), 1.0, 1e-12);
}

TEST(Canonical, MakesWNonNegativeWithoutChangingTheRotation) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(-0.5, 0.5, -0.5, 0.5);
  const Eigen::Quaterniond c = Canonical(q);
  EXPECT_GE(c.w(), 0.0);
  EXPECT_LT(c.angularDistance(q), 1e-12);
  EXPECT_EQ(Canonical(c).coeffs(), c.coeffs());
}

TEST(AngleBetween, IsTheRelativeRotationAngleAndIgnoresSign) {
  const Eigen::Quaterniond a = AxisRotation(0, 10), b = AxisRotation(0, 70);
  EXPECT_NEAR(AngleBetween(a, b), M_PI / 3, 1e-12);
  const Eigen::Quaterniond minus_b(-b.w(), -b.x(), -b.y(), -b.z());
  EXPECT_NEAR(AngleBetween(a, minus_b), M_PI / 3, 1e-12);
}

}  // namespace
}  // namespace poise
