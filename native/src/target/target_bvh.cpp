#include "poise/target/target_bvh.h"

#include <algorithm>
#include <stdexcept>

#include "poise/io/retarget.h"
#include "poise/io/source_skeleton.h"
#include "poise/rig/rotation.h"

namespace poise {
namespace {

using Vec = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

// Per joint, where its channels are in a frame row.
struct ChannelLayout {
  std::vector<int> rotation_axes;     // 0 X, 1 Y, 2 Z, in file order
  std::vector<int> rotation_columns;  // value index of each
  int position_columns[3] = {-1, -1, -1};
  bool has_position() const {
    return position_columns[0] >= 0 || position_columns[1] >= 0 || position_columns[2] >= 0;
  }
};

std::vector<ChannelLayout> Layouts(const BvhDocument& doc) {
  std::vector<ChannelLayout> out(doc.joints.size());
  for (size_t j = 0; j < doc.joints.size(); ++j) {
    int column = static_cast<int>(doc.FirstChannelOf(static_cast<int>(j)));
    for (BvhChannel c : doc.joints[j].channels) {
      const int index = static_cast<int>(c);
      if (index < 3) {
        out[j].position_columns[index] = column;
      } else {
        out[j].rotation_axes.push_back(index - 3);
        out[j].rotation_columns.push_back(column);
      }
      ++column;
    }
  }
  return out;
}

// Euler angles of `local` about the joint's rotation axes, in their order. A
// joint with fewer than three takes the decomposition in its axes followed by
// the missing ones, and keeps its own.
std::vector<double> JointAngles(const Quat& local, const std::vector<int>& axes) {
  if (axes.empty()) return {};
  int order[3];
  int k = 0;
  for (int a : axes) order[k++] = a;
  for (int a = 0; a < 3 && k < 3; ++a) {
    if (std::find(axes.begin(), axes.end(), a) == axes.end()) order[k++] = a;
  }
  const Vec angles = EulerDegrees(local, order);
  return std::vector<double>(angles.data(), angles.data() + axes.size());
}

}  // namespace

TargetBvh ReadTargetBvh(const std::string& path, const std::string& map_path,
                        std::optional<LengthUnit> units) {
  TargetBvh out;
  out.path = path;
  out.document = ReadBvh(path);
  const std::string where = path + ": ";
  // The map first on the skeleton in file units: the unit guess needs the legs.
  const TargetSkeleton in_file_units = TargetSkeletonFromBvh(out.document, 1.0);
  TargetMap map;
  try {
    map =
        map_path.empty() ? DetectTargetMap(in_file_units) : ReadTargetMap(in_file_units, map_path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what());
  }
  if (const std::string problem = CheckTargetMap(in_file_units, map); !problem.empty()) {
    throw std::invalid_argument(
        where + problem +
        (map_path.empty() ? " (pass --map MAP.json, the add-on's bone map format)" : ""));
  }
  if (units) {
    out.metres_per_unit = MetresPerUnit(*units);
    out.unit_reason = std::string("given: ") + LengthUnitName(*units);
  } else {
    const UnitGuess guess = GuessLengthUnit(TargetLegLength(in_file_units, map));
    out.metres_per_unit = MetresPerUnit(guess.unit);
    out.unit_reason = guess.reason;
  }
  out.skeleton = TargetSkeletonFromBvh(out.document, out.metres_per_unit);
  out.map = map;
  // How the file's root position channels read, when it matters (a root
  // OFFSET) and the file has motion to tell.
  const BvhJoint& root = out.document.joints.front();
  if (root.offset.norm() < 1e-9 || out.document.frames.empty()) {
    out.root_reason =
        root.offset.norm() < 1e-9 ? "root OFFSET is zero" : "no motion to tell: absolute";
  } else {
    try {
      out.root_mode = DetectRootMode(out.document, &out.root_reason);
    } catch (const std::exception& e) {
      out.root_reason =
          std::string("the file's motion could not be read (") + e.what() + "): absolute";
    }
  }
  return out;
}

BvhDocument TargetMotionToBvh(const TargetBvh& target, const TargetMotion& motion,
                              std::vector<std::string>* notes) {
  const BvhDocument& file = target.document;
  const int n = static_cast<int>(file.joints.size());
  if (target.skeleton.bone_count() != n) {
    throw std::invalid_argument("target: expected a skeleton of the file's " + std::to_string(n) +
                                " joints, got " + std::to_string(target.skeleton.bone_count()));
  }
  const std::vector<ChannelLayout> layouts = Layouts(file);
  const int hips = target.map.bones[kHips];
  // The joint that carries the root motion: the Hips, or the nearest joint
  // above them with position channels.
  int carrier = hips;
  while (carrier >= 0 && !layouts[carrier].has_position()) carrier = file.joints[carrier].parent;
  if (carrier < 0) {
    throw std::invalid_argument(target.path + ": no joint at or above '" + file.joints[hips].name +
                                "' (the Hips) has position channels, so the file cannot hold "
                                "the body's travel; use a skeleton whose root has Xposition "
                                "Yposition Zposition channels");
  }
  if (notes) {
    for (int j = 0; j < n; ++j) {
      const size_t count = layouts[j].rotation_axes.size();
      if (count == 1 || count == 2) {
        notes->push_back("joint '" + file.joints[j].name + "' has " + std::to_string(count) +
                         " rotation channel(s): only its rotation about them is written");
      }
    }
    if (carrier != hips) {
      notes->push_back("the Hips joint '" + file.joints[hips].name +
                       "' has no position channels: '" + file.joints[carrier].name +
                       "' carries the travel");
    }
  }
  const double units_per_metre = 1.0 / target.metres_per_unit;
  BvhDocument out;
  out.joints = file.joints;
  out.frame_time = 1.0 / RigClip::kFps;
  const size_t width = file.ChannelCount();
  std::vector<Quat> global(n);
  std::vector<Vec> position(n);
  for (const TargetPose& pose : motion.poses) {
    if (static_cast<int>(pose.rotations.size()) != n || static_cast<int>(pose.heads.size()) != n) {
      throw std::invalid_argument("target motion: expected " + std::to_string(n) +
                                  " bones per pose, got " + std::to_string(pose.rotations.size()));
    }
    std::vector<double> row(width, 0.0);
    // File axes and units: a bone's world rotation in Blender's axes is the
    // conjugate of the file's (rotation.h), and so are its positions.
    for (int j = 0; j < n; ++j) {
      global[j] = BlenderToBvh(pose.rotations[j]).normalized();
      position[j] = BlenderToBvh(pose.heads[j]) * units_per_metre;
    }
    // The travel's carrier: placed so that the Hips, hanging from it by the
    // OFFSETs in between, land on the motion's.
    Vec carrier_position = position[carrier];
    if (carrier != hips) {
      Vec hips_from_carrier(0, 0, 0);
      for (int j = hips; j != carrier; j = file.joints[j].parent) {
        hips_from_carrier += global[file.joints[j].parent] * file.joints[j].offset;
      }
      carrier_position = position[hips] - hips_from_carrier;
    }
    for (int j = 0; j < n; ++j) {
      const int parent = file.joints[j].parent;
      const ChannelLayout& layout = layouts[j];
      const Quat local = parent < 0 ? global[j] : Quat(global[parent].conjugate() * global[j]);
      const std::vector<double> angles = JointAngles(local, layout.rotation_axes);
      for (size_t k = 0; k < angles.size(); ++k) row[layout.rotation_columns[k]] = angles[k];
      if (!layout.has_position()) continue;
      const Vec world = j == carrier ? carrier_position : position[j];
      // A root's channels hold its world position; any other joint's its
      // offset from its parent, in the parent's frame.
      Vec translation =
          parent < 0 ? world : Vec(global[parent].conjugate() * (world - position[parent]));
      if (parent < 0 && target.root_mode == RootPositionMode::kOffsetPlusChannels) {
        translation -= file.joints[j].offset;
      }
      for (int a = 0; a < 3; ++a) {
        if (layout.position_columns[a] >= 0) row[layout.position_columns[a]] = translation[a];
      }
    }
    out.frames.push_back(std::move(row));
  }
  return out;
}

}  // namespace poise
