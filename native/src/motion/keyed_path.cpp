#include "poise/motion/keyed_path.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "poise/rig/path_filter.h"
#include "poise/rig/resample.h"

namespace poise {

double MonotoneCubic(const std::vector<double>& x, const std::vector<double>& y, double t) {
  const size_t n = x.size();
  if (n == 0) throw std::invalid_argument("MonotoneCubic: no keys");
  if (n == 1 || t <= x.front()) return y.front();
  if (t >= x.back()) return y.back();
  // Secant slopes, then Fritsch-Carlson tangents.
  std::vector<double> d(n - 1), m(n);
  for (size_t i = 0; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (size_t i = 1; i + 1 < n; ++i) {
    m[i] = d[i - 1] * d[i] <= 0 ? 0.0 : 0.5 * (d[i - 1] + d[i]);
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    if (d[i] == 0) {
      m[i] = m[i + 1] = 0;
      continue;
    }
    const double a = m[i] / d[i], b = m[i + 1] / d[i];
    const double s = a * a + b * b;
    if (s > 9) {
      const double tau = 3 / std::sqrt(s);
      m[i] = tau * a * d[i];
      m[i + 1] = tau * b * d[i];
    }
  }
  const size_t i = std::upper_bound(x.begin(), x.end(), t) - x.begin() - 1;
  const double h = x[i + 1] - x[i], u = (t - x[i]) / h;
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  return h00 * y[i] + h10 * h * m[i] + h01 * y[i + 1] + h11 * h * m[i + 1];
}

SampledPath SamplePath(const KeyedPath& path, double standing_com_height) {
  if (path.keys.empty()) throw std::invalid_argument(path.name + ": a path needs a key");
  std::vector<double> times;
  std::vector<std::vector<double>> channels(4);
  for (const PathKey& k : path.keys) {
    times.push_back(k.time);
    for (int a = 0; a < 3; ++a) channels[a].push_back(k.position[a]);
    channels[3].push_back(k.heading_deg * M_PI / 180);
  }
  constexpr double kFps = 30;
  const int frames = FrameCountOver(times.back() - times.front(), kFps, FrameSpan::kWithin);
  SampledPath out;
  for (int f = 0; f < frames; ++f) {
    const double t = times.front() + f / kFps;
    out.com.emplace_back(MonotoneCubic(times, channels[0], t), MonotoneCubic(times, channels[1], t),
                         standing_com_height + MonotoneCubic(times, channels[2], t));
    if (path.facing) out.headings.push_back(MonotoneCubic(times, channels[3], t));
  }
  return out;
}

std::vector<Eigen::Vector3d> KeyLikeAnAnimator(const std::vector<Eigen::Vector3d>& path,
                                               int key_every) {
  const int n = static_cast<int>(path.size());
  if (n < 2 || key_every < 1) return path;
  const std::vector<Eigen::Vector3d> smooth = SmoothPath(path, 10, 10);
  std::vector<double> times;
  std::vector<std::vector<double>> channels(3);
  for (int f = 0;; f = std::min(n - 1, f + key_every)) {
    times.push_back(f);
    for (int a = 0; a < 3; ++a) channels[a].push_back(smooth[f][a]);
    if (f == n - 1) break;
  }
  std::vector<Eigen::Vector3d> out(n);
  for (int f = 0; f < n; ++f) {
    for (int a = 0; a < 3; ++a) out[f][a] = MonotoneCubic(times, channels[a], f);
  }
  return out;
}

std::vector<KeyedPath> LoadPathSuite(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open the path suite");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file + ": not valid JSON (" + e.what() + ")");
  }
  std::vector<KeyedPath> out;
  if (!j.contains("paths") || !j["paths"].is_array()) {
    throw std::runtime_error(file + ": expected {\"paths\": [...]}");
  }
  for (size_t p = 0; p < j["paths"].size(); ++p) {
    const auto& e = j["paths"][p];
    KeyedPath path;
    const std::string where = file + ": path " + std::to_string(p);
    try {
      path.name = e.at("name").get<std::string>();
      path.kind = e.at("kind").get<std::string>();
      path.description = e.value("description", "");
      path.facing = e.value("facing", false);
      for (size_t k = 0; k < e.at("keys").size(); ++k) {
        const auto& key = e["keys"][k];
        const size_t need = path.facing ? 5 : 4;
        if (!key.is_array() || key.size() < need) {
          throw std::runtime_error("key " + std::to_string(k) + " needs " + std::to_string(need) +
                                   " numbers [t, x, y, dz" + (path.facing ? ", heading" : "") +
                                   "]");
        }
        PathKey pk;
        pk.time = key[0].get<double>();
        pk.position = {key[1].get<double>(), key[2].get<double>(), key[3].get<double>()};
        if (path.facing) pk.heading_deg = key[4].get<double>();
        if (!std::isfinite(pk.time) || !pk.position.allFinite() ||
            (!path.keys.empty() && pk.time <= path.keys.back().time)) {
          throw std::runtime_error("key " + std::to_string(k) +
                                   " is not finite or not later than the key before it");
        }
        path.keys.push_back(pk);
      }
      if (path.keys.empty()) throw std::runtime_error("no keys");
    } catch (const std::exception& ex) {
      throw std::runtime_error(where + " (" + (path.name.empty() ? "?" : path.name) +
                               "): " + ex.what());
    }
    out.push_back(std::move(path));
  }
  return out;
}

}  // namespace poise
