// Forward kinematics of a BVH skeleton as the file describes it: file units,
// file axes (usually Y up), every joint of the file. Retargeting reads the
// source joints' world positions and rotations from here.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "poise/io/bvh.h"

namespace poise {

// How the root's position channels are read.
enum class RootPositionMode {
  // Position channels are the root's world position; the root OFFSET is
  // ignored (what most exporters and Blender's importer assume).
  kAbsolute,
  // Root position = OFFSET + position channels (the iClone CC3 exports).
  kOffsetPlusChannels,
};
const char* RootPositionModeName(RootPositionMode mode);

struct SourcePose {
  std::vector<Eigen::Quaterniond> rotations;  // joint frame -> world
  std::vector<Eigen::Vector3d> positions;     // joint origins, world
};

// A flat view of a BvhDocument: per joint, where its channels are and what
// they mean, so that a frame can be posed with one forward loop.
class SourceSkeleton {
 public:
  // Throws std::invalid_argument when a parent does not precede its child.
  explicit SourceSkeleton(const BvhDocument& doc);

  int joint_count() const { return static_cast<int>(parents_.size()); }
  const BvhDocument& document() const { return *doc_; }
  int parent(int joint) const { return parents_[joint]; }
  const std::string& name(int joint) const { return doc_->joints[joint].name; }
  std::vector<int> Children(int joint) const;

  // Poses frame `frame` (0-based). Rotations come from the rotation channels
  // in their file order (intrinsic); position channels replace the OFFSET on
  // non-root joints.
  void Pose(int frame, RootPositionMode mode, SourcePose* out) const;
  // The rest pose: every channel zero, root at its OFFSET.
  void RestPose(SourcePose* out) const;

  // World position of joint's End Site (if any) in a posed frame.
  std::optional<Eigen::Vector3d> EndSitePosition(int joint, const SourcePose& pose) const;

 private:
  void PoseFromValues(const double* values, bool root_at_offset, RootPositionMode mode,
                      SourcePose* out) const;

  struct Layout {
    int first_channel = 0;
    std::vector<int> rotation_axes;          // 0 X, 1 Y, 2 Z, in file order
    std::vector<int> rotation_columns;       // value index of each rotation channel
    int position_columns[3] = {-1, -1, -1};  // value index of X/Y/Z position, -1 if absent
  };
  const BvhDocument* doc_;
  std::vector<int> parents_;
  std::vector<Layout> layouts_;
};

}  // namespace poise
