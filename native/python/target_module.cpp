// The target functions of _poise (issue 20: bake onto the animator's own
// armature), defined by DefineTargetFunctions from module.cpp. Conventions as
// module.cpp states them: numpy float64 arrays, metres, Z up, quaternions
// (w, x, y, z), user errors as ValueError with the C++ message.
//
// A target skeleton travels as five arguments, one entry per bone, parents
// before children: names (list of str), parents (list of int, -1: a root),
// heads (B, 3), tails (B, 3), rotations (B, 4) bone frame -> world, all at the
// reference pose. A map is `bones` (15 ints, rig order, -1: none) and `ends`
// (15 pairs (bone, tail): the end point of Head, hands and feet; bone -1: the
// mapped bone's own tail).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "poise/rig/rig.h"
#include "poise/target/target_map.h"
#include "poise/target/target_retarget.h"
#include "poise/target/target_skeleton.h"

namespace py = pybind11;

namespace poise {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

void CheckRows(const Array& a, const char* name, py::ssize_t rows, py::ssize_t width) {
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != width) {
    throw std::invalid_argument(std::string(name) + ": expected shape (" + std::to_string(rows) +
                                ", " + std::to_string(width) + ")");
  }
}

TargetSkeleton SkeletonFrom(const std::vector<std::string>& names, const std::vector<int>& parents,
                            const Array& heads, const Array& tails, const Array& rotations) {
  const auto n = static_cast<py::ssize_t>(names.size());
  CheckRows(heads, "heads", n, 3);
  CheckRows(tails, "tails", n, 3);
  CheckRows(rotations, "rotations", n, 4);
  TargetSkeleton s;
  s.names = names;
  s.parents = parents;
  auto h = heads.unchecked<2>();
  auto t = tails.unchecked<2>();
  auto q = rotations.unchecked<2>();
  for (py::ssize_t b = 0; b < n; ++b) {
    s.heads.emplace_back(h(b, 0), h(b, 1), h(b, 2));
    s.tails.emplace_back(t(b, 0), t(b, 1), t(b, 2));
    Eigen::Quaterniond r(q(b, 0), q(b, 1), q(b, 2), q(b, 3));
    if (r.norm() > 1e-8) r.normalize();
    s.rotations.push_back(r);
  }
  ValidateTargetSkeleton(s);
  return s;
}

TargetMap MapFrom(const std::vector<int>& bones, const std::vector<std::pair<int, bool>>& ends) {
  if (bones.size() != kRigJointCount || ends.size() != kRigJointCount) {
    throw std::invalid_argument("bones and ends: expected 15 entries each (rig order), got " +
                                std::to_string(bones.size()) + " and " +
                                std::to_string(ends.size()));
  }
  TargetMap map;
  map.family = "user";
  for (int j = 0; j < kRigJointCount; ++j) {
    map.bones[j] = bones[j];
    map.ends[j] = {ends[j].first, ends[j].second};
  }
  return map;
}

py::dict MapDict(const TargetMap& map) {
  py::dict out;
  out["bones"] = std::vector<int>(map.bones.begin(), map.bones.end());
  std::vector<std::pair<int, bool>> ends;
  for (const TargetPoint& p : map.ends) ends.emplace_back(p.bone, p.tail);
  out["ends"] = ends;
  out["family"] = map.family;
  out["notes"] = map.notes;
  return out;
}

// Rig poses from root (N, 3) and rotations (N, 15, 4).
RigClip ClipFrom(const Array& offsets, const Array& end_offsets, const Array& root,
                 const Array& rotations) {
  CheckRows(offsets, "rig_offsets", kRigJointCount, 3);
  CheckRows(end_offsets, "rig_end_offsets", kRigJointCount, 3);
  if (root.ndim() != 2 || root.shape(1) != 3) {
    throw std::invalid_argument("root: expected shape (N, 3)");
  }
  const py::ssize_t n = root.shape(0);
  if (rotations.ndim() != 3 || rotations.shape(0) != n || rotations.shape(1) != kRigJointCount ||
      rotations.shape(2) != 4) {
    throw std::invalid_argument("rotations: expected shape (N, 15, 4) with N like root's");
  }
  RigClip clip;
  auto o = offsets.unchecked<2>();
  auto e = end_offsets.unchecked<2>();
  for (int j = 0; j < kRigJointCount; ++j) {
    clip.skeleton.offsets[j] = {o(j, 0), o(j, 1), o(j, 2)};
    clip.skeleton.end_offsets[j] = {e(j, 0), e(j, 1), e(j, 2)};
  }
  auto r = root.unchecked<2>();
  auto q = rotations.unchecked<3>();
  clip.poses.resize(n);
  for (py::ssize_t f = 0; f < n; ++f) {
    RigPose& pose = clip.poses[f];
    pose.root_position = {r(f, 0), r(f, 1), r(f, 2)};
    if (!pose.root_position.allFinite()) {
      throw std::invalid_argument("root row " + std::to_string(f) + " is not finite");
    }
    for (int j = 0; j < kRigJointCount; ++j) {
      Eigen::Quaterniond rotation(q(f, j, 0), q(f, j, 1), q(f, j, 2), q(f, j, 3));
      if (!(rotation.norm() > 1e-8) || !rotation.coeffs().allFinite()) {
        throw std::invalid_argument("rotations row " + std::to_string(f) + ": the quaternion of " +
                                    RigJointName(j) + " is not a finite, non-zero quaternion");
      }
      pose.local_rotations[j] = rotation.normalized();
    }
  }
  return clip;
}

const char* KindName(TargetBoneKind kind) {
  switch (kind) {
    case TargetBoneKind::kMapped:
      return "mapped";
    case TargetBoneKind::kShared:
      return "shared";
    case TargetBoneKind::kRigid:
      return "rigid";
  }
  return "rigid";
}

py::dict Retarget(const Array& offsets, const Array& end_offsets, const Array& root,
                  const Array& rotations, const py::object& contacts_in,
                  const std::vector<std::string>& names, const std::vector<int>& parents,
                  const Array& heads, const Array& tails, const Array& target_rotations,
                  const std::vector<int>& bones, const std::vector<std::pair<int, bool>>& ends,
                  bool replant_feet) {
  const RigClip clip = ClipFrom(offsets, end_offsets, root, rotations);
  const TargetSkeleton target = SkeletonFrom(names, parents, heads, tails, target_rotations);
  const TargetMap map = MapFrom(bones, ends);
  std::vector<std::array<bool, 2>> contacts;
  if (!contacts_in.is_none()) {
    const auto c =
        py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(contacts_in);
    if (!c || c.ndim() != 2 || c.shape(1) != 2) {
      throw std::invalid_argument("contacts: expected a (N, 2) boolean array or None");
    }
    auto v = c.unchecked<2>();
    for (py::ssize_t f = 0; f < c.shape(0); ++f) contacts.push_back({v(f, 0), v(f, 1)});
  }
  TargetRetargetOptions options;
  options.replant_feet = replant_feet;
  TargetMotion motion;
  {
    py::gil_scoped_release release;
    motion = RetargetToTarget(clip, contacts, target, map, options);
  }
  const auto n = static_cast<py::ssize_t>(motion.poses.size());
  const auto b_count = static_cast<py::ssize_t>(target.bone_count());
  Array out_rotations({n, b_count, py::ssize_t{4}});
  Array out_heads({n, b_count, py::ssize_t{3}});
  auto q = out_rotations.mutable_unchecked<3>();
  auto h = out_heads.mutable_unchecked<3>();
  for (py::ssize_t f = 0; f < n; ++f) {
    for (py::ssize_t b = 0; b < b_count; ++b) {
      const Eigen::Quaterniond& r = motion.poses[f].rotations[b];
      q(f, b, 0) = r.w();
      q(f, b, 1) = r.x();
      q(f, b, 2) = r.y();
      q(f, b, 3) = r.z();
      for (int k = 0; k < 3; ++k) h(f, b, k) = motion.poses[f].heads[b][k];
    }
  }
  std::vector<std::string> kinds;
  std::vector<int> joints;
  for (const TargetBoneBinding& bb : motion.binding.bones) {
    kinds.push_back(KindName(bb.kind));
    joints.push_back(bb.joint);
  }
  py::dict out;
  out["rotations"] = out_rotations;
  out["heads"] = out_heads;
  out["scale"] = motion.scaling.scale;
  out["origin"] = std::vector<double>{motion.scaling.origin.x(), motion.scaling.origin.y()};
  out["rig_hips_height"] = motion.scaling.rig_hips_height;
  out["target_hips_height"] = motion.scaling.target_hips_height;
  const Eigen::Quaterniond& body = motion.binding.body;
  out["body_align"] = std::vector<double>{body.w(), body.x(), body.y(), body.z()};
  out["kinds"] = kinds;
  out["joints"] = joints;
  out["corrected_frames"] = motion.feet.corrected_frames;
  out["max_correction_m"] = motion.feet.max_correction_m;
  return out;
}

}  // namespace

void DefineTargetFunctions(py::module_& m) {
  m.def(
      "detect_target_map",
      [](const std::vector<std::string>& names, const std::vector<int>& parents, const Array& heads,
         const Array& tails, const Array& rotations) {
        return MapDict(DetectTargetMap(SkeletonFrom(names, parents, heads, tails, rotations)));
      },
      py::arg("names"), py::arg("parents"), py::arg("heads"), py::arg("tails"),
      py::arg("rotations"),
      "The bone map the BVH reader's heuristics find on a target skeleton (target_map.h):\n"
      "dict(bones (15 ints, -1: none), ends (15 (bone, tail) pairs), family, notes).");
  m.def(
      "check_target_map",
      [](const std::vector<std::string>& names, const std::vector<int>& parents, const Array& heads,
         const Array& tails, const Array& rotations, const std::vector<int>& bones,
         const std::vector<std::pair<int, bool>>& ends) {
        return CheckTargetMap(SkeletonFrom(names, parents, heads, tails, rotations),
                              MapFrom(bones, ends));
      },
      py::arg("names"), py::arg("parents"), py::arg("heads"), py::arg("tails"),
      py::arg("rotations"), py::arg("bones"), py::arg("ends"),
      "'' when the map can be baked, else a sentence naming the joint and bone.");
  m.def("retarget_to_target", &Retarget, py::arg("rig_offsets"), py::arg("rig_end_offsets"),
        py::arg("root"), py::arg("rotations"), py::arg("contacts"), py::arg("names"),
        py::arg("parents"), py::arg("heads"), py::arg("tails"), py::arg("target_rotations"),
        py::arg("bones"), py::arg("ends"), py::arg("replant_feet") = true,
        "Puts rig motion (root (N, 3), rotations (N, 15, 4)) on a target skeleton\n"
        "(target_retarget.h); contacts (N, 2) bool re-plant its feet (None: not). Returns\n"
        "dict(rotations (N, B, 4) and heads (N, B, 3) of every bone, world; scale, origin,\n"
        "rig_hips_height, target_hips_height (TargetScaling); body_align (w, x, y, z: the\n"
        "target's reference turned to stand as the rig's rest); kinds and joints per bone\n"
        "('mapped', 'shared', 'rigid'); corrected_frames, max_correction_m).");
}

}  // namespace poise
