// Centre of mass of the rig.
//
// The contract (the add-on, the data set and the evaluation all rely on it):
// each body part j carries its mass RigMass(j) (Table 1 of the paper) at the
// midpoint of its bone, (joint_position[j] + tail_position[j]) / 2; the centre
// of mass is the mass-weighted mean of those midpoints:
//
//   COM = sum_j RigMass(j) * (p[j] + t[j]) / 2  /  sum_j RigMass(j)
//
// Metres, Blender world (Z up), like everything on the rig.
#pragma once

#include <vector>

#include "poise/rig/kinematics.h"

namespace poise {

Eigen::Vector3d CenterOfMass(const RigGlobalPose& global_pose);
Eigen::Vector3d CenterOfMass(const RigSkeleton& skeleton, const RigPose& pose);

// The COM of every frame of `clip`.
std::vector<Eigen::Vector3d> CenterOfMassTrack(const RigClip& clip);
// The same from its posed track (kinematics.h PosedTrack).
std::vector<Eigen::Vector3d> CenterOfMassTrack(const std::vector<RigGlobalPose>& posed);

}  // namespace poise
