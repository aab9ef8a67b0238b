#include "poise/eval/rollout_tracks.h"

#include <algorithm>

namespace poise {
namespace {

constexpr int kMinLength = 8, kMaxLength = 48;  // frames
constexpr double kMaxDrift = 0.5;               // metres, root from the capture's

}  // namespace

RolloutTracks::RolloutTracks(const std::vector<DataClip>* clips, const FeatureLayout& layout,
                             int tracks, unsigned seed)
    : clips_(clips), layout_(layout), rng_(seed) {
  long total = 0;
  for (const DataClip& c : *clips_) cumulative_frames_.push_back(total += c.clip.frame_count());
  tracks_.assign(total > 0 ? tracks : 0, Track(layout_));
  for (Track& t : tracks_) Restart(&t);
}

void RolloutTracks::Restart(Track* track) {
  // A uniformly random frame of the data (so long clips get more tracks).
  std::uniform_int_distribution<long> pick(0, cumulative_frames_.back() - 1);
  const long sample = pick(rng_);
  track->clip = static_cast<int>(
      std::upper_bound(cumulative_frames_.begin(), cumulative_frames_.end(), sample) -
      cumulative_frames_.begin());
  const DataClip& c = (*clips_)[track->clip];
  const int n = c.clip.frame_count();
  track->frame = std::max(1, static_cast<int>(sample - (cumulative_frames_[track->clip] - n)));
  track->left = std::uniform_int_distribution<int>(kMinLength, kMaxLength)(rng_);
  track->facing_given = std::uniform_int_distribution<int>(0, 1)(rng_) == 1;
  const int h = layout_.history;
  track->history.Clear();
  for (int k = 0; k < h; ++k) track->history.Push(c.clip.poses[std::max(0, track->frame - h + k)]);
}

void RolloutTracks::WriteSamples(float* history, float* com, float* target) const {
  const int h = layout_.history, p = layout_.pose_size(), o = layout_.output_size();
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    const DataClip& c = (*clips_)[t.clip];
    const BodyFrame frame = BodyFrameOf(t.history.back());
    t.history.Encode(frame, history + i * h * p);
    EncodeControl(layout_, c.com_input, t.facing_given ? &c.headings : nullptr, t.frame, frame,
                  c.phase[t.frame], com + i * layout_.com_size());
    float* ti = target + i * o;
    FeaturesInFrame(layout_, &c.world_features[static_cast<size_t>(t.frame) * p],
                    c.clip.poses[t.frame].root_position, c.hips_world[t.frame], frame, ti);
    if (layout_.has_contacts()) {
      ti[p] = c.contacts[t.frame][0];
      ti[p + 1] = c.contacts[t.frame][1];
    }
    if (layout_.phase) ti[layout_.phase_output()] = static_cast<float>(c.phase_rate[t.frame]);
  }
}

void RolloutTracks::Advance(const float* outputs, int stride) {
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const DataClip& c = (*clips_)[t.clip];
    const BodyFrame frame = BodyFrameOf(t.history.back());
    const RigPose next = DecodePose(layout_, outputs + i * stride, frame);
    const Eigen::Vector3d drift = next.root_position - c.clip.poses[t.frame].root_position;
    bool finite = next.root_position.allFinite();
    for (const auto& q : next.local_rotations) finite = finite && q.coeffs().allFinite();
    ++t.frame;
    if (!finite || --t.left <= 0 || t.frame >= c.clip.frame_count() || drift.norm() > kMaxDrift) {
      Restart(&t);
      continue;
    }
    t.history.Push(next);
  }
}

}  // namespace poise
