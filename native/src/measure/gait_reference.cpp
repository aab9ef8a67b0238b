#include "poise/measure/gait_reference.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace poise {

double GaitReference::StepsPerMetreAt(double speed) const {
  if (steps.empty() || speed > steps.back().speed_m_s + 0.3) return NAN;
  if (speed <= steps.front().speed_m_s) return steps.front().steps_per_m;
  for (size_t i = 1; i < steps.size(); ++i) {
    if (speed <= steps[i].speed_m_s) {
      const double u =
          (speed - steps[i - 1].speed_m_s) / (steps[i].speed_m_s - steps[i - 1].speed_m_s);
      return steps[i - 1].steps_per_m + u * (steps[i].steps_per_m - steps[i - 1].steps_per_m);
    }
  }
  return steps.back().steps_per_m;
}

namespace {

// Linear in speed between bins, NaN beyond `reach` of the first or last.
double InterpolateBins(const std::vector<GaitReference::GaitBin>& bins, double speed, double reach,
                       double GaitReference::GaitBin::*field) {
  if (bins.empty() || speed < bins.front().speed_m_s - reach ||
      speed > bins.back().speed_m_s + reach) {
    return NAN;
  }
  if (speed <= bins.front().speed_m_s) return bins.front().*field;
  for (size_t i = 1; i < bins.size(); ++i) {
    if (speed <= bins[i].speed_m_s) {
      const double u =
          (speed - bins[i - 1].speed_m_s) / (bins[i].speed_m_s - bins[i - 1].speed_m_s);
      return bins[i - 1].*field + u * (bins[i].*field - bins[i - 1].*field);
    }
  }
  return bins.back().*field;
}

}  // namespace

double GaitReference::StepsAt(const std::vector<GaitBin>& bins, double speed, double reach) {
  return InterpolateBins(bins, speed, reach, &GaitBin::steps_per_m);
}

double GaitReference::SkatingAt(const std::vector<GaitBin>& bins, double speed, double reach) {
  return InterpolateBins(bins, speed, reach, &GaitBin::skating_cm_s);
}

void SaveGaitReference(const GaitReference& r, const std::string& path) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& b : r.steps) {
    steps.push_back(
        {{"speed_m_s", b.speed_m_s}, {"steps_per_m", b.steps_per_m}, {"windows", b.windows}});
  }
  auto bins = [](const std::vector<GaitReference::GaitBin>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& b : v) {
      out.push_back({{"speed_m_s", b.speed_m_s},
                     {"steps_per_m", b.steps_per_m},
                     {"skating_cm_s", b.skating_cm_s},
                     {"windows", b.windows}});
    }
    return out;
  };
  const nlohmann::json j = {
      {"about",
       "captured gait reference (poise reference): median foot skating per kind over clips, "
       "and median steps per metre of steady windows (3 s walking, 1.5 s running) per 0.2 m/s "
       "speed bin; measures of "
       "gait_metrics.h"},
      {"skating_cm_s", r.skating_cm_s},
      {"clips", r.clips},
      {"steps_per_m", steps},
      {"envelope_about",
       "per 0.2 m/s bin of steady windows: walks (walk kinds, under 2 m/s) and runs (run "
       "clips and the basketball plays' windows, 2 m/s and faster), median steps per metre "
       "and median skating"},
      {"walk_bins", bins(r.walk_bins)},
      {"run_bins", bins(r.run_bins)}};
  std::ofstream out(path);
  out << j.dump(1) << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write the gait reference");
}

GaitReference LoadGaitReference(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": no gait reference; write one with `poise reference DIR -o " +
                             path + "`");
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    GaitReference r;
    r.skating_cm_s = j.at("skating_cm_s").get<std::map<std::string, double>>();
    r.clips = j.value("clips", std::map<std::string, int>{});
    for (const auto& b : j.at("steps_per_m")) {
      r.steps.push_back({b.at("speed_m_s"), b.at("steps_per_m"), b.value("windows", 0)});
    }
    for (const char* key : {"walk_bins", "run_bins"}) {
      if (!j.contains(key)) continue;
      for (const auto& b : j.at(key)) {
        (std::string(key) == "run_bins" ? r.run_bins : r.walk_bins)
            .push_back({b.at("speed_m_s"), b.at("steps_per_m"), b.at("skating_cm_s"),
                        b.value("windows", 0)});
      }
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a gait reference (" + e.what() + ")");
  }
}

}  // namespace poise
