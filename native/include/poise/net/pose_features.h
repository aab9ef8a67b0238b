// How rig poses become network inputs and outputs, and back.
//
// Everything the network sees is in a *body frame* F that generation can
// also build: F of frame t is the root of frame t-1 projected on the floor
// (z = 0), turned to that root's heading (yaw of the Hips' forward axis, -Y at
// rest). Poses and COM samples are expressed in F before normalisation.
//
// Per-frame pose features (history and output), by preset:
//   paper: 15 x axis-angle (Hips relative to F, others local) + root in F = 48
//   poise: root in F (3) + Hips relative to F as 6D (6) + 14 local 6D (84) = 93,
//          outputs add 2 foot-contact values (left, right) = 95.
// Control inputs (the "com" vector beside the history), in this order:
//   COM: paper: COM at t in F (3); poise: COM at t and 15 frames up to t+50
//        in F (48; FeatureLayout::com_offsets), read from the COM path
//        low-pass filtered (path_filter.h; FeatureLayout::com_sigma_*);
//   facing (poise): per COM offset, sin and cos of the facing heading
//        relative to F's (32), then 1 when facing is given, 0 when it is not
//        (the 32 values are then 0): the network decides the facing itself;
//   phase (poise): sin, cos of 2 pi times the gait phase at t (gait_phase.h).
// Outputs of the poise preset end with the phase's advance to t+1 (cycles).
// Models written before facing and phase existed have neither (all flags
// off) and still load and run.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "poise/rig/kinematics.h"
#include "poise/rig/rig.h"

namespace poise {

struct BodyFrame {
  Eigen::Vector3d origin{0, 0, 0};   // on the floor
  double yaw = 0;                    // rotation about Z of the rest forward (-Y)
  Eigen::Matrix3d rotation() const;  // Rz(yaw): body -> world
  Eigen::Vector3d ToBody(const Eigen::Vector3d& world_point) const;
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& body_point) const;
};

// The frame a pose defines for the *next* frame.
BodyFrame BodyFrameOf(const RigPose& pose);

enum class Preset { kPaper, kPoise };
Preset ParsePreset(const std::string& name);  // throws std::invalid_argument
const char* PresetName(Preset preset);

struct FeatureLayout {
  Preset preset = Preset::kPoise;
  int history = 90;
  std::vector<int> com_offsets;  // frames after t whose COM is an input
  // Low-pass filter of the COM path the network reads (Gaussian sigma in
  // frames, horizontal and vertical; 0: the path as it is).
  double com_sigma_xy = 0, com_sigma_z = 0;
  bool facing = false;  // facing inputs (see above)
  bool phase = false;   // gait phase input and its advance as an output

  int pose_size() const { return preset == Preset::kPaper ? 48 : 93; }
  int output_size() const {
    return pose_size() + (preset == Preset::kPaper ? 0 : 2) + (phase ? 1 : 0);
  }
  // All control inputs (COM, facing, phase).
  int com_size() const {
    const int k = static_cast<int>(com_offsets.size());
    return 3 * k + (facing ? 2 * k + 1 : 0) + (phase ? 2 : 0);
  }
  int facing_index() const { return 3 * static_cast<int>(com_offsets.size()); }
  int phase_index() const { return com_size() - 2; }    // valid when phase
  int phase_output() const { return pose_size() + 2; }  // valid when phase
  bool has_contacts() const { return preset == Preset::kPoise; }
  static FeatureLayout For(Preset preset, int history);
};

// Writes the pose features of `pose` in `frame` to out[0 .. pose_size()).
void EncodePose(const FeatureLayout& layout, const RigPose& pose, const BodyFrame& frame,
                float* out);
// Inverse of EncodePose (rotations re-orthonormalised).
RigPose DecodePose(const FeatureLayout& layout, const float* features, const BodyFrame& frame);

// The 6D rotation representation (first two columns of the matrix) and back
// (Gram-Schmidt), Zhou et al. 2019.
void ToSixD(const Eigen::Matrix3d& m, float* out);
Eigen::Matrix3d FromSixD(const float* six);

// Pose features stored in the identity frame (as EncodePose writes them with
// BodyFrame{}) re-expressed in `frame`: only the root and the Hips depend on
// the frame (FrameDependentChannels), so they are patched. Writes pose_size()
// values. The same numbers as EncodePose(layout, pose, frame) (tested).
void FeaturesInFrame(const FeatureLayout& layout, const float* world_features,
                     const Eigen::Vector3d& root_world, const Eigen::Quaterniond& hips_world,
                     const BodyFrame& frame, float* out);

// The pose-feature channels that depend on the body frame, ascending: paper
// 0-2 (Hips axis-angle) and 45-47 (root); poise 0-8 (root, Hips 6D). All
// others are local joint rotations, the same in every frame.
const std::vector<int>& FrameDependentChannels(const FeatureLayout& layout);

// The frame-dependent channels of a pose whose root and Hips are given in the
// world, in `frame`: out[FrameDependentChannels(layout).size()], in that order.
inline constexpr int kMaxFrameDependentChannels = 9;
void EncodeFrameDependent(const FeatureLayout& layout, const Eigen::Vector3d& root_world,
                          const Eigen::Quaterniond& hips_world, const BodyFrame& frame, float* out);

// COM inputs for frame t of `com_path` (indices clamped to the path): the
// first 3 * com_offsets.size() control values.
void EncodeCom(const FeatureLayout& layout, const std::vector<Eigen::Vector3d>& com_path, int t,
               const BodyFrame& frame, float* out);

// All control inputs for frame t (com_size() values). `com_input` is the COM
// path as the network reads it (already filtered, ComInputPath); `headings`
// is the facing per frame (radians, HeadingOf's convention) or nullptr when
// facing is not given; `phase` the gait phase at t (cycles).
void EncodeControl(const FeatureLayout& layout, const std::vector<Eigen::Vector3d>& com_input,
                   const std::vector<double>* headings, int t, const BodyFrame& frame, double phase,
                   float* out);

// The COM path as the network reads it: SmoothPath with the layout's sigmas.
std::vector<Eigen::Vector3d> ComInputPath(const FeatureLayout& layout,
                                          const std::vector<Eigen::Vector3d>& com);

}  // namespace poise
