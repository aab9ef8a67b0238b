// Path filters and keyed paths against closed forms.
#include "poise/rig/path_filter.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "poise/motion/keyed_path.h"

namespace poise {
namespace {

TEST(SmoothPath, KeepsAStraightLineAtConstantSpeed) {
  std::vector<Eigen::Vector3d> line;
  for (int f = 0; f < 200; ++f) line.emplace_back(0.04 * f, -0.02 * f, 0.9);
  const auto smooth = SmoothPath(line, 10, 5);
  for (int f = 40; f < 160; ++f) EXPECT_LT((smooth[f] - line[f]).norm(), 1e-9) << f;
}

TEST(SmoothPath, AttenuatesASwayAsTheGaussiansFrequencyResponseSays) {
  // A 1 Hz sway sideways and a 2 Hz bob; a Gaussian of sigma frames passes
  // exp(-(2 pi f sigma / fps)^2 / 2) of each.
  std::vector<Eigen::Vector3d> path;
  for (int f = 0; f < 600; ++f) {
    const double t = f / 30.0;
    path.emplace_back(0.03 * std::sin(2 * M_PI * t), 0, 0.9 + 0.015 * std::sin(4 * M_PI * t));
  }
  const auto smooth = SmoothPath(path, 10, 5);
  const double gain_x = std::exp(-0.5 * std::pow(2 * M_PI * 1.0 * 10 / 30, 2));
  const double gain_z = std::exp(-0.5 * std::pow(2 * M_PI * 2.0 * 5 / 30, 2));
  double peak_x = 0, peak_z = 0;
  for (int f = 100; f < 500; ++f) {
    peak_x = std::max(peak_x, std::abs(smooth[f].x()));
    peak_z = std::max(peak_z, std::abs(smooth[f].z() - 0.9));
  }
  EXPECT_NEAR(peak_x, 0.03 * gain_x, 2e-4);
  EXPECT_NEAR(peak_z, 0.015 * gain_z, 2e-4);
  EXPECT_LT(gain_x, 0.12) << "a 3 cm sway keeps under 4 mm";
}

TEST(SmoothPath, ZeroSigmaLeavesTheAxisAlone) {
  std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {1, 2, 3}, {0, 0, 0}};
  EXPECT_EQ(SmoothPath(path, 0, 0), path);
}

TEST(HeadingsOfTravel, FaceTheDirectionOfMotionAndHoldItWhileStanding) {
  std::vector<Eigen::Vector3d> path;
  for (int f = 0; f < 30; ++f) path.emplace_back(0, 0, 0.9);          // stand
  for (int f = 0; f < 60; ++f) path.emplace_back(0.04 * f, 0, 0.9);   // +X at 1.2 m/s
  for (int f = 0; f < 60; ++f) path.emplace_back(0.04 * 59, 0, 0.9);  // stop
  const auto h = HeadingsOfTravel(path);
  EXPECT_NEAR(h[0], M_PI / 2, 1e-6) << "standing before moving faces where it will go";
  EXPECT_NEAR(h[60], M_PI / 2, 1e-6) << "+X is a heading of 90 degrees";
  EXPECT_NEAR(h.back(), M_PI / 2, 1e-6) << "held once stopped";
  const auto still = HeadingsOfTravel(std::vector<Eigen::Vector3d>(20, {1, 2, 0.9}));
  for (double v : still) EXPECT_EQ(v, 0);
}

TEST(SmoothHeadings, AreContinuousAcrossPi) {
  std::vector<double> h;
  for (int f = 0; f < 100; ++f) h.push_back(std::remainder(3.0 + 0.02 * f, 2 * M_PI));
  const auto s = SmoothHeadings(h, 5);
  for (int f = 20; f < 80; ++f) EXPECT_NEAR(s[f], 3.0 + 0.02 * f, 1e-3) << f;
}

TEST(MonotoneCubic, PassesThroughTheKeysAndNeverOvershoots) {
  const std::vector<double> t = {0, 1, 2, 3, 4}, v = {0, 0, 1, 1, 1};
  for (size_t i = 0; i < t.size(); ++i) EXPECT_DOUBLE_EQ(MonotoneCubic(t, v, t[i]), v[i]);
  for (double x = 0; x <= 4; x += 0.01) {
    const double y = MonotoneCubic(t, v, x);
    EXPECT_GE(y, -1e-12);
    EXPECT_LE(y, 1 + 1e-12) << "an ease into a stop does not overshoot it, at " << x;
  }
  EXPECT_DOUBLE_EQ(MonotoneCubic(t, v, -1), 0);
  EXPECT_DOUBLE_EQ(MonotoneCubic(t, v, 9), 1);
  // A straight line is reproduced.
  EXPECT_NEAR(MonotoneCubic({0, 1, 2}, {0, 2, 4}, 1.5), 3, 1e-12);
}

TEST(SamplePath, SamplesAt30FpsFromTheFirstKeyToTheLast) {
  KeyedPath path;
  path.keys = {{0, {0, 0, 0}}, {1, {0, -1, -0.2}}, {2, {0, -2, -0.2}}};
  const SampledPath s = SamplePath(path, 0.9);
  ASSERT_EQ(s.com.size(), 61u);
  EXPECT_NEAR(s.com[30].y(), -1, 1e-12);
  EXPECT_NEAR(s.com[30].z(), 0.7, 1e-12) << "the height is standing plus the offset";
  EXPECT_TRUE(s.headings.empty()) << "no facing unless the path gives it";
}

TEST(KeyLikeAnAnimator, TakesTheSwayOutOfACapturedPath) {
  std::vector<Eigen::Vector3d> path;
  for (int f = 0; f < 300; ++f) {
    path.emplace_back(0.03 * std::sin(2 * M_PI * f / 30.0), -0.04 * f, 0.9);
  }
  const auto keyed = KeyLikeAnAnimator(path);
  double sway = 0, along = 0;
  for (int f = 30; f < 270; ++f) {
    sway = std::max(sway, std::abs(keyed[f].x()));
    along = std::max(along, std::abs(keyed[f].y() - path[f].y()));
  }
  EXPECT_LT(sway, 0.005) << "a 3 cm step sway is gone";
  EXPECT_LT(along, 0.002) << "the travel is kept";
}

TEST(LoadPathSuite, SaysWhichPathAndKeyIsMalformed) {
  const std::string file = testing::TempDir() + "/bad_suite.json";
  {
    std::ofstream out(file);
    out << R"({"paths": [{"name": "a", "kind": "walk", "keys": [[0, 0, 0, 0], [0, 1, 0, 0]]}]})";
  }
  try {
    LoadPathSuite(file);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("path 0 (a): key 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadPathSuite(testing::TempDir() + "/no_such_suite.json"), std::runtime_error);
  std::remove(file.c_str());
}

TEST(LoadPathSuite, ReadsTheShippedSuite) {
  const auto suite = LoadPathSuite(std::string(POISE_SOURCE_PATHS) + "/suite.json");
  ASSERT_GE(suite.size(), 15u);
  for (const KeyedPath& p : suite) {
    EXPECT_FALSE(p.keys.empty()) << p.name;
    const SampledPath s = SamplePath(p, 0.9);
    // Every path starts from standing: in place for its first half second
    // (the crouching walk lowers the COM meanwhile).
    EXPECT_LT((s.com[15] - s.com[0]).head<2>().norm(), 1e-9) << p.name;
  }
}

}  // namespace
}  // namespace poise
