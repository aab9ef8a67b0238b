#include "poise/net/pose_features.h"

#include <cmath>
#include <stdexcept>

#include "poise/rig/path_filter.h"

namespace poise {

Eigen::Matrix3d BodyFrame::rotation() const {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Vector3d BodyFrame::ToBody(const Eigen::Vector3d& p) const {
  return rotation().transpose() * (p - origin);
}

Eigen::Vector3d BodyFrame::ToWorld(const Eigen::Vector3d& p) const {
  return rotation() * p + origin;
}

BodyFrame BodyFrameOf(const RigPose& pose) {
  BodyFrame frame;
  frame.origin = {pose.root_position.x(), pose.root_position.y(), 0};
  frame.yaw = HeadingOf(pose.local_rotations[kHips]);
  return frame;
}

Preset ParsePreset(const std::string& name) {
  if (name == "paper") return Preset::kPaper;
  if (name == "poise") return Preset::kPoise;
  throw std::invalid_argument("unknown preset '" + name + "': expected paper or poise");
}

const char* PresetName(Preset preset) { return preset == Preset::kPaper ? "paper" : "poise"; }

FeatureLayout FeatureLayout::For(Preset preset, int history) {
  FeatureLayout layout;
  layout.preset = preset;
  layout.history = history;
  // The paper reads the current COM only. A bake knows the whole path, and
  // the poise preset reads 1.7 s of it ahead: every 2nd frame up to 20, then
  // sparser, so the step-by-step sway of the COM is visible (measured against
  // the 0, 5, 10, 20 it had before: held-out 15.7 -> 15.1 deg, walk-sideways
  // 21.1 -> 16.9 cm; docs/results.md).
  layout.com_offsets = preset == Preset::kPaper ? std::vector<int>{0}
                                                : std::vector<int>{0,  2,  4,  6,  8,  10, 12, 14,
                                                                   16, 18, 20, 24, 28, 32, 40, 50};
  if (preset == Preset::kPoise) {
    // The step sway of a captured COM path (about 1 Hz sideways, 2 Hz up and
    // down) is filtered out before the network reads it, in training and in
    // a bake: a keyed path has none, and a network that had learned to step
    // in time with it glided on keyed paths (0.14 steps per metre). 10 frames
    // horizontally leaves 11% of a 1 Hz sway; 5 frames vertically 11% of a
    // 2 Hz bob while keeping crouches and jumps.
    layout.com_sigma_xy = 10;
    layout.com_sigma_z = 5;
    layout.facing = true;
    layout.phase = true;
  }
  return layout;
}

void ToSixD(const Eigen::Matrix3d& m, float* out) {
  for (int r = 0; r < 3; ++r) {
    out[r] = static_cast<float>(m(r, 0));
    out[3 + r] = static_cast<float>(m(r, 1));
  }
}

Eigen::Matrix3d FromSixD(const float* six) {
  Eigen::Vector3d a(six[0], six[1], six[2]);
  Eigen::Vector3d b(six[3], six[4], six[5]);
  Eigen::Vector3d x = a.normalized();
  if (!x.allFinite()) x = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y = b - x.dot(b) * x;
  y = y.norm() > 1e-9 ? y.normalized() : x.unitOrthogonal();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = x.cross(y);
  return m;
}

namespace {

void ToAxisAngle(const Eigen::Quaterniond& q, float* out) {
  const Eigen::AngleAxisd aa(q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q);
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[k]);
}

Eigen::Quaterniond FromAxisAngle(const float* v) {
  const Eigen::Vector3d r(v[0], v[1], v[2]);
  const double angle = r.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

}  // namespace

void EncodePose(const FeatureLayout& layout, const RigPose& pose, const BodyFrame& frame,
                float* out) {
  const Eigen::Matrix3d to_body = frame.rotation().transpose();
  const Eigen::Vector3d root = frame.ToBody(pose.root_position);
  const Eigen::Quaterniond hips(to_body * pose.local_rotations[kHips].toRotationMatrix());
  if (layout.preset == Preset::kPaper) {
    ToAxisAngle(hips, out);
    for (int j = 1; j < kRigJointCount; ++j) ToAxisAngle(pose.local_rotations[j], out + 3 * j);
    for (int k = 0; k < 3; ++k) out[45 + k] = static_cast<float>(root[k]);
    return;
  }
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(root[k]);
  ToSixD(hips.toRotationMatrix(), out + 3);
  for (int j = 1; j < kRigJointCount; ++j) {
    ToSixD(pose.local_rotations[j].toRotationMatrix(), out + 3 + 6 * j);
  }
}

RigPose DecodePose(const FeatureLayout& layout, const float* f, const BodyFrame& frame) {
  RigPose pose;
  const Eigen::Matrix3d to_world = frame.rotation();
  Eigen::Vector3d root;
  Eigen::Matrix3d hips;
  if (layout.preset == Preset::kPaper) {
    hips = FromAxisAngle(f).toRotationMatrix();
    for (int j = 1; j < kRigJointCount; ++j) pose.local_rotations[j] = FromAxisAngle(f + 3 * j);
    root = {f[45], f[46], f[47]};
  } else {
    root = {f[0], f[1], f[2]};
    hips = FromSixD(f + 3);
    for (int j = 1; j < kRigJointCount; ++j) {
      pose.local_rotations[j] = Eigen::Quaterniond(FromSixD(f + 3 + 6 * j)).normalized();
    }
  }
  pose.root_position = frame.ToWorld(root);
  pose.local_rotations[kHips] = Eigen::Quaterniond(to_world * hips).normalized();
  return pose;
}

void EncodeCom(const FeatureLayout& layout, const std::vector<Eigen::Vector3d>& com_path, int t,
               const BodyFrame& frame, float* out) {
  const int last = static_cast<int>(com_path.size()) - 1;
  for (size_t k = 0; k < layout.com_offsets.size(); ++k) {
    const int i = std::min(last, std::max(0, t + layout.com_offsets[k]));
    const Eigen::Vector3d c = frame.ToBody(com_path[i]);
    for (int a = 0; a < 3; ++a) out[3 * k + a] = static_cast<float>(c[a]);
  }
}

}  // namespace poise

namespace poise {

std::vector<Eigen::Vector3d> ComInputPath(const FeatureLayout& layout,
                                          const std::vector<Eigen::Vector3d>& com) {
  return SmoothPath(com, layout.com_sigma_xy, layout.com_sigma_z);
}

void EncodeControl(const FeatureLayout& layout, const std::vector<Eigen::Vector3d>& com_input,
                   const std::vector<double>* headings, int t, const BodyFrame& frame, double phase,
                   float* out) {
  EncodeCom(layout, com_input, t, frame, out);
  if (layout.facing) {
    float* f = out + layout.facing_index();
    const int k = static_cast<int>(layout.com_offsets.size());
    const bool given = headings != nullptr && !headings->empty();
    for (int i = 0; i < k; ++i) {
      if (!given) {
        f[2 * i] = f[2 * i + 1] = 0.f;
        continue;
      }
      const int last = static_cast<int>(headings->size()) - 1;
      const double h = (*headings)[std::min(last, std::max(0, t + layout.com_offsets[i]))];
      f[2 * i] = static_cast<float>(std::sin(h - frame.yaw));
      f[2 * i + 1] = static_cast<float>(std::cos(h - frame.yaw));
    }
    f[2 * k] = given ? 1.f : 0.f;
  }
  if (layout.phase) {
    out[layout.phase_index()] = static_cast<float>(std::sin(2 * M_PI * phase));
    out[layout.phase_index() + 1] = static_cast<float>(std::cos(2 * M_PI * phase));
  }
}

void EncodeFrameDependent(const FeatureLayout& layout, const Eigen::Vector3d& root_world,
                          const Eigen::Quaterniond& hips_world, const BodyFrame& frame,
                          float* out) {
  const Eigen::Vector3d root = frame.ToBody(root_world);
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(frame.yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond hips = yaw.conjugate() * hips_world;
  if (layout.preset == Preset::kPaper) {
    ToAxisAngle(hips, out);
    for (int k = 0; k < 3; ++k) out[3 + k] = static_cast<float>(root[k]);
  } else {
    for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(root[k]);
    ToSixD(hips.toRotationMatrix(), out + 3);
  }
}

void FeaturesInFrame(const FeatureLayout& layout, const float* world_features,
                     const Eigen::Vector3d& root_world, const Eigen::Quaterniond& hips_world,
                     const BodyFrame& frame, float* out) {
  std::copy_n(world_features, layout.pose_size(), out);
  float dependent[kMaxFrameDependentChannels];
  EncodeFrameDependent(layout, root_world, hips_world, frame, dependent);
  const std::vector<int>& channels = FrameDependentChannels(layout);
  for (size_t i = 0; i < channels.size(); ++i) out[channels[i]] = dependent[i];
}

}  // namespace poise

namespace poise {

const std::vector<int>& FrameDependentChannels(const FeatureLayout& layout) {
  static const std::vector<int> paper{0, 1, 2, 45, 46, 47}, poise{0, 1, 2, 3, 4, 5, 6, 7, 8};
  return layout.preset == Preset::kPaper ? paper : poise;
}

}  // namespace poise
