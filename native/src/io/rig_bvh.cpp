#include "poise/io/rig_bvh.h"

#include <stdexcept>

#include "poise/io/source_skeleton.h"
#include "poise/rig/rotation.h"

namespace poise {
namespace {

// Z X Y: the order of the CMU and SNU files; any order reads back the same.
constexpr int kEulerOrder[3] = {2, 0, 1};

}  // namespace

BvhDocument RigClipToBvh(const RigClip& clip, LengthUnit unit) {
  const double per_metre = 1.0 / MetresPerUnit(unit);
  BvhDocument doc;
  doc.frame_time = 1.0 / RigClip::kFps;
  const std::vector<BvhChannel> rotations = {BvhChannel::kZrotation, BvhChannel::kXrotation,
                                             BvhChannel::kYrotation};
  for (int j = 0; j < kRigJointCount; ++j) {
    BvhJoint joint;
    joint.name = RigJointName(j);
    joint.parent = RigParent(j);
    joint.offset = BlenderToBvh(clip.skeleton.offsets[j]) * per_metre;
    if (j == kHips) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    joint.channels.insert(joint.channels.end(), rotations.begin(), rotations.end());
    if (RigTailChild(j) < 0)
      joint.end_site = BlenderToBvh(clip.skeleton.end_offsets[j]) * per_metre;
    doc.joints.push_back(joint);
  }
  doc.frames.reserve(clip.poses.size());
  for (const RigPose& pose : clip.poses) {
    std::vector<double> row;
    row.reserve(3 + 3 * kRigJointCount);
    const Eigen::Vector3d root = BlenderToBvh(pose.root_position) * per_metre;
    row.insert(row.end(), {root.x(), root.y(), root.z()});
    for (int j = 0; j < kRigJointCount; ++j) {
      const Eigen::Vector3d euler =
          EulerDegrees(BlenderToBvh(pose.local_rotations[j]), kEulerOrder);
      row.insert(row.end(), {euler[0], euler[1], euler[2]});
    }
    doc.frames.push_back(std::move(row));
  }
  return doc;
}

bool IsRigDocument(const BvhDocument& doc) {
  if (doc.joints.size() != kRigJointCount) return false;
  for (int j = 0; j < kRigJointCount; ++j) {
    if (doc.joints[j].name != RigJointName(j) || doc.joints[j].parent != RigParent(j)) return false;
    if (RigTailChild(j) < 0 && !doc.joints[j].end_site) return false;
  }
  return true;
}

RigClip RigClipFromBvh(const BvhDocument& doc, LengthUnit unit) {
  if (!IsRigDocument(doc)) {
    throw std::invalid_argument("not a Poise rig BVH (expected the 15 rig joints in rig order)");
  }
  const double metres = MetresPerUnit(unit);
  RigClip clip;
  for (int j = 0; j < kRigJointCount; ++j) {
    clip.skeleton.offsets[j] = BvhToBlender(doc.joints[j].offset) * metres;
    if (doc.joints[j].end_site) {
      clip.skeleton.end_offsets[j] = BvhToBlender(*doc.joints[j].end_site) * metres;
    }
  }
  const SourceSkeleton skeleton(doc);
  SourcePose source;
  clip.poses.resize(doc.frames.size());
  for (size_t f = 0; f < doc.frames.size(); ++f) {
    skeleton.Pose(static_cast<int>(f), RootPositionMode::kAbsolute, &source);
    RigPose& pose = clip.poses[f];
    pose.root_position = BvhToBlender(source.positions[kHips]) * metres;
    for (int j = 0; j < kRigJointCount; ++j) {
      const int parent = RigParent(j);
      const Eigen::Quaterniond local =
          parent < 0 ? source.rotations[j]
                     : source.rotations[parent].conjugate() * source.rotations[j];
      pose.local_rotations[j] = BvhToBlender(local.normalized());
    }
  }
  return clip;
}

}  // namespace poise
