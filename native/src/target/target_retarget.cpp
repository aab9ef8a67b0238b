#include "poise/target/target_retarget.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "poise/rig/clip_ops.h"
#include "poise/rig/kinematics.h"
#include "poise/target/target_feet.h"

namespace poise {
namespace {

using Vec = Eigen::Vector3d;

// Midway between the thighs' heads: where the legs hang from, the point by
// which a target is placed (the bone a skeleton calls its hips starts
// anywhere from the spine's base to above the legs: 6 cm below them on
// Rigify's DEF-spine, 5 cm above on the rig).
Vec HipJoints(const std::vector<Vec>& heads, const TargetMap& map) {
  return 0.5 * (heads[map.bones[kLeftUpLeg]] + heads[map.bones[kRightUpLeg]]);
}

// The rig's hip joints (midway between the thighs' heads) above its lowest
// foot point (ankle or toe tip) at rest.
double RigHipsHeight(const RigSkeleton& rig) {
  const RigGlobalPose rest = ForwardKinematics(rig, RigPose());
  double low = INFINITY;
  for (int foot : {kLeftFoot, kRightFoot}) {
    low = std::min({low, rest.joint_positions[foot].z(), rest.tail_positions[foot].z()});
  }
  return 0.5 * (rest.joint_positions[kLeftUpLeg].z() + rest.joint_positions[kRightUpLeg].z()) - low;
}

// The target's hip joints above its lowest foot point (ankle or toe tip),
// standing as the rig's rest stands: posed by the binding with the rig's rest
// rotations, so that a reference pose that is not standing (a BVH rest with
// its feet along the shins, or lying down) measures its standing height.
double TargetHipsHeight(const RigSkeleton& rig, const TargetSkeleton& t, const TargetMap& map,
                        const TargetBinding& binding) {
  const RigGlobalPose rest = ForwardKinematics(rig, RigPose());
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Vec> heads;
  TargetWorldRotations(t, binding, rest.rotations, &rotations);
  TargetForwardKinematics(t, map.bones[kHips], Vec::Zero(), rotations, &heads);
  double low = INFINITY;
  for (int foot : {kLeftFoot, kRightFoot}) {
    const int b = map.bones[foot];
    const Vec toe = heads[b] + rotations[b] * (t.rotations[b].conjugate() *
                                               (TargetEndPoint(t, map, foot) - t.heads[b]));
    low = std::min({low, heads[b].z(), toe.z()});
  }
  return HipJoints(heads, map).z() - low;
}

}  // namespace

Vec TargetScaling::Apply(const Vec& p) const {
  return {origin.x() + scale * (p.x() - origin.x()), origin.y() + scale * (p.y() - origin.y()),
          target_hips_height + scale * (p.z() - rig_hips_height)};
}

Vec TargetScaling::Invert(const Vec& p) const {
  return {origin.x() + (p.x() - origin.x()) / scale, origin.y() + (p.y() - origin.y()) / scale,
          rig_hips_height + (p.z() - target_hips_height) / scale};
}

double TargetLegLength(const TargetSkeleton& t, const TargetMap& map) {
  double sum = 0;
  for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
    const Vec& hip = t.heads[map.bones[upleg]];
    const Vec& knee = t.heads[map.bones[upleg + 1]];
    const Vec& ankle = t.heads[map.bones[upleg + 2]];
    sum += (knee - hip).norm() + (ankle - knee).norm();
  }
  return 0.5 * sum;
}

TargetMotion RetargetToTarget(const RigClip& clip, const std::vector<std::array<bool, 2>>& contacts,
                              const TargetSkeleton& target, const TargetMap& map,
                              const TargetRetargetOptions& options) {
  TargetMotion out;
  out.binding = BindTarget(clip.skeleton, target, map);  // validates the skeleton and the map
  if (!contacts.empty() && contacts.size() != clip.poses.size()) {
    throw std::invalid_argument("contacts: expected one per pose (" +
                                std::to_string(clip.poses.size()) + "), got " +
                                std::to_string(contacts.size()));
  }
  const double rig_leg = LegLength(clip.skeleton), target_leg = TargetLegLength(target, map);
  if (!(rig_leg > 1e-6) || !(target_leg > 1e-6)) {
    throw std::invalid_argument("target: the legs of '" + target.names[map.bones[kLeftUpLeg]] +
                                "' and '" + target.names[map.bones[kRightUpLeg]] +
                                "' have no length; map the thigh, shin and foot bones");
  }
  TargetScaling& scaling = out.scaling;
  scaling.scale = target_leg / rig_leg;
  scaling.rig_hips_height = RigHipsHeight(clip.skeleton);
  scaling.target_hips_height = TargetHipsHeight(clip.skeleton, target, map, out.binding);
  if (!clip.poses.empty()) scaling.origin = clip.poses.front().root_position.head<2>();

  const int hips = map.bones[kHips];
  const int n = clip.frame_count();
  out.poses.resize(n);
  TargetFeetInput feet;
  feet.rig_ankles.resize(n);
  feet.rig_knee_axes.resize(n);
  feet.rig_toes.resize(n);
  feet.rig_floor_z = scaling.Apply(Vec::Zero()).z();
  RigGlobalPose g;
  for (int f = 0; f < n; ++f) {
    ForwardKinematics(clip.skeleton, clip.poses[f], &g);
    TargetPose& pose = out.poses[f];
    TargetWorldRotations(target, out.binding, g.rotations, &pose.rotations);
    // The hips bone is put where it makes the target's hip joints land on
    // the rig's (scaled): posed once at the origin, then moved.
    TargetForwardKinematics(target, hips, Vec::Zero(), pose.rotations, &pose.heads);
    const Vec rig_hip_joints =
        0.5 * (g.joint_positions[kLeftUpLeg] + g.joint_positions[kRightUpLeg]);
    const Vec root_head = scaling.Apply(rig_hip_joints) - HipJoints(pose.heads, map);
    TargetForwardKinematics(target, hips, root_head, pose.rotations, &pose.heads);
    for (int side = 0; side < 2; ++side) {
      const int upleg = side == 0 ? kLeftUpLeg : kRightUpLeg;
      feet.rig_ankles[f][side] = scaling.Apply(g.joint_positions[upleg + 2]);
      feet.rig_toes[f][side] = scaling.Apply(g.tail_positions[upleg + 2]);
      // The knee's hinge as leg_ik.h has it: -X of the thigh's frame.
      feet.rig_knee_axes[f][side] = -(g.rotations[upleg] * Vec::UnitX());
    }
  }
  if (options.replant_feet && !contacts.empty()) {
    feet.contacts = contacts;
    out.feet = ReplantTargetFeet(target, map, feet, &out.poses);
  }
  return out;
}

}  // namespace poise
