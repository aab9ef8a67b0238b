#include "poise/motion/foot_lock.h"

#include <algorithm>

#include "poise/motion/leg_ik.h"
#include "poise/rig/kinematics.h"

namespace poise {
namespace {

constexpr double kPlantHeight = 0.05;  // m: lowest foot point must be this close to the floor
constexpr double kLiftHeight = 0.10;   // m: a predicted foot this high is lifting off

}  // namespace

void FootLock::Apply(const RigSkeleton& skeleton, const Eigen::Vector2d& contacts, RigPose* pose) {
  for (int side = 0; side < 2; ++side) {
    const int upleg = side == 0 ? kLeftUpLeg : kRightUpLeg;
    const int leg = upleg + 1, foot = upleg + 2;
    const RigGlobalPose g = ForwardKinematics(skeleton, *pose);
    Foot& f = feet_[side];
    const double reach = skeleton.BoneLength(upleg) + skeleton.BoneLength(leg);
    const bool overstretched = f.locked && (f.ankle - g.joint_positions[upleg]).norm() > reach;
    // The model's contact output alone is not trusted: a foot also has to be
    // near the floor (its lowest point within kPlantHeight) to be planted.
    const double lowest = LowestFootPointHeight(g, foot);
    if (!f.locked && contacts[side] > on_ && lowest < kPlantHeight) {
      f.locked = true;
      f.ankle = g.joint_positions[foot];
      f.rotation = g.rotations[foot];
      f.release_left = 0;
    } else if (f.locked && (contacts[side] < off_ || overstretched || lowest > kLiftHeight)) {
      // Fade the correction out rather than snapping back to the prediction.
      f.locked = false;
      f.release_left = release_frames_;
      f.release_offset = f.ankle - g.joint_positions[foot];
      f.release_rotation = f.rotation * g.rotations[foot].conjugate();
    }
    Eigen::Vector3d target;
    Eigen::Quaterniond rotation;
    if (f.locked) {
      target = f.ankle;
      rotation = f.rotation;
    } else if (f.release_left > 0) {
      const double w = static_cast<double>(f.release_left--) / (release_frames_ + 1);
      target = g.joint_positions[foot] + w * f.release_offset;
      rotation = Eigen::Quaterniond::Identity().slerp(w, f.release_rotation) * g.rotations[foot];
    } else {
      continue;
    }
    SolveLegIk(skeleton, upleg, target, pose);
    const RigGlobalPose solved = ForwardKinematics(skeleton, *pose);
    pose->local_rotations[foot] = (solved.rotations[leg].conjugate() * rotation).normalized();
  }
}

}  // namespace poise
