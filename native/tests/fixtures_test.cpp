// The committed real clips (fixtures/mocap, see fixtures/README.md): one of
// each skeleton family of the shared corpus, so that detection, units and the
// root convention stay tested when the corpus is absent.

#include <gtest/gtest.h>

#include <string>

#include "poise/retarget.h"

namespace poise {
namespace {

const std::string kMocap = std::string(POISE_FIXTURES_DIR) + "/mocap/";

struct FixtureCase {
  const char* file;
  const char* family;
  LengthUnit unit;
  RootPositionMode root_mode;
  int source_frames;
  double source_fps;
};

void PrintTo(const FixtureCase& c, std::ostream* os) { *os << c.file; }

class Fixture : public testing::TestWithParam<FixtureCase> {};

TEST_P(Fixture, RetargetsWithTheExpectedFamilyUnitsAndRootMode) {
  const FixtureCase& c = GetParam();
  const RetargetResult r = LoadRigClip(kMocap + c.file);
  const RetargetReport& report = r.report;
  EXPECT_EQ(report.map.family, c.family);
  EXPECT_EQ(report.source_unit, c.unit) << report.unit_reason;
  EXPECT_EQ(report.root_mode, c.root_mode) << report.root_reason;
  EXPECT_EQ(report.source_frames, c.source_frames);
  EXPECT_NEAR(report.source_fps, c.source_fps, 0.01);
  // Two seconds at 30 fps: 60 frames (the 60 fps clip has 120).
  EXPECT_EQ(r.clip.frame_count(), 60);
  EXPECT_LT(report.mean_joint_error_m, 0.01);
  // A standing adult, feet near the floor, Z up.
  const double hips = r.clip.poses[0].root_position.z();
  EXPECT_GT(hips, 0.8);
  EXPECT_LT(hips, 1.15);
}

INSTANTIATE_TEST_SUITE_P(
    Mocap, Fixture,
    testing::Values(FixtureCase{"wd2_WalkForwardNormal00_60f.bvh", "woody2-20",
                                LengthUnit::kCentimetre, RootPositionMode::kAbsolute, 60, 30},
                    FixtureCase{"wd2_cross_walk_0d_01_60f.bvh", "woody2-26", LengthUnit::kInch,
                                RootPositionMode::kAbsolute, 60, 30},
                    FixtureCase{"69_01_1_60f.bvh", "cmu22", LengthUnit::kCentimetre,
                                RootPositionMode::kAbsolute, 60, 30},
                    FixtureCase{"002_04_120f.bvh", "iclone-cc3", LengthUnit::kCentimetre,
                                RootPositionMode::kOffsetPlusChannels, 120, 60}),
    [](const testing::TestParamInfo<FixtureCase>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

}  // namespace
}  // namespace poise
