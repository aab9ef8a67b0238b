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
// COM input: paper: COM at t in F (3); poise: COM at t and 15 frames up to t+50
// in F (48; FeatureLayout::com_offsets).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "poise/rig.h"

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
// Yaw of a Hips world rotation (heading of its forward axis).
double HeadingOf(const Eigen::Quaterniond& hips);

enum class Preset { kPaper, kPoise };
Preset ParsePreset(const std::string& name);  // throws std::invalid_argument
const char* PresetName(Preset preset);

struct FeatureLayout {
  Preset preset = Preset::kPoise;
  int history = 90;
  std::vector<int> com_offsets;  // frames after t whose COM is an input

  int pose_size() const { return preset == Preset::kPaper ? 48 : 93; }
  int output_size() const { return pose_size() + (preset == Preset::kPaper ? 0 : 2); }
  int com_size() const { return 3 * static_cast<int>(com_offsets.size()); }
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

// COM inputs for frame t of `com_path` (indices clamped to the path).
void EncodeCom(const FeatureLayout& layout, const std::vector<Eigen::Vector3d>& com_path, int t,
               const BodyFrame& frame, float* out);

}  // namespace poise
