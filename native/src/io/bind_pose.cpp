#include "poise/io/bind_pose.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace poise {
namespace {

bool IsRotation(BvhChannel c) {
  return c == BvhChannel::kXrotation || c == BvhChannel::kYrotation || c == BvhChannel::kZrotation;
}

// The root's position channels of frame f (file units; missing ones 0).
Eigen::Vector3d RootPosition(const BvhDocument& doc, int f) {
  Eigen::Vector3d p(0, 0, 0);
  const BvhJoint& root = doc.joints.front();
  const size_t first = doc.FirstChannelOf(0);
  for (size_t c = 0; c < root.channels.size(); ++c) {
    const BvhChannel ch = root.channels[c];
    if (ch == BvhChannel::kXposition) p.x() = doc.frames[f][first + c];
    if (ch == BvhChannel::kYposition) p.y() = doc.frames[f][first + c];
    if (ch == BvhChannel::kZposition) p.z() = doc.frames[f][first + c];
  }
  return p;
}

// The skeleton's size: the largest distance of a joint or end site from the
// root at rest (file units).
double SkeletonSize(const BvhDocument& doc) {
  std::vector<Eigen::Vector3d> at(doc.joints.size(), Eigen::Vector3d::Zero());
  double size = 0;
  for (size_t j = 0; j < doc.joints.size(); ++j) {
    const BvhJoint& joint = doc.joints[j];
    if (joint.parent >= 0) at[j] = at[joint.parent] + joint.offset;
    size = std::max(size, at[j].norm());
    if (joint.end_site) size = std::max(size, (at[j] + *joint.end_site).norm());
  }
  return size;
}

}  // namespace

std::string LeadingBindPose(const BvhDocument& doc) {
  const int n = static_cast<int>(doc.frames.size());
  if (n < 3 || doc.joints.empty()) return "";
  // A teleport of the root.
  const double step0 = (RootPosition(doc, 1) - RootPosition(doc, 0)).norm();
  std::vector<double> steps;
  for (int f = 1; f + 1 < n && f <= 30; ++f) {
    steps.push_back((RootPosition(doc, f + 1) - RootPosition(doc, f)).norm());
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double typical = steps[steps.size() / 2];
  const double size = SkeletonSize(doc);
  std::ostringstream why;
  if (size > 0 && step0 > 0.25 * size && step0 > 10 * typical) {
    why << "frame 0 dropped: the root jumps " << step0 << " file units from it to frame 1 (the "
        << "skeleton measures " << size << "), a bind pose written before the motion";
    return why.str();
  }
  // The rest pose (all rotations zero) before motion that is not.
  bool rest = true, moving = false;
  size_t index = 0;
  for (const BvhJoint& joint : doc.joints) {
    for (BvhChannel c : joint.channels) {
      if (IsRotation(c)) {
        rest = rest && std::abs(doc.frames[0][index]) < 1e-6;
        moving = moving || std::abs(doc.frames[1][index]) > 1.0;
      }
      ++index;
    }
  }
  if (rest && moving) {
    return "frame 0 dropped: every rotation in it is zero (the rest pose) and frame 1's are "
           "not, a bind pose written before the motion";
  }
  return "";
}

std::string DropLeadingBindPose(BvhDocument* doc) {
  std::string why = LeadingBindPose(*doc);
  if (!why.empty()) doc->frames.erase(doc->frames.begin());
  return why;
}

}  // namespace poise
