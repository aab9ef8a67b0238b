#include "poise/rig/path_filter.h"

#include <algorithm>
#include <cmath>

#include "poise/rig/kinematics.h"

namespace poise {
namespace {

std::vector<double> Kernel(double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> k(2 * radius + 1);
  double sum = 0;
  for (int i = -radius; i <= radius; ++i)
    sum += k[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (double& w : k) w /= sum;
  return k;
}

// One axis of `path` (or a scalar sequence) filtered with edge values held.
template <typename Get>
std::vector<double> Filter(int n, double sigma, Get get) {
  std::vector<double> out(n);
  if (!(sigma > 0)) {
    for (int f = 0; f < n; ++f) out[f] = get(f);
    return out;
  }
  const std::vector<double> k = Kernel(sigma);
  const int radius = static_cast<int>(k.size() / 2);
  for (int f = 0; f < n; ++f) {
    double s = 0;
    for (int i = -radius; i <= radius; ++i) s += k[i + radius] * get(std::clamp(f + i, 0, n - 1));
    out[f] = s;
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3d> SmoothPath(const std::vector<Eigen::Vector3d>& path, double sigma_xy,
                                        double sigma_z) {
  const int n = static_cast<int>(path.size());
  std::vector<Eigen::Vector3d> out(path);
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double> a =
        Filter(n, axis < 2 ? sigma_xy : sigma_z, [&](int f) { return path[f][axis]; });
    for (int f = 0; f < n; ++f) out[f][axis] = a[f];
  }
  return out;
}

std::vector<double> SmoothHeadings(const std::vector<double>& headings, double sigma) {
  const int n = static_cast<int>(headings.size());
  const auto c = Filter(n, sigma, [&](int f) { return std::cos(headings[f]); });
  const auto s = Filter(n, sigma, [&](int f) { return std::sin(headings[f]); });
  std::vector<double> out(n);
  for (int f = 0; f < n; ++f) {
    // Where the window's headings cancel out, keep the raw heading.
    double a = std::hypot(c[f], s[f]) > 1e-6 ? std::atan2(s[f], c[f]) : headings[f];
    if (f > 0) a = out[f - 1] + std::remainder(a - out[f - 1], 2 * M_PI);  // unwrap
    out[f] = a;
  }
  return out;
}

std::vector<double> HeadingsOfTravel(const std::vector<Eigen::Vector3d>& path, double min_speed) {
  const int n = static_cast<int>(path.size());
  std::vector<double> raw(n, 0);
  constexpr int kSpan = 3;  // frames either side for the velocity
  constexpr double kFps = 30;
  int first_moving = -1;
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - kSpan), b = std::min(n - 1, f + kSpan);
    if (b == a) continue;
    const Eigen::Vector2d v = (path[b] - path[a]).head<2>() * kFps / (b - a);
    if (v.norm() > min_speed) {
      // Facing (sin h, -cos h) along v.
      raw[f] = std::atan2(v.x(), -v.y());
      if (first_moving < 0) first_moving = f;
    } else {
      raw[f] = NAN;
    }
  }
  if (first_moving < 0) return std::vector<double>(n, 0.0);
  for (int f = 0; f < first_moving; ++f) raw[f] = raw[first_moving];
  for (int f = first_moving + 1; f < n; ++f) {
    if (std::isnan(raw[f])) raw[f] = raw[f - 1];
  }
  return SmoothHeadings(raw, 5);
}

std::vector<double> FacingHeadings(const RigClip& clip) {
  std::vector<double> raw(clip.poses.size());
  for (size_t f = 0; f < raw.size(); ++f) raw[f] = HeadingOf(clip.poses[f].local_rotations[kHips]);
  return SmoothHeadings(raw, kFacingSigma);
}

}  // namespace poise
