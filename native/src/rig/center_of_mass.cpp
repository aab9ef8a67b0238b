#include "poise/rig/center_of_mass.h"

namespace poise {

Eigen::Vector3d CenterOfMass(const RigGlobalPose& global_pose) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (int j = 0; j < kRigJointCount; ++j) {
    weighted += RigMass(j) * 0.5 * (global_pose.joint_positions[j] + global_pose.tail_positions[j]);
  }
  return weighted / RigTotalMass();
}

Eigen::Vector3d CenterOfMass(const RigSkeleton& skeleton, const RigPose& pose) {
  return CenterOfMass(ForwardKinematics(skeleton, pose));
}

std::vector<Eigen::Vector3d> CenterOfMassTrack(const std::vector<RigGlobalPose>& posed) {
  std::vector<Eigen::Vector3d> track;
  track.reserve(posed.size());
  for (const RigGlobalPose& global_pose : posed) track.push_back(CenterOfMass(global_pose));
  return track;
}

std::vector<Eigen::Vector3d> CenterOfMassTrack(const RigClip& clip) {
  std::vector<Eigen::Vector3d> track;
  track.reserve(clip.poses.size());
  RigGlobalPose global_pose;
  for (const RigPose& pose : clip.poses) {
    ForwardKinematics(clip.skeleton, pose, &global_pose);
    track.push_back(CenterOfMass(global_pose));
  }
  return track;
}

}  // namespace poise
