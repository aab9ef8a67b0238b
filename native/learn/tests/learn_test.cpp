// Tests of the learning library: data set windows against a hand-built clip,
// feature round trips, the model file (round trip and every way it can be
// bad), a tiny model that learns, and generation that is deterministic and
// never returns NaN.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dataset.h"
#include "model_impl.h"
#include "poise/motion_generator.h"
#include "poise/training.h"

namespace poise {
namespace {

namespace fs = std::filesystem;

// A clip walking along +X at 3 m/s (0.1 m per frame), facing -Y, with a bent
// left elbow; the COM follows the root.
DataClip HandBuiltClip(const FeatureLayout& layout, int frames) {
  DataClip c;
  c.clip.skeleton = DefaultRigSkeleton();
  for (int f = 0; f < frames; ++f) {
    RigPose p;
    p.root_position = {0.1 * f, 0.0, 0.9};
    p.local_rotations[kLeftForeArm] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
    c.clip.poses.push_back(p);
  }
  PrepareDataClip(layout, &c);
  return c;
}

TEST(DataSetWindow, HistoryIsThePreviousPosesInThePreviousRootsFrame) {
  const FeatureLayout layout = FeatureLayout::For(Preset::kPoise, 10);
  const DataClip c = HandBuiltClip(layout, 40);
  const int p = layout.pose_size();
  std::vector<float> history(10 * p), com(layout.com_size()), target(layout.output_size());
  const int t = 25;
  WriteSample(layout, c, t, history.data(), com.data(), target.data());
  // Frame of t-1: origin (2.4, 0, 0), heading 0. History slot k is frame t-10+k.
  for (int k = 0; k < 10; ++k) {
    const int f = t - 10 + k;
    EXPECT_NEAR(history[k * p + 0], 0.1 * f - 2.4, 1e-6) << "slot " << k;
    EXPECT_NEAR(history[k * p + 1], 0.0, 1e-6);
    EXPECT_NEAR(history[k * p + 2], 0.9, 1e-6);
    // Hips relative to the frame: identity -> 6D (1,0,0, 0,1,0).
    EXPECT_NEAR(history[k * p + 3], 1.0, 1e-6);
    EXPECT_NEAR(history[k * p + 7], 1.0, 1e-6);
  }
  EXPECT_NEAR(target[0], 0.1, 1e-6) << "the target root is one step ahead of the frame";
  // COM at t, t+5, t+10, t+20: 0.1 m per frame ahead of the root's frame.
  const double com_dx = c.com[t].x() - 2.4;
  EXPECT_NEAR(com[0], com_dx, 1e-6);
  EXPECT_NEAR(com[3], com_dx + 0.5, 1e-6);
  EXPECT_NEAR(com[9], c.com[std::min(t + 20, 39)].x() - 2.4, 1e-6) << "clamped to the last frame";
}

TEST(DataSetWindow, StartOfClipIsPaddedWithTheFirstPose) {
  const FeatureLayout layout = FeatureLayout::For(Preset::kPoise, 10);
  const DataClip c = HandBuiltClip(layout, 20);
  const int p = layout.pose_size();
  std::vector<float> history(10 * p), com(layout.com_size()), target(layout.output_size());
  WriteSample(layout, c, 3, history.data(), com.data(), target.data());
  for (int k = 0; k < 7; ++k)
    EXPECT_NEAR(history[k * p], -0.2, 1e-6) << "slot " << k << " repeats frame 0";
  EXPECT_NEAR(history[9 * p], 0.0, 1e-6) << "the last slot is frame 2";
}

TEST(PoseFeatures, EncodeDecodeRoundTripsForBothPresets) {
  RigPose pose;
  pose.root_position = {1.0, -2.0, 0.9};
  for (int j = 0; j < kRigJointCount; ++j) {
    pose.local_rotations[j] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * (j + 1), Eigen::Vector3d(1, j, 2).normalized()));
  }
  BodyFrame frame;
  frame.origin = {0.5, 0.5, 0};
  frame.yaw = 0.7;
  for (Preset preset : {Preset::kPaper, Preset::kPoise}) {
    const FeatureLayout layout = FeatureLayout::For(preset, 90);
    std::vector<float> f(layout.pose_size());
    EncodePose(layout, pose, frame, f.data());
    const RigPose back = DecodePose(layout, f.data(), frame);
    EXPECT_LT((back.root_position - pose.root_position).norm(), 1e-5) << PresetName(preset);
    for (int j = 0; j < kRigJointCount; ++j) {
      EXPECT_LT(back.local_rotations[j].angularDistance(pose.local_rotations[j]), 1e-5)
          << PresetName(preset) << " joint " << RigJointName(j);
    }
  }
}

std::shared_ptr<Model> RandomModel(Preset preset) {
  torch::manual_seed(7);
  const FeatureLayout layout = FeatureLayout::For(preset, 72);
  PoseNetworkOptions options;
  options.pose_size = layout.pose_size();
  options.history = layout.history;
  options.com_size = layout.com_size();
  options.output_size = layout.output_size();
  options.hidden = 32;
  auto impl = std::make_unique<ModelImpl>(layout, options);
  impl->skeleton = DefaultRigSkeleton();
  impl->standing_pose.root_position = {0, 0, 0.95};
  impl->norm.out_std = impl->norm.out_std * 0.01;  // small, smooth random motion
  return ModelImpl::MakeModel(std::move(impl));
}

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() / ("poise_test_" + name);
}

TEST(ModelFile, MissingFileSaysHowToGetAModel) {
  try {
    Model::Load("/nonexistent/model.pmdl");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.pmdl: no such model file"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModelFile, TextFileIsNotAPoiseModel) {
  const fs::path path = TempPath("text.pmdl");
  std::ofstream(path) << "hello";
  EXPECT_THROW(
      {
        try {
          Model::Load(path.string());
        } catch (const ModelError& e) {
          EXPECT_NE(std::string(e.what()).find("not a Poise model"), std::string::npos) << e.what();
          throw;
        }
      },
      ModelError);
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteAll(const fs::path& path, const std::string& data) {
  std::ofstream(path, std::ios::binary) << data;
}

std::string LoadError(const fs::path& path) {
  try {
    Model::Load(path.string());
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, TruncatedOtherVersionAndCorruptFilesAreRefused) {
  const fs::path path = TempPath("good.pmdl");
  RandomModel(Preset::kPoise)->Save(path.string());
  const std::string good = ReadAll(path);
  const fs::path bad = TempPath("bad.pmdl");

  WriteAll(bad, good.substr(0, good.size() / 2));
  EXPECT_NE(LoadError(bad).find("truncated"), std::string::npos) << LoadError(bad);

  std::string other = good;
  other[8] = 99;  // format version
  WriteAll(bad, other);
  EXPECT_NE(LoadError(bad).find("format version 99"), std::string::npos) << LoadError(bad);

  std::string corrupt = good;
  corrupt[corrupt.size() - 100] ^= 0x55;  // inside the last tensor
  WriteAll(bad, corrupt);
  EXPECT_NE(LoadError(bad).find("corrupt"), std::string::npos) << LoadError(bad);
}

TEST(ModelFile, SaveLoadRoundTripPredictsTheSame) {
  for (Preset preset : {Preset::kPaper, Preset::kPoise}) {
    auto model = RandomModel(preset);
    const fs::path path = TempPath(std::string("round_") + PresetName(preset) + ".pmdl");
    model->Save(path.string());
    auto loaded = Model::Load(path.string());
    EXPECT_EQ(loaded->preset(), PresetName(preset));
    EXPECT_EQ(loaded->history(), 72);
    torch::manual_seed(3);
    const FeatureLayout& layout = model->impl().layout;
    const torch::Tensor h = torch::randn({4, layout.history, layout.pose_size()});
    const torch::Tensor c = torch::randn({4, layout.com_size()});
    EXPECT_TRUE(torch::equal(model->impl().Predict(h, c), loaded->impl().Predict(h, c)))
        << PresetName(preset);
  }
}

std::vector<Eigen::Vector3d> StraightComPath(int frames) {
  std::vector<Eigen::Vector3d> path;
  for (int f = 0; f < frames; ++f) path.emplace_back(0.0, -0.04 * f, 0.9);  // 1.2 m/s along -Y
  return path;
}

TEST(Generation, IsDeterministicAndFinite) {
  auto model = RandomModel(Preset::kPoise);
  const auto path = StraightComPath(120);
  const auto a = GenerateMotion(model, path, {});
  const auto b = GenerateMotion(model, path, {});
  ASSERT_EQ(a.size(), path.size());
  for (size_t f = 0; f < a.size(); ++f) {
    ASSERT_TRUE(a[f].root_position.allFinite()) << "frame " << f;
    EXPECT_EQ(a[f].root_position, b[f].root_position) << "frame " << f;
    for (int j = 0; j < kRigJointCount; ++j) {
      EXPECT_EQ(a[f].local_rotations[j].coeffs(), b[f].local_rotations[j].coeffs());
    }
  }
}

TEST(Generation, RefusesNonFiniteComAndClampsJumps) {
  auto model = RandomModel(Preset::kPoise);
  auto path = StraightComPath(60);
  path[30].x() = NAN;
  EXPECT_THROW(GenerateMotion(model, path, {}), std::invalid_argument);
  path[30].x() = 50.0;  // a 50 m jump for one frame
  GeneratorStats stats;
  const auto poses = GenerateMotion(model, path, {}, {}, {}, &stats);
  EXPECT_GE(stats.clamped_com_frames, 1);
  for (const RigPose& p : poses) ASSERT_TRUE(p.root_position.allFinite());
  // With the COM as a hard constraint the root can never jump 50 m.
  for (size_t f = 1; f < poses.size(); ++f) {
    EXPECT_LT((poses[f].root_position - poses[f - 1].root_position).norm(), 1.0) << "frame " << f;
  }
}

// Options for a tiny training run on the committed fixtures (seconds).
TrainingOptions TinyTraining(const std::string& name, int epochs) {
  TrainingOptions options;
  options.folders = {std::string(POISE_FIXTURES_DIR) + "/mocap"};
  options.output = TempPath(name).string();
  options.preset = "poise";
  options.history = 72;
  options.epochs = epochs;
  options.batch_size = 64;
  options.threads = 1;
  options.quiet = true;
  return options;
}

TEST(Training, TinyModelLearnsTheFixturesInSeconds) {
  TrainingOptions options = TinyTraining("tiny.pmdl", 12);
  const TrainingResult first = [&] {
    TrainingOptions one = options;
    one.epochs = 1;
    one.output = TempPath("tiny1.pmdl").string();
    return Train(one);
  }();
  const TrainingResult r = Train(options);
  EXPECT_LT(r.final_train_loss, 0.6 * first.final_train_loss)
      << "after 1 epoch " << first.final_train_loss << ", after 12 " << r.final_train_loss;
  EXPECT_LT(r.final_train_loss, 0.5);
  ASSERT_TRUE(r.model);
  EXPECT_EQ(r.model->history(), 72);
}

TEST(Training, IsDeterministicForASeedAndThreadCount) {
  TrainingOptions options = TinyTraining("det_a.pmdl", 2);
  const TrainingResult a = Train(options);
  options.output = TempPath("det_b.pmdl").string();
  const TrainingResult b = Train(options);
  EXPECT_EQ(a.final_train_loss, b.final_train_loss);
  EXPECT_EQ(a.final_validation_loss, b.final_validation_loss);
  options.seed = 2;
  options.output = TempPath("det_c.pmdl").string();
  EXPECT_NE(Train(options).final_train_loss, a.final_train_loss) << "the seed must matter";
}

TEST(Training, ResumesFromTheCheckpointOfTheLastEpoch) {
  TrainingOptions options = TinyTraining("resume.pmdl", 1);
  fs::remove(options.output + ".ckpt");
  Train(options);
  ASSERT_TRUE(fs::exists(options.output + ".ckpt")) << "a checkpoint is written every epoch";
  options.epochs = 3;
  options.resume = true;
  const TrainingResult resumed = Train(options);
  EXPECT_EQ(resumed.resumed_from_epoch, 1) << "it continues after the checkpoint's epoch";
  EXPECT_NE(resumed.model->Describe().find("trained 3 epochs"), std::string::npos)
      << resumed.model->Describe();
}

}  // namespace
}  // namespace poise
