// What captured motion measures (gait_metrics.h), by kind of motion (walk,
// run, crouch) and, for steps per metre, by speed: the reference the gait
// bars judge a bake by (gait_evaluation.h, `poise eval`) and the panel's
// "(mocap ...)" figures (the add-on reads it through _poise). Built from a
// folder of captures by `poise reference` (BuildGaitReference, which needs
// the data set) and kept as JSON beside the path suite
// (native/paths/gait_reference.json), so the bars can be checked anywhere.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace poise {

struct GaitReference {
  std::map<std::string, double> skating_cm_s;  // kind -> median over captured clips
  std::map<std::string, int> clips;            // kind -> clips measured
  struct SpeedBin {
    double speed_m_s = 0;    // bin centre
    double steps_per_m = 0;  // median over steady 3 s windows
    int windows = 0;
  };
  std::vector<SpeedBin> steps;  // increasing speed
  // Steps per metre at `speed` (linear between bins, held up to 0.3 m/s
  // beyond them); NaN where the capture has no steady motion that fast.
  double StepsPerMetreAt(double speed) const;

  // The same measured per speed for the envelope (envelope.h): steady
  // windows of walking (walk kinds) and of running (run clips, and the
  // basketball plays' windows faster than kRunFrom), each with the median
  // steps per metre and the median skating of its windows. Empty in a
  // reference written before they existed.
  struct GaitBin {
    double speed_m_s = 0;
    double steps_per_m = 0;
    double skating_cm_s = 0;
    int windows = 0;
  };
  std::vector<GaitBin> walk_bins, run_bins;  // increasing speed
  static constexpr double kRunFrom = 2.0;    // m/s
  // Interpolated linearly between bins; NaN more than `reach` m/s outside
  // them (no captured motion that slow or fast).
  static double StepsAt(const std::vector<GaitBin>& bins, double speed, double reach = 0.3);
  static double SkatingAt(const std::vector<GaitBin>& bins, double speed, double reach = 0.3);
};

void SaveGaitReference(const GaitReference& reference, const std::string& path);
GaitReference LoadGaitReference(const std::string& path);  // throws, naming the file

}  // namespace poise
