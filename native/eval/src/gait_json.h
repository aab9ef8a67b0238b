// JSON pieces shared by the evaluation files (evaluation.cpp,
// gait_evaluation.cpp, envelope.cpp): a number that is null when NaN (so a
// measure that has nothing to measure reads as missing, not as a value), and
// a list of gait checks.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "poise/eval/gait_evaluation.h"

namespace poise {

inline nlohmann::json JsonNumber(double v) {
  return std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
}

// [{"name", "value", "low", "high", "pass", "applicable"}, ...]
inline nlohmann::json ChecksJson(const std::vector<GaitCheck>& checks) {
  nlohmann::json out = nlohmann::json::array();
  for (const GaitCheck& c : checks) {
    out.push_back({{"name", c.name},
                   {"value", c.value},
                   {"low", JsonNumber(c.limit_low)},
                   {"high", JsonNumber(c.limit_high)},
                   {"pass", c.pass},
                   {"applicable", c.applicable}});
  }
  return out;
}

}  // namespace poise
