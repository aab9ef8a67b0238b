// MotionGenerator::Step on its own, with the shipped model: each step is the
// network's prediction from the window and the control inputs in the body
// frame of the last pose (recomputed here through the whole, non-incremental
// network), the gait phase advances by the predicted rate, the shown pose
// holds the COM and the history keeps the network's own prediction.
#include "poise/motion_generator.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "poise/center_of_mass.h"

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

}  // namespace
}  // namespace poise
