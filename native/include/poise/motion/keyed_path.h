// COM paths as an animator keys them: a few keys, smooth interpolation.
//
// A keyed path is a list of keys (time in seconds; x, y on the floor and the
// COM height offset from standing, metres, Blender's Z-up world; optionally
// the facing heading in degrees, 0 facing -Y as the rig rests, 90 facing +X).
// Between keys every channel is interpolated with a monotone cubic (Fritsch
// and Carlson 1980), which, like Blender's auto-clamped Bezier handles, never
// overshoots a key: a path that stops, stops.
//
// A path suite is a JSON file:
//   {"paths": [{"name": "walk_1.2", "kind": "walk", "description": "...",
//               "keys": [[t, x, y, dz], ...],             // or [t, x, y, dz, heading_deg]
//               "facing": true}, ...]}                     // heading given in the keys
// `kind` says which captured motion the path is judged against: walk, run,
// crouch, stand or turn (on the spot).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace poise {

struct PathKey {
  double time = 0;                    // s
  Eigen::Vector3d position{0, 0, 0};  // x, y, height offset from standing (m)
  double heading_deg = 0;
};

struct KeyedPath {
  std::string name, kind, description;
  std::vector<PathKey> keys;  // increasing times, at least one
  bool facing = false;        // the keys' headings are the facing
};

struct SampledPath {
  std::vector<Eigen::Vector3d> com;  // per frame at 30 fps, z = standing height + offset
  std::vector<double> headings;      // radians per frame; empty unless the path gives facing
};

// Monotone cubic interpolation of (times, values) at `t` (held beyond the
// ends). Times increasing, at least one.
double MonotoneCubic(const std::vector<double>& times, const std::vector<double>& values, double t);

// Samples `path` at 30 fps from its first key's time to its last.
// `standing_com_height` (m) is the height of the COM of the body standing.
SampledPath SamplePath(const KeyedPath& path, double standing_com_height);

// A captured COM path as an animator would key it: low-passed (a Gaussian of
// 10 frames, which leaves 11% of a 1 Hz sway), keyed every `key_every`
// frames (and on the last), and interpolated again with MonotoneCubic.
std::vector<Eigen::Vector3d> KeyLikeAnAnimator(const std::vector<Eigen::Vector3d>& path,
                                               int key_every = 10);

// Reads a suite file. Throws std::runtime_error naming the file and the path
// (and key) that is malformed.
std::vector<KeyedPath> LoadPathSuite(const std::string& file);

}  // namespace poise
