// Motion quality measures (all on rig clips at 30 fps, metres, Z up).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "poise/rig/rig.h"

namespace poise {

// Mean horizontal speed (cm/s) of each foot's lowest point (ankle or toe tip,
// whichever is lower) over the frames where that point is within
// `contact_height` (metres, default 2.5 cm) of the floor; the floor is
// `floor` or, when NaN, the clip's 5th-percentile foot height.
double FootSkatingCmPerS(const RigClip& clip, double contact_height = 0.025, double floor = NAN);

// Mean magnitude of the third time derivative of the joint positions (m/s^3).
double MeanJerk(const RigClip& clip);

// Distance between the clip's COM and `com_path` per frame (metres); the
// first min(n, m) frames are compared.
void ComTrackingError(const RigClip& clip, const std::vector<Eigen::Vector3d>& com_path,
                      double* out_mean, double* out_max);
// The same of a COM track already computed (center_of_mass.h CenterOfMassTrack).
void ComTrackingError(const std::vector<Eigen::Vector3d>& track,
                      const std::vector<Eigen::Vector3d>& com_path, double* out_mean,
                      double* out_max);

struct PoseErrors {
  double joint_angle_deg = 0;   // mean angle between local rotations
  double position_cm = 0;       // mean joint position distance, world
  double root_relative_cm = 0;  // same with both roots at the origin
};
// Compares the first min(n, m) frames of two clips (skeletons may differ).
PoseErrors ComparePoses(const RigClip& a, const RigClip& b);

}  // namespace poise
