#include "poise/leg_ik.h"

#include <algorithm>
#include <cmath>

#include "poise/kinematics.h"

namespace poise {

void SolveLegIk(const RigSkeleton& skeleton, int upleg, const Eigen::Vector3d& target,
                RigPose* pose) {
  const int leg = upleg + 1, foot = upleg + 2;
  const RigGlobalPose g = ForwardKinematics(skeleton, *pose);
  const Eigen::Vector3d a = g.joint_positions[upleg], b = g.joint_positions[leg],
                        c = g.joint_positions[foot];
  const double l1 = (b - a).norm(), l2 = (c - b).norm();
  if (l1 < 1e-6 || l2 < 1e-6) return;
  const double d = std::clamp((target - a).norm(), std::abs(l1 - l2) + 1e-4, (l1 + l2) * 0.995);
  auto angle = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return std::acos(std::clamp(u.normalized().dot(v.normalized()), -1.0, 1.0));
  };
  // Current and wanted angles at the hip (between hip->ankle and hip->knee)
  // and at the knee, by the law of cosines.
  const double hip0 = angle(c - a, b - a), knee0 = angle(a - b, c - b);
  const double hip1 = std::acos(std::clamp((l2 * l2 - l1 * l1 - d * d) / (-2 * l1 * d), -1.0, 1.0));
  const double knee1 =
      std::acos(std::clamp((d * d - l1 * l1 - l2 * l2) / (-2 * l1 * l2), -1.0, 1.0));
  // The knee hinge. A knee bent forward of the hip-ankle line gives the axis
  // -X of the thigh's frame (the rig's legs point down -Z, forward is -Y);
  // near a straight leg the plane of the three joints is noise, so the
  // thigh's axis is used, and the knee never bends backwards.
  const Eigen::Vector3d hinge = -(g.rotations[upleg] * Eigen::Vector3d::UnitX());
  Eigen::Vector3d axis = (c - a).cross(b - a);
  if (axis.norm() < 0.05 * l1 * l2 || axis.dot(hinge) <= 0) axis = hinge;
  axis.normalize();
  const Eigen::Quaterniond r0(Eigen::AngleAxisd(hip1 - hip0, axis));
  const Eigen::Quaterniond r1(Eigen::AngleAxisd(knee1 - knee0, axis));
  // r0 and r1 share their axis, so the new ankle is a + r0 r1-rotated chain.
  const Eigen::Vector3d knee_new = a + r0 * (b - a);
  const Eigen::Vector3d ankle_new = knee_new + r0 * r1 * (c - b);
  const Eigen::Quaterniond r2 = Eigen::Quaterniond::FromTwoVectors(ankle_new - a, target - a);
  const Eigen::Quaterniond upleg_world = (r2 * r0 * g.rotations[upleg]).normalized();
  const Eigen::Quaterniond leg_world = (r2 * r0 * r1 * g.rotations[leg]).normalized();
  pose->local_rotations[upleg] = (g.rotations[kHips].conjugate() * upleg_world).normalized();
  pose->local_rotations[leg] = (upleg_world.conjugate() * leg_world).normalized();
  pose->local_rotations[foot] = (leg_world.conjugate() * g.rotations[foot]).normalized();
}

}  // namespace poise
