// Rotation helpers shared by the BVH conversion, retargeting and learning.
// Quaternions are Eigen's (w, x, y, z), always normalised.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace poise {

// The one axis conversion of the project: BVH's Y-up world to Blender's Z-up
// world, as Blender's BVH importer does by default: (x, y, z) -> (x, -z, y).
// It is a rotation of +90 degrees about X, so rotations convert by conjugation.
Eigen::Vector3d BvhToBlender(const Eigen::Vector3d& v);
Eigen::Vector3d BlenderToBvh(const Eigen::Vector3d& v);
Eigen::Quaterniond BvhToBlender(const Eigen::Quaterniond& q);
Eigen::Quaterniond BlenderToBvh(const Eigen::Quaterniond& q);

// Rotation about axis 0 = X, 1 = Y, 2 = Z by `degrees`.
Eigen::Quaterniond AxisRotation(int axis, double degrees);

// Euler angles (degrees) of `q` for an intrinsic rotation order given as axis
// indices, e.g. {2, 0, 1} for BVH "Zrotation Xrotation Yrotation", so that
// AxisRotation(o[0], a[0]) * AxisRotation(o[1], a[1]) * AxisRotation(o[2], a[2]) == q.
Eigen::Vector3d EulerDegrees(const Eigen::Quaterniond& q, const int order[3]);

// The smallest rotation taking direction `from` to direction `to` (neither
// needs to be unit length). Identity when either is (nearly) zero.
Eigen::Quaterniond SwingBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// The rotation R minimising sum_i w_i |R a_i - b_i|^2 (Wahba's problem, solved
// with an SVD, proper rotation enforced). Vectors need not be unit length.
Eigen::Quaterniond FitRotation(const std::vector<Eigen::Vector3d>& a,
                               const std::vector<Eigen::Vector3d>& b,
                               const std::vector<double>& weights);

// Makes w >= 0 so that q and -q (the same rotation) have one representation
// when a continuous sign is not needed.
Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q);

// Angle of the rotation between a and b, radians, in [0, pi].
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace poise
