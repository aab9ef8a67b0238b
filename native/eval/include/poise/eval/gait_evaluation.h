// Judging gait the way a bake runs: from standing, on keyed paths.
//
//  - GaitReference: what captured motion measures (gait_metrics.h), by kind
//    of motion (walk, run, crouch) and, for steps per metre, by speed; built
//    from a folder of captures (`poise reference`) and kept as JSON beside
//    the path suite, so the bars can be checked anywhere;
//  - the path suite (keyed_path.h) generated from standing and scored
//    against the bars of the issue "Walk, don't glide":
//      skating      <= 1.5 x the captured skating of the same kind,
//      steps/metre  within 25% of the captured reference at the path's speed,
//      clearance    median swing clearance >= 5 cm,
//      first step   within 0.5 s of the COM starting to move,
//      standing     no step, foot motion < 2 cm/s, heading change < 5 deg,
//      turning      (on the spot) skating <= 1.5 x the captured walk's,
//      floor        no foot point below -1 cm.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "poise/measure/gait_metrics.h"
#include "poise/measure/gait_reference.h"
#include "poise/motion/keyed_path.h"
#include "poise/motion/motion_generator.h"
#include "poise/net/model.h"

namespace poise {

// walk, run, crouch, stand (idle and in-place turns) or other, from a
// manifest category.
std::string GaitKindOf(const std::string& category);

GaitReference BuildGaitReference(const std::vector<std::string>& files,
                                 const std::function<void(const std::string&)>& log = {});

struct GaitCheck {
  std::string name;
  double value = 0, limit_low = 0, limit_high = 0;
  bool pass = false;
  bool applicable = true;  // false: no captured reference to judge it by
};
// The bars for motion of `kind` measured as `gait`, whose COM moved at
// `moving_speed` (m/s, mean over its moving frames).
std::vector<GaitCheck> GaitBars(const std::string& kind, const GaitMeasures& gait,
                                double moving_speed, const GaitReference& reference);

// "all met" or "missed: NAME, ...", then "; no captured reference for
// NAME, ..." for the checks that could not be judged: a table's bars column.
std::string ChecksSummary(const std::vector<GaitCheck>& checks);

// MovingSpeed (the speed the bars are judged at) is in gait_metrics.h.

struct PathScore {
  std::string name, kind, method;
  bool facing_given = false;
  GaitMeasures gait;
  double moving_speed = 0;
  double com_mean_cm = 0, com_max_cm = 0;          // against the keyed path
  double com_low_mean_cm = 0, com_low_max_cm = 0;  // low-passed, both sides
  double heading_error_deg = NAN;                  // median, facing paths only
  std::vector<GaitCheck> checks;
  bool pass() const;
};

// Generates every path from standing and scores it.
std::vector<PathScore> EvaluatePathSuite(std::shared_ptr<const Model> model,
                                         const std::string& method,
                                         const std::vector<KeyedPath>& suite,
                                         const GaitReference& reference,
                                         const GeneratorOptions& options = {},
                                         std::vector<RigClip>* out_clips = nullptr);

std::string PathScoreTable(const std::vector<PathScore>& scores);
std::string PathScoresJson(const std::vector<PathScore>& scores);

}  // namespace poise
