#include "poise/motion/crouch_variant.h"

#include <cmath>

#include "poise/motion/leg_ik.h"
#include "poise/rig/kinematics.h"

namespace poise {

double CrouchProfile::DepthAt(int frame) const {
  const double t = frame / RigClip::kFps;
  return max_depth * 0.5 * (1.0 - std::cos(2.0 * M_PI * t / period + phase));
}

RigClip CrouchVariant(const RigClip& clip, const CrouchProfile& profile) {
  RigClip out;
  out.skeleton = clip.skeleton;
  out.poses.reserve(clip.poses.size());
  RigGlobalPose g;
  for (int f = 0; f < clip.frame_count(); ++f) {
    RigPose pose = clip.poses[f];
    ForwardKinematics(clip.skeleton, pose, &g);
    pose.root_position.z() -= profile.DepthAt(f);
    for (int upleg : {kLeftUpLeg, kRightUpLeg}) {
      SolveLegIk(clip.skeleton, upleg, g.joint_positions[upleg + 2], &pose);
    }
    out.poses.push_back(pose);
  }
  return out;
}

}  // namespace poise
