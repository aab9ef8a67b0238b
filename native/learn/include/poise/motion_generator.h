// Generating rig motion from a centre-of-mass path, one frame at a time.
//
// A MotionGenerator holds a model and a history of the last H generated
// poses (H = Model::history()). Each Step() takes the COM at the new frame
// (metres, Blender world, Z up, 30 fps), predicts the pose at that frame from
// the history and the COM, appends it to the history and returns it:
// generation is autoregressive, which is what an interactive tool needs.
// Teacher forcing (the paper's setting 1) is Reset() with the true history
// before every Step().
//
// Guarantees: the returned pose is always finite (a non-finite prediction is
// replaced by the previous pose and counted in stats()); COM inputs that jump
// by more than Options::max_com_speed are clamped along their direction (the
// paper's proposed fix for abrupt input), also counted.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "poise/foot_lock.h"
#include "poise/model.h"
#include "poise/rig.h"

namespace poise {

struct GeneratorOptions {
  // Largest COM speed accepted, m/s; faster jumps are clamped (direction kept).
  double max_com_speed = 8.0;
  // Pin a foot where it lands while the model says it is in contact and it is
  // near the floor, with a two-bone leg IK (only models that predict
  // contacts). Off by default: measured on held-out clips it does not reduce
  // foot skating yet and adds jerk (docs/results.md).
  bool foot_locking = false;
  // Whether the constrained pose (COM correction, foot locking) or the
  // network's own prediction goes into the history. Off: the correction is
  // applied to what is returned only, so the network keeps reading its own
  // motion and does not drift away from what it knows (measured: pose error
  // as low as the raw network's, COM error as low as the constrained one's).
  bool constrain_history = false;
  // Fraction of the gap between the generated pose's COM and the requested
  // COM closed by moving the root (1: the COM path is a hard constraint, as an
  // animator expects; 0: the network's raw output). Applied before foot
  // locking. Feet never end below the floor (z = 0): a foot pushed below it
  // is lifted by bending its leg (ApplyComConstraint).
  double com_correction = 1.0;
  // GenerateMotion only (a whole path is known): after generation the motion
  // is low-pass filtered in time (clip_ops.h SmoothClip, Gaussian of this
  // many frames; 0: off) and the COM constraint is applied again, which takes
  // out the frame-to-frame jitter of per-frame predictions (measured as jerk)
  // at the cost of a little detail. The network's history is not filtered.
  double smoothing_frames = 1.5;
  // GenerateMotion only: after smoothing, feet in contact with the floor are
  // held still (foot_planting.h PlantFootContacts, using the model's contact
  // outputs where it has them), the COM path kept. Off by default: measured on
  // held-out clips it takes foot skating from 49 to 42 cm/s but doubles the
  // jerk and costs 3.7 deg of joint angle (docs/results.md).
  bool foot_planting = false;
};

// The COM constraint (GeneratorOptions::com_correction): moves the root by
// `strength` times the gap between `com` and the pose's COM; a foot that is
// then below the floor (z = 0) is lifted onto it by bending its leg (two-bone
// IK, foot rotation kept), never folding a leg so far that the hip comes
// closer than 25% of the leg's length to the ankle; root and legs alternate a
// few times since bending moves the legs' share of the COM. What the legs
// cannot take lifts the root: the feet never end below the floor.
void ApplyComConstraint(const RigSkeleton& skeleton, const Eigen::Vector3d& com, double strength,
                        RigPose* pose);

struct GeneratorStats {
  int frames = 0;
  int clamped_com_frames = 0;
  int non_finite_frames = 0;
};

class MotionGenerator {
 public:
  explicit MotionGenerator(std::shared_ptr<const Model> model, GeneratorOptions options = {});

  // History of H copies of the model's standing pose, placed so that its COM
  // is under `com` (x, y of `com`; the standing height of the model).
  void ResetStanding(const Eigen::Vector3d& com, double heading_radians = 0.0);
  // History from real poses (any count >= 1: shorter histories are padded by
  // repeating the first pose). Poses are on the model's rig skeleton.
  void Reset(const std::vector<RigPose>& history);

  // Predicts the pose at the next frame. `com_path` is the whole known COM path
  // and `frame` the index of the frame to generate in it (the model may look at
  // a few future samples, clamped to the end of the path).
  const RigPose& Step(const std::vector<Eigen::Vector3d>& com_path, int frame);

  // The last pose returned by Step() (with the constraints applied).
  const RigPose& pose() const;
  // The COM the last Step() followed (after clamping jumps and non-finite
  // samples).
  const Eigen::Vector3d& com() const { return last_com_; }
  // What the network reads: its own last H predictions (see
  // GeneratorOptions::constrain_history), or the poses given to Reset().
  const std::vector<RigPose>& history() const { return history_; }
  const GeneratorStats& stats() const { return stats_; }
  const Model& model() const { return *model_; }
  // Contact probability of the left and right foot at the last step (0 when
  // the model predicts none).
  Eigen::Vector2d contacts() const { return contacts_; }

 private:
  std::shared_ptr<const Model> model_;
  GeneratorOptions options_;
  std::vector<RigPose> history_;
  RigPose output_;
  Eigen::Vector3d last_com_{0, 0, 0};  // the COM the last step followed (or Reset's pose's)
  GeneratorStats stats_;
  Eigen::Vector2d contacts_{0, 0};
  FootLock foot_lock_;
};

// Generates one pose per COM sample. `seed` (may be empty) is the starting
// history; without it the motion starts standing under com_path[0]. Applies
// GeneratorOptions::smoothing_frames and foot_planting.
// `progress(done, total)` is called now and then; returning false cancels
// (the function then throws std::runtime_error("cancelled")).
std::vector<RigPose> GenerateMotion(std::shared_ptr<const Model> model,
                                    const std::vector<Eigen::Vector3d>& com_path,
                                    const std::vector<RigPose>& seed,
                                    const GeneratorOptions& options = {},
                                    const std::function<bool(int, int)>& progress = {},
                                    GeneratorStats* out_stats = nullptr);

// The paper's setting 1 (teacher forcing): frame f is predicted from the
// true poses before it, `truth[0 .. f)` (the first pose alone at f = 0; the
// last true pose repeated once a COM path outlives `truth`). `truth` is on the
// model's skeleton. No smoothing: each frame is its own prediction.
std::vector<RigPose> GenerateTeacherForced(std::shared_ptr<const Model> model,
                                           const std::vector<Eigen::Vector3d>& com_path,
                                           const std::vector<RigPose>& truth,
                                           const GeneratorOptions& options = {},
                                           GeneratorStats* out_stats = nullptr);

}  // namespace poise
