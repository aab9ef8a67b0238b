// The torch-free network runtime against LibTorch's PoseNetwork, the
// reference: per preset on random inputs, incremental against whole, and a
// whole generated clip through each. Also the shared encoder: what training's
// rollout tracks feed the network is what a bake feeds it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "poise/eval/rollout_tracks.h"
#include "poise/learn/torch_reference.h"
#include "poise/motion/keyed_path.h"
#include "poise/motion/motion_generator.h"
#include "poise/net/network_runtime.h"
#include "poise_test_paths.h"
#include "torch_model.h"

namespace poise {
namespace {

namespace fs = std::filesystem;

// A network of the shipped shape (H = 90, the poise preset's hidden 512) with
// LibTorch's random initial weights and a spread-out normalisation, so every
// channel matters.
std::shared_ptr<Model> RandomModel(Preset preset, unsigned seed) {
  torch::manual_seed(seed);
  const FeatureLayout layout = FeatureLayout::For(preset, 90);
  PoseNetworkOptions options;
  options.pose_size = layout.pose_size();
  options.history = layout.history;
  options.com_size = layout.com_size();
  options.output_size = layout.output_size();
  options.hidden = preset == Preset::kPaper ? 256 : 512;
  options.fc_relu = preset == Preset::kPoise;
  TorchModel m(layout, options);
  m.norm.pose_mean = torch::randn({options.pose_size}) * 0.3;
  m.norm.pose_std = torch::rand({options.pose_size}) + 0.5;
  m.norm.com_mean = torch::randn({options.com_size}) * 0.3;
  m.norm.com_std = torch::rand({options.com_size}) + 0.5;
  m.norm.out_mean = torch::randn({options.output_size});
  m.norm.out_std = torch::rand({options.output_size}) + 0.5;
  m.skeleton = DefaultRigSkeleton();
  m.standing_pose.root_position = {0, 0, 0.95};
  return m.ToModel();
}

std::vector<float> Random(size_t n, std::mt19937* rng) {
  std::normal_distribution<float> normal(0.f, 1.f);
  std::vector<float> v(n);
  for (float& x : v) x = normal(*rng);
  return v;
}

float MaxDifference(const std::vector<float>& a, const std::vector<float>& b) {
  float d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// The runtime's whole network against LibTorch's on `trials` random inputs:
// the largest output difference, and the largest output (to know the
// comparison means something).
struct Comparison {
  float worst = 0, scale = 0;
};
Comparison CompareWithLibTorch(const Model& model, int trials, unsigned seed) {
  TorchReference reference(model);
  NetworkWorkspace workspace(model.runtime());
  const FeatureLayout& layout = model.layout();
  std::mt19937 rng(seed);
  Comparison c;
  std::vector<float> fast(layout.output_size()), torch_out(layout.output_size());
  for (int trial = 0; trial < trials; ++trial) {
    const auto history = Random(static_cast<size_t>(layout.history) * layout.pose_size(), &rng);
    const auto control = Random(layout.com_size(), &rng);
    model.runtime().Run(history.data(), control.data(), fast.data(), &workspace);
    reference.Run(history.data(), control.data(), torch_out.data());
    c.worst = std::max(c.worst, MaxDifference(fast, torch_out));
    for (float v : torch_out) c.scale = std::max(c.scale, std::abs(v));
  }
  return c;
}

TEST(NetworkRuntime, MatchesLibTorchOnRandomInputsForEveryPreset) {
  for (Preset preset : {Preset::kPaper, Preset::kPoise}) {
    const Comparison c = CompareWithLibTorch(*RandomModel(preset, 11), 20, 5);
    EXPECT_LT(c.worst, 1e-4) << PresetName(preset);
    EXPECT_GT(c.scale, 0.5) << "outputs too small to compare";
  }
}

TEST(NetworkRuntime, ShippedModelsMatchLibTorch) {
  for (const char* path : {POISE_SHIPPED_MODEL, POISE_PAPER_MODEL}) {
    const Comparison c = CompareWithLibTorch(*Model::Load(path), 5, 9);
    EXPECT_LT(c.worst, 1e-4) << path;
    EXPECT_GT(c.scale, 0.1) << path;
  }
}

RigPose RandomPose(std::mt19937* rng) {
  std::normal_distribution<double> n(0, 1);
  RigPose p;
  p.root_position = {n(*rng), n(*rng), 0.9 + 0.05 * n(*rng)};
  for (auto& q : p.local_rotations) {
    q = Eigen::Quaterniond(Eigen::Vector4d(n(*rng), n(*rng), n(*rng), n(*rng)).normalized());
  }
  return p;
}

TEST(NetworkRuntime, IncrementalStepEqualsTheWholeNetwork) {
  // Through cache rebuilds (Clear), compaction (more than 2H pushes), one and
  // several new poses between runs.
  for (Preset preset : {Preset::kPaper, Preset::kPoise}) {
    const auto model = RandomModel(preset, 3);
    const FeatureLayout& layout = model->layout();
    HistoryWindow window(layout);
    NetworkWorkspace incremental(model->runtime()), whole(model->runtime());
    std::mt19937 rng(2);
    std::vector<float> history(static_cast<size_t>(layout.history) * layout.pose_size());
    std::vector<float> a(layout.output_size()), b(layout.output_size());
    const auto control = Random(layout.com_size(), &rng);
    for (int k = 0; k < layout.history; ++k) window.Push(RandomPose(&rng));
    float worst = 0;
    for (int step = 0; step < 400; ++step) {
      const int pushes = step % 37 == 5 ? 3 : 1;
      if (step == 150) {
        window.Clear();
        for (int k = 0; k < layout.history; ++k) window.Push(RandomPose(&rng));
      }
      for (int k = 0; k < pushes; ++k) window.Push(RandomPose(&rng));
      const BodyFrame frame = BodyFrameOf(window.back());
      model->runtime().Run(window, frame, control.data(), a.data(), &incremental);
      window.Encode(frame, history.data());
      model->runtime().Run(history.data(), control.data(), b.data(), &whole);
      worst = std::max(worst, MaxDifference(a, b));
    }
    EXPECT_LT(worst, 1e-5) << PresetName(preset);
  }
}

TEST(NetworkRuntime, RefusesAWorkspaceOfAnotherModelAndAWindowNotFull) {
  const auto a = RandomModel(Preset::kPoise, 1), b = RandomModel(Preset::kPoise, 2);
  NetworkWorkspace workspace(b->runtime());
  HistoryWindow window(a->layout());
  std::vector<float> control(a->layout().com_size()), out(a->layout().output_size());
  window.Push(a->standing_pose());
  EXPECT_THROW(a->runtime().Run(window, BodyFrame{}, control.data(), out.data(), &workspace),
               std::invalid_argument);
  NetworkWorkspace own(a->runtime());
  try {
    a->runtime().Run(window, BodyFrame{}, control.data(), out.data(), &own);
    ADD_FAILURE() << "a window of one pose ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds 1 poses"), std::string::npos) << e.what();
  }
}

TEST(NetworkRuntime, CountsTheMultiplyAddsOfEachLayer) {
  const auto model = Model::Load(POISE_SHIPPED_MODEL);
  // Shipped: H 90, K 10, 93 channels (9 frame-dependent), 32/64/128, 467 -> 512 -> 96.
  const int64_t conv0 = 81 * 32 * 93 * 10, conv1 = 31 * 64 * 32 * 10, conv2 = 6 * 128 * 64 * 10;
  const int64_t fc = 512 * 467 + 96 * 512;
  EXPECT_EQ(model->runtime().MultiplyAddsFull(), conv0 + conv1 + conv2 + fc);
  EXPECT_EQ(model->runtime().MultiplyAddsIncremental(),
            81 * 32 * 9 * 10 + 32 * 84 * 10 + conv1 + conv2 + fc);
}

// The largest difference between two clips' root positions (m) and joint
// rotations (quaternion components, sign-aligned).
double ClipDifference(const std::vector<RigPose>& a, const std::vector<RigPose>& b) {
  double d = 0;
  for (size_t f = 0; f < a.size(); ++f) {
    d = std::max(d, (a[f].root_position - b[f].root_position).cwiseAbs().maxCoeff());
    for (int j = 0; j < kRigJointCount; ++j) {
      const Eigen::Quaterniond& p = a[f].local_rotations[j];
      Eigen::Quaterniond q = b[f].local_rotations[j];
      if (p.dot(q) < 0) q.coeffs() = -q.coeffs();
      d = std::max(d, (p.coeffs() - q.coeffs()).cwiseAbs().maxCoeff());
    }
  }
  return d;
}

TEST(NetworkRuntime, AWholeGeneratedClipIsLibTorchsWithin1e4) {
  // 10 s from standing on a keyed walk that stops and turns: every part of a
  // bake (phase, planting, smoothing, the COM constraint) runs on the outputs.
  KeyedPath keyed;
  keyed.keys = {{0, {0, 0, 0}, 0},
                {2, {1.2, 0, 0}, 0},
                {5, {2.5, 1.5, 0}, 0},
                {8, {2.5, 1.5, 0}, 0},
                {10, {1.5, 2.0, -0.15}, 0}};
  for (const char* path : {POISE_SHIPPED_MODEL, POISE_PAPER_MODEL}) {
    const auto model = Model::Load(path);
    const std::vector<Eigen::Vector3d> com = SamplePath(keyed, 0.95).com;
    GeneratorOptions fast, reference;
    reference.network = std::make_shared<TorchReference>(*model);
    const auto a = GenerateMotion(model, com, {}, fast);
    const auto b = GenerateMotion(model, com, {}, reference);
    ASSERT_EQ(a.size(), com.size());
    ASSERT_EQ(b.size(), com.size());
    EXPECT_LT(ClipDifference(a, b), 1e-4) << path;
    // The clip moves: the comparison is not between two standing poses.
    EXPECT_GT((a.back().root_position - a.front().root_position).norm(), 1.0) << path;
  }
}

TEST(ModelFile, TheShippedModelSavesBackWithTheSameTensorsAndHeader) {
  // Reading and writing a model file is torch-free now. Its tensors come back
  // byte for byte; the header the same but for the standing pose's
  // quaternions, which are normalised on loading (last digits).
  const auto model = Model::Load(POISE_SHIPPED_MODEL);
  const fs::path copy = fs::temp_directory_path() / "poise_runtime_test_copy.pmdl";
  model->Save(copy.string());
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string original = bytes(POISE_SHIPPED_MODEL), saved = bytes(copy);
  auto header_end = [](const std::string& file) {
    uint64_t size;
    std::memcpy(&size, file.data() + 12, 8);
    return 20 + size;
  };
  ASSERT_GT(original.size(), 1000000u);
  EXPECT_EQ(original.substr(header_end(original), original.size() - header_end(original) - 8),
            saved.substr(header_end(saved), saved.size() - header_end(saved) - 8));
  EXPECT_NEAR(static_cast<double>(header_end(saved)), static_cast<double>(header_end(original)),
              16);
  const auto again = Model::Load(copy.string());
  EXPECT_EQ(again->training_json(), model->training_json());
  EXPECT_EQ(again->Describe(), model->Describe());
  fs::remove(copy);
}

TEST(SharedEncoder, RolloutTracksFeedTheNetworkWhatABakeFeedsIt) {
  // A rollout track's history as training writes it, against EncodePose
  // pose by pose (the independent method) in the body frame of the track's
  // last pose, after the track has appended one generated pose.
  const FeatureLayout layout = FeatureLayout::For(Preset::kPoise, 20);
  std::mt19937 rng(4);
  DataClip clip;
  clip.clip.skeleton = DefaultRigSkeleton();
  for (int f = 0; f < 80; ++f) clip.clip.poses.push_back(RandomPose(&rng));
  PrepareDataClip(layout, &clip);
  const std::vector<DataClip> clips = {clip};
  const int tracks_count = 6, h = layout.history, p = layout.pose_size();
  const int o = layout.output_size();
  RolloutTracks tracks(&clips, layout, tracks_count, 8);
  // Made-up predictions: the capture's next root (so no track drifts and
  // restarts), random rotations.
  std::vector<float> outputs(tracks_count * o);
  std::vector<int> before(tracks_count);
  std::vector<RigPose> predicted(tracks_count);
  for (int i = 0; i < tracks_count; ++i) {
    before[i] = tracks.frame(i);
    RigPose pose = RandomPose(&rng);
    pose.root_position = clip.clip.poses[before[i]].root_position;
    const BodyFrame frame = BodyFrameOf(clip.clip.poses[before[i] - 1]);
    EncodePose(layout, pose, frame, &outputs[i * o]);
    predicted[i] = DecodePose(layout, &outputs[i * o], frame);
  }
  tracks.Advance(outputs.data(), o);
  std::vector<float> history(tracks_count * h * p), control(tracks_count * layout.com_size());
  std::vector<float> target(tracks_count * o), expected(p);
  tracks.WriteSamples(history.data(), control.data(), target.data());
  int compared = 0;
  for (int i = 0; i < tracks_count; ++i) {
    if (tracks.frame(i) != before[i] + 1) continue;  // restarted at the clip's end
    ++compared;
    const BodyFrame frame = BodyFrameOf(predicted[i]);
    for (int k = 0; k < h; ++k) {
      const RigPose& pose =
          k == h - 1 ? predicted[i] : clip.clip.poses[std::max(0, before[i] - h + 1 + k)];
      EncodePose(layout, pose, frame, expected.data());
      const float* row = &history[(static_cast<size_t>(i) * h + k) * p];
      for (int c = 0; c < p; ++c) ASSERT_NEAR(row[c], expected[c], 1e-5) << k << " " << c;
    }
  }
  EXPECT_GE(compared, 3);
}

}  // namespace
}  // namespace poise
