#include "poise/motion_generator.h"

#include <algorithm>
#include <stdexcept>

#include "model_impl.h"
#include "poise/center_of_mass.h"
#include "poise/clip_ops.h"
#include "poise/foot_planting.h"
#include "poise/kinematics.h"
#include "poise/leg_ik.h"

namespace poise {
namespace {

bool IsFinite(const RigPose& pose) {
  bool ok = pose.root_position.allFinite();
  for (const auto& q : pose.local_rotations) ok = ok && q.coeffs().allFinite();
  return ok;
}

}  // namespace

namespace {

// How far a leg may fold: the hip stays at least this fraction of the leg's
// length (thigh + shin) away from the ankle, a full squat. The deepest
// held-out squat in the capture reaches 20%; at 45% the COM constraint missed
// it by up to 13 cm (docs/results.md).
constexpr double kMinHipToAnkle = 0.25;

// Lifts each foot that is below the floor onto it by bending its leg, first
// raising the root where a leg would have to fold further than it can.
void PlantFeet(const RigSkeleton& skeleton, RigPose* pose) {
  RigGlobalPose g = ForwardKinematics(skeleton, *pose);
  double raise = 0;
  for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
    const double depth = LowestFootPointHeight(g, upleg + 2);
    if (depth >= 0) continue;
    const Eigen::Vector3d hip = g.joint_positions[upleg];
    const Eigen::Vector3d ankle = g.joint_positions[upleg + 2] - Eigen::Vector3d(0, 0, depth);
    const double reach =
        kMinHipToAnkle * (skeleton.BoneLength(upleg) + skeleton.BoneLength(upleg + 1));
    const double across = std::hypot(hip.x() - ankle.x(), hip.y() - ankle.y());
    const double above = std::sqrt(std::max(0.0, reach * reach - across * across));
    raise = std::max(raise, above - (hip.z() - ankle.z()));
  }
  if (raise > 0) {
    pose->root_position.z() += raise;
    ForwardKinematics(skeleton, *pose, &g);
  }
  for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
    const double depth = LowestFootPointHeight(g, upleg + 2);
    if (depth >= 0) continue;
    SolveLegIk(skeleton, upleg, g.joint_positions[upleg + 2] - Eigen::Vector3d(0, 0, depth), pose);
  }
}

}  // namespace

void ApplyComConstraint(const RigSkeleton& skeleton, const Eigen::Vector3d& com, double strength,
                        RigPose* pose) {
  const Eigen::Vector3d start = CenterOfMass(skeleton, *pose);
  const Eigen::Vector3d target = start + strength * (com - start);
  if (!target.allFinite()) return;
  // The root takes up the gap; the legs bend to keep the feet out of the
  // floor, which moves their share of the COM, so the two alternate a few
  // times (each round leaves about a third of the previous gap).
  for (int round = 0; round < 4; ++round) {
    const Eigen::Vector3d gap = target - CenterOfMass(skeleton, *pose);
    if (gap.norm() < 1e-4) break;
    pose->root_position += gap;
    PlantFeet(skeleton, pose);
  }
  // Whatever the legs could not fold away lifts the root: a COM lower than
  // the body can reach stays a COM error rather than feet below z = 0.
  const RigGlobalPose g = ForwardKinematics(skeleton, *pose);
  pose->root_position.z() -=
      std::min({0.0, LowestFootPointHeight(g, kLeftFoot), LowestFootPointHeight(g, kRightFoot)});
}

MotionGenerator::MotionGenerator(std::shared_ptr<const Model> model, GeneratorOptions options)
    : model_(std::move(model)), options_(options) {
  if (!model_) throw std::invalid_argument("MotionGenerator needs a model");
  ResetStanding(Eigen::Vector3d(0, 0, 0));
}

void MotionGenerator::ResetStanding(const Eigen::Vector3d& com, double heading) {
  RigPose standing = model_->standing_pose();
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()));
  standing.local_rotations[kHips] = (yaw * standing.local_rotations[kHips]).normalized();
  standing.root_position = yaw * standing.root_position;
  // Put the standing COM under the requested one (floor height unchanged).
  const Eigen::Vector3d offset = com - CenterOfMass(model_->skeleton(), standing);
  standing.root_position.x() += offset.x();
  standing.root_position.y() += offset.y();
  Reset({standing});
}

void MotionGenerator::Reset(const std::vector<RigPose>& history) {
  if (history.empty()) throw std::invalid_argument("Reset needs at least one pose");
  const int h = model_->history();
  history_.clear();
  for (int k = 0; k < h - static_cast<int>(history.size()); ++k)
    history_.push_back(history.front());
  const size_t first = history.size() > static_cast<size_t>(h) ? history.size() - h : 0;
  history_.insert(history_.end(), history.begin() + first, history.end());
  for (const RigPose& p : history_) {
    if (!IsFinite(p)) throw std::invalid_argument("Reset: the history holds a non-finite pose");
  }
  output_ = history_.back();
  last_com_ = CenterOfMass(model_->skeleton(), history_.back());
  foot_lock_.Reset();
}

const RigPose& MotionGenerator::pose() const { return output_; }

const RigPose& MotionGenerator::Step(const std::vector<Eigen::Vector3d>& com_path, int frame) {
  if (frame < 0 || frame >= static_cast<int>(com_path.size())) {
    throw std::out_of_range("Step: frame " + std::to_string(frame) + " is outside the COM path");
  }
  ModelImpl& impl = model_->impl();
  const FeatureLayout& layout = impl.layout;
  // Sanitise the COM: clamp jumps faster than max_com_speed along their direction.
  const double max_step = options_.max_com_speed / RigClip::kFps;
  std::vector<Eigen::Vector3d> path;
  path.reserve(layout.com_offsets.size());
  Eigen::Vector3d previous = last_com_;
  bool clamped = false;
  // Only the samples the network reads are sanitised, from the last COM used.
  int last_index = frame;
  for (int offset : layout.com_offsets) last_index = std::max(last_index, frame + offset);
  last_index = std::min<int>(last_index, static_cast<int>(com_path.size()) - 1);
  for (int i = frame; i <= last_index; ++i) {
    Eigen::Vector3d c = com_path[i];
    if (!c.allFinite()) c = previous;
    const Eigen::Vector3d step = c - previous;
    if (step.norm() > max_step) {
      c = previous + step.normalized() * max_step;
      if (i == frame) clamped = true;
    }
    path.push_back(c);
    previous = c;
  }
  if (clamped) ++stats_.clamped_com_frames;

  const BodyFrame body = BodyFrameOf(history_.back());
  const int h = layout.history, p = layout.pose_size();
  torch::Tensor history = torch::empty({1, h, p});
  float* hp = history.data_ptr<float>();
  for (int k = 0; k < h; ++k)
    EncodePose(layout, history_[history_.size() - h + k], body, hp + k * p);
  torch::Tensor com = torch::empty({1, layout.com_size()});
  EncodeCom(layout, path, 0, body, com.data_ptr<float>());
  const torch::Tensor out = impl.Predict(history, com).contiguous();
  const float* o = out.data_ptr<float>();
  RigPose predicted = DecodePose(layout, o, body);
  if (layout.has_contacts()) contacts_ = {o[p], o[p + 1]};
  RigPose shown = predicted;
  if (options_.com_correction > 0) {
    ApplyComConstraint(model_->skeleton(), path.front(), options_.com_correction, &shown);
  }
  if (options_.foot_locking && layout.has_contacts()) {
    foot_lock_.Apply(model_->skeleton(), contacts_, &shown);
  }

  if (!IsFinite(predicted) || !IsFinite(shown)) {
    ++stats_.non_finite_frames;
    predicted = history_.back();
    shown = output_;
  }
  history_.erase(history_.begin());
  history_.push_back(options_.constrain_history ? shown : predicted);
  output_ = shown;
  last_com_ = path.front();
  ++stats_.frames;
  return output_;
}

std::vector<RigPose> GenerateMotion(std::shared_ptr<const Model> model,
                                    const std::vector<Eigen::Vector3d>& com_path,
                                    const std::vector<RigPose>& seed,
                                    const GeneratorOptions& options,
                                    const std::function<bool(int, int)>& progress,
                                    GeneratorStats* out_stats) {
  if (com_path.empty()) throw std::invalid_argument("the COM path is empty");
  for (size_t f = 0; f < com_path.size(); ++f) {
    if (!com_path[f].allFinite()) {
      throw std::invalid_argument("COM sample " + std::to_string(f) + " is not a finite number");
    }
  }
  MotionGenerator generator(model, options);
  if (seed.empty()) {
    generator.ResetStanding(com_path.front());
  } else {
    generator.Reset(seed);
  }
  RigClip out;
  out.skeleton = model->skeleton();
  out.poses.reserve(com_path.size());
  std::vector<Eigen::Vector3d> followed;
  followed.reserve(com_path.size());
  // The model's contact outputs, kept only for foot planting.
  const bool keep_contacts = options.foot_planting && model->impl().layout.has_contacts();
  std::vector<Eigen::Vector2d> contacts;
  if (keep_contacts) contacts.reserve(com_path.size());
  const int total = static_cast<int>(com_path.size());
  for (int f = 0; f < total; ++f) {
    out.poses.push_back(generator.Step(com_path, f));
    followed.push_back(generator.com());
    if (keep_contacts) contacts.push_back(generator.contacts());
    if (progress && (f % 50 == 0 || f + 1 == total) && !progress(f + 1, total)) {
      throw std::runtime_error("cancelled");
    }
  }
  if (out_stats) *out_stats = generator.stats();
  if (options.smoothing_frames > 0) {
    out = SmoothClip(out, options.smoothing_frames);
    if (options.com_correction > 0) {
      for (int f = 0; f < total; ++f) {
        ApplyComConstraint(out.skeleton, followed[f], options.com_correction, &out.poses[f]);
      }
    }
  }
  if (options.foot_planting) PlantFootContacts(&out, contacts);
  return out.poses;
}

std::vector<RigPose> GenerateTeacherForced(std::shared_ptr<const Model> model,
                                           const std::vector<Eigen::Vector3d>& com_path,
                                           const std::vector<RigPose>& truth,
                                           const GeneratorOptions& options,
                                           GeneratorStats* out_stats) {
  if (truth.empty()) throw std::invalid_argument("teacher forcing needs at least one true pose");
  MotionGenerator generator(model, options);
  const int h = model->history(), n = static_cast<int>(truth.size());
  std::vector<RigPose> out;
  out.reserve(com_path.size());
  for (int f = 0; f < static_cast<int>(com_path.size()); ++f) {
    const int end = std::max(1, std::min(f, n)), begin = std::max(0, end - h);
    generator.Reset(std::vector<RigPose>(truth.begin() + begin, truth.begin() + end));
    out.push_back(generator.Step(com_path, f));
  }
  if (out_stats) *out_stats = generator.stats();
  return out;
}

}  // namespace poise
