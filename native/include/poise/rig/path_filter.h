// Low-pass filters over paths sampled at 30 fps.
//
// A captured COM path carries the body's step-by-step sway (about 1 Hz
// sideways, 2 Hz up and down); a path an animator keys does not. Poise reads
// COM paths through the same low-pass filter in training and in a bake, so
// the network never learns to use the sway as its step clock, and holds only
// the low-frequency part of the path exactly (motion_generator.h).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "poise/rig/rig.h"

namespace poise {

// The path filtered with a Gaussian of `sigma_xy` frames horizontally and
// `sigma_z` frames vertically (window +-3 sigma). Beyond the ends the path is
// taken to stay at its first and last sample (a path that starts from
// standing stays standing). A sigma <= 0 leaves that axis as it is; a
// straight line at constant speed is kept exactly away from the ends.
std::vector<Eigen::Vector3d> SmoothPath(const std::vector<Eigen::Vector3d>& path, double sigma_xy,
                                        double sigma_z);

// Headings (radians about Z) filtered as unit vectors (cos, sin) with a
// Gaussian of `sigma` frames, unwrapped so the result is continuous (it may
// leave [-pi, pi]).
std::vector<double> SmoothHeadings(const std::vector<double>& headings, double sigma);

// The direction of travel of a COM path as a heading per frame (0 facing -Y,
// the rig's rest; pi/2 facing +X): the heading of the horizontal velocity
// where the path moves faster than `min_speed` (m/s), held where it is
// slower, the first moving heading before the path first moves (0 when it
// never does), then smoothed (SmoothHeadings, 5 frames).
std::vector<double> HeadingsOfTravel(const std::vector<Eigen::Vector3d>& path,
                                     double min_speed = 0.3);

// The facing of a clip: the Hips heading per frame (kinematics.h HeadingOf),
// smoothed as unit vectors over about 0.5 s (kFacingSigma frames), so it
// follows where the body faces and not its sway within a step. What the data
// set teaches as facing, `poise com` writes and Extract COM keys.
inline constexpr double kFacingSigma = 5;
std::vector<double> FacingHeadings(const RigClip& clip);

}  // namespace poise
