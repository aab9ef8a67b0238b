// MotionGenerator::Step on its own, with the shipped model: each step is the
// network's prediction from the window and the control inputs in the body
// frame of the last pose (recomputed here through the whole, non-incremental
// network), the gait phase advances by the predicted rate, the shown pose
// holds the COM and the history keeps the network's own prediction.
#include "poise/motion/motion_generator.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "poise/rig/center_of_mass.h"
#include "poise_test_paths.h"

namespace poise {
namespace {

TEST(MotionGeneratorStep, PredictsFromTheWindowAdvancesThePhaseAndHoldsTheCom) {
  const auto model = Model::Load(POISE_SHIPPED_MODEL);
  const FeatureLayout& layout = model->layout();
  std::vector<Eigen::Vector3d> com;
  for (int f = 0; f < 120; ++f) com.push_back({0, -0.04 * std::max(0, f - 10), 0.93});
  const ControlPath control = MakeControlPath(*model, com);
  MotionGenerator generator(model);
  generator.ResetStanding(com.front());
  NetworkWorkspace workspace(model->runtime());
  std::vector<float> history(static_cast<size_t>(layout.history) * layout.pose_size());
  std::vector<float> inputs(layout.com_size()), out(layout.output_size());
  double advanced = 0;
  for (int f = 0; f < 120; ++f) {
    // What the step must compute, the long way.
    const BodyFrame frame = BodyFrameOf(generator.history().back());
    generator.history().Encode(frame, history.data());
    EncodeControl(layout, control.com_input, &control.headings, f, frame, generator.phase(),
                  inputs.data());
    model->runtime().Run(history.data(), inputs.data(), out.data(), &workspace);
    const RigPose expected = DecodePose(layout, out.data(), frame);
    const double before = generator.phase();
    const double phase = before + std::clamp<double>(out[layout.phase_output()], 0, 0.1);

    generator.Step(control, f);
    ASSERT_LT((generator.prediction().root_position - expected.root_position).norm(), 1e-5) << f;
    for (int j = 0; j < kRigJointCount; ++j) {
      ASSERT_LT(
          generator.prediction().local_rotations[j].angularDistance(expected.local_rotations[j]),
          1e-4)
          << f << " joint " << j;
    }
    ASSERT_NEAR(generator.phase(), phase, 1e-6) << f;
    advanced += generator.phase() - before;
    ASSERT_NEAR(generator.contacts()[0], out[layout.pose_size()], 1e-6);
    // Shown: the COM where the path says; kept: the network's own pose.
    ASSERT_LT((CenterOfMass(model->skeleton(), generator.pose()) - control.com[f]).norm(), 1e-3)
        << f;
    ASSERT_EQ(generator.history().back().root_position, generator.prediction().root_position);
  }
  EXPECT_EQ(generator.stats().frames, 120);
  EXPECT_GT(advanced, 1.0) << "the walk's clock did not run (cycles over 4 s of walking)";
  EXPECT_THROW(generator.Step(control, 120), std::out_of_range);
  EXPECT_THROW(generator.Step(control, -1), std::out_of_range);
}

// A progress callback that returns false stops generation with its own
// exception type (the add-on tells a cancel from a failure by it), after the
// frames asked for so far and no further.
TEST(GenerateMotion, AProgressCallbackReturningFalseThrowsGenerationCancelled) {
  const auto model = Model::Load(POISE_SHIPPED_MODEL);
  std::vector<Eigen::Vector3d> path(400, Eigen::Vector3d(0, 0, 0.95));
  for (size_t f = 0; f < path.size(); ++f) path[f].y() = -1.2 * f / 30.0;
  int last_done = 0;
  const auto stop_at_100 = [&](int done, int) {
    last_done = done;
    return done < 100;
  };
  EXPECT_THROW(GenerateMotion(model, path, {}, {}, stop_at_100), GenerationCancelled);
  EXPECT_GE(last_done, 100);
  EXPECT_LT(last_done, 160);
  EXPECT_NO_THROW(GenerateMotion(model, path, {}, {}, [](int, int) { return true; }));
}

}  // namespace
}  // namespace poise
