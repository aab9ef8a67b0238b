#include "poise/io/source_skeleton.h"

#include <stdexcept>

#include "poise/rig/rotation.h"

namespace poise {

const char* RootPositionModeName(RootPositionMode mode) {
  return mode == RootPositionMode::kAbsolute ? "absolute" : "offset+channels";
}

SourceSkeleton::SourceSkeleton(const BvhDocument& doc) : doc_(&doc) {
  const int n = static_cast<int>(doc.joints.size());
  parents_.resize(n);
  layouts_.resize(n);
  int column = 0;
  for (int j = 0; j < n; ++j) {
    const BvhJoint& joint = doc.joints[j];
    if (joint.parent >= j) {
      throw std::invalid_argument("BVH joint '" + joint.name +
                                  "' comes before its parent; expected parents first");
    }
    parents_[j] = joint.parent;
    Layout& layout = layouts_[j];
    layout.first_channel = column;
    for (BvhChannel c : joint.channels) {
      switch (c) {
        case BvhChannel::kXposition:
          layout.position_columns[0] = column;
          break;
        case BvhChannel::kYposition:
          layout.position_columns[1] = column;
          break;
        case BvhChannel::kZposition:
          layout.position_columns[2] = column;
          break;
        case BvhChannel::kXrotation:
          layout.rotation_axes.push_back(0);
          layout.rotation_columns.push_back(column);
          break;
        case BvhChannel::kYrotation:
          layout.rotation_axes.push_back(1);
          layout.rotation_columns.push_back(column);
          break;
        case BvhChannel::kZrotation:
          layout.rotation_axes.push_back(2);
          layout.rotation_columns.push_back(column);
          break;
      }
      ++column;
    }
  }
}

std::vector<int> SourceSkeleton::Children(int joint) const {
  std::vector<int> children;
  for (int j = 0; j < joint_count(); ++j) {
    if (parents_[j] == joint) children.push_back(j);
  }
  return children;
}

void SourceSkeleton::PoseFromValues(const double* values, bool rest, RootPositionMode mode,
                                    SourcePose* out) const {
  const int n = joint_count();
  out->rotations.resize(n);
  out->positions.resize(n);
  for (int j = 0; j < n; ++j) {
    const Layout& layout = layouts_[j];
    const BvhJoint& joint = doc_->joints[j];
    Eigen::Quaterniond local = Eigen::Quaterniond::Identity();
    Eigen::Vector3d translation = joint.offset;
    if (!rest) {
      for (size_t k = 0; k < layout.rotation_axes.size(); ++k) {
        local = local * AxisRotation(layout.rotation_axes[k], values[layout.rotation_columns[k]]);
      }
      const bool root = parents_[j] < 0;
      if (root && mode == RootPositionMode::kAbsolute) {
        for (int a = 0; a < 3; ++a) {
          if (layout.position_columns[a] >= 0) translation[a] = values[layout.position_columns[a]];
        }
      } else if (root) {
        for (int a = 0; a < 3; ++a) {
          if (layout.position_columns[a] >= 0) translation[a] += values[layout.position_columns[a]];
        }
      } else {
        // Position channels on a non-root joint replace its OFFSET.
        for (int a = 0; a < 3; ++a) {
          if (layout.position_columns[a] >= 0) translation[a] = values[layout.position_columns[a]];
        }
      }
    }
    const int parent = parents_[j];
    if (parent < 0) {
      out->rotations[j] = local;
      out->positions[j] = translation;
    } else {
      out->rotations[j] = (out->rotations[parent] * local).normalized();
      out->positions[j] = out->positions[parent] + out->rotations[parent] * translation;
    }
  }
}

void SourceSkeleton::Pose(int frame, RootPositionMode mode, SourcePose* out) const {
  PoseFromValues(doc_->frames[frame].data(), false, mode, out);
}

void SourceSkeleton::RestPose(SourcePose* out) const {
  PoseFromValues(nullptr, true, RootPositionMode::kAbsolute, out);
}

std::optional<Eigen::Vector3d> SourceSkeleton::EndSitePosition(int joint,
                                                               const SourcePose& pose) const {
  const auto& end = doc_->joints[joint].end_site;
  if (!end) return std::nullopt;
  return pose.positions[joint] + pose.rotations[joint] * *end;
}

}  // namespace poise
