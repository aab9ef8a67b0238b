// The history window and the feature encoder it shares with training:
// re-expressing stored identity-frame features in a body frame must give
// what EncodePose gives pose by pose, for both presets.
#include "poise/net/history_window.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace poise {
namespace {

RigPose RandomPose(std::mt19937* rng) {
  std::normal_distribution<double> n(0, 1);
  RigPose p;
  p.root_position = {3 * n(*rng), 3 * n(*rng), 0.9 + 0.05 * n(*rng)};
  for (auto& q : p.local_rotations) {
    q = Eigen::Quaterniond(Eigen::Vector4d(n(*rng), n(*rng), n(*rng), n(*rng)).normalized());
  }
  return p;
}

TEST(HistoryWindow, EncodesWhatEncodePoseGivesPoseByPoseInAnyFrame) {
  for (Preset preset : {Preset::kPaper, Preset::kPoise}) {
    const FeatureLayout layout = FeatureLayout::For(preset, 12);
    const int p = layout.pose_size();
    HistoryWindow window(layout);
    std::mt19937 rng(1);
    std::vector<RigPose> pushed;
    for (int k = 0; k < 30; ++k) {  // more than H: the ring wraps
      pushed.push_back(RandomPose(&rng));
      window.Push(pushed.back());
    }
    ASSERT_TRUE(window.full());
    const BodyFrame frame{{0.7, -2.0, 0}, 2.4};
    std::vector<float> encoded(12 * p), expected(p);
    window.Encode(frame, encoded.data());
    const auto& dependent = FrameDependentChannels(layout);
    std::vector<float> frame_dependent(12 * dependent.size());
    window.EncodeFrameDependent(frame, frame_dependent.data());
    for (int k = 0; k < 12; ++k) {
      const RigPose& pose = pushed[18 + k];  // the oldest held is the 19th pushed
      EXPECT_EQ(window.pose(k).root_position, pose.root_position);
      EncodePose(layout, pose, frame, expected.data());
      for (int c = 0; c < p; ++c) {
        EXPECT_NEAR(encoded[k * p + c], expected[c], 2e-6) << PresetName(preset) << k << " " << c;
      }
      for (size_t i = 0; i < dependent.size(); ++i) {
        EXPECT_EQ(frame_dependent[k * dependent.size() + i], encoded[k * p + dependent[i]]);
      }
    }
  }
}

TEST(HistoryWindow, OnlyTheRootAndHipsDependOnTheBodyFrame) {
  // The split the incremental network relies on: every channel outside
  // FrameDependentChannels is the same in two different frames.
  for (Preset preset : {Preset::kPaper, Preset::kPoise}) {
    const FeatureLayout layout = FeatureLayout::For(preset, 4);
    std::mt19937 rng(2);
    const RigPose pose = RandomPose(&rng);
    std::vector<float> a(layout.pose_size()), b(layout.pose_size());
    EncodePose(layout, pose, BodyFrame{{1, 2, 0}, 0.3}, a.data());
    EncodePose(layout, pose, BodyFrame{{-4, 0.5, 0}, -2.0}, b.data());
    const auto& dependent = FrameDependentChannels(layout);
    int differing = 0;
    for (int c = 0; c < layout.pose_size(); ++c) {
      const bool depends = std::find(dependent.begin(), dependent.end(), c) != dependent.end();
      if (depends) {
        differing += std::abs(a[c] - b[c]) > 1e-6;  // the z components do not turn with yaw
      } else {
        EXPECT_EQ(a[c], b[c]) << PresetName(preset) << " channel " << c;
      }
    }
    // Root x, y and the Hips' horizontal components: 4 of 6 (paper; the
    // axis-angle mixes), 6 of 9 (poise).
    EXPECT_GE(differing, preset == Preset::kPaper ? 4 : 6) << PresetName(preset);
  }
}

TEST(HistoryWindow, CountsPushesAndClears) {
  const FeatureLayout layout = FeatureLayout::For(Preset::kPoise, 3);
  HistoryWindow window(layout);
  std::mt19937 rng(3);
  EXPECT_EQ(window.size(), 0);
  for (int k = 0; k < 5; ++k) window.Push(RandomPose(&rng));
  EXPECT_EQ(window.size(), 3);
  EXPECT_EQ(window.pushed(), 5u);
  const uint64_t epoch = window.epoch();
  window.Clear();
  EXPECT_EQ(window.size(), 0);
  EXPECT_EQ(window.epoch(), epoch + 1);
  const RigPose last = RandomPose(&rng);
  window.Push(last);
  EXPECT_EQ(window.back().root_position, last.root_position);
}

}  // namespace
}  // namespace poise
