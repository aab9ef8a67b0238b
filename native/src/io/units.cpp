#include "poise/io/units.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace poise {
namespace {

// Standing hip height of an adult is ~0.9-1.05 m; the ankle adds ~10% to the
// thigh + shin length.
constexpr double kTypicalHipHeightM = 0.97;
constexpr double kHipHeightPerLegLength = 1.1;
constexpr double kMinPlausibleHipHeightM = 0.45;
constexpr double kMaxPlausibleHipHeightM = 1.6;

}  // namespace

double MetresPerUnit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre:
      return 1.0;
    case LengthUnit::kCentimetre:
      return 0.01;
    case LengthUnit::kMillimetre:
      return 0.001;
    case LengthUnit::kInch:
      return 0.0254;
    case LengthUnit::kCmu:
      return 0.0254 / 0.45;
  }
  return 1.0;
}

const char* LengthUnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre:
      return "m";
    case LengthUnit::kCentimetre:
      return "cm";
    case LengthUnit::kMillimetre:
      return "mm";
    case LengthUnit::kInch:
      return "in";
    case LengthUnit::kCmu:
      return "cmu";
  }
  return "?";
}

std::optional<LengthUnit> ParseLengthUnit(const std::string& text) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "m" || t == "metre" || t == "meter" || t == "metres" || t == "meters")
    return LengthUnit::kMetre;
  if (t == "cm") return LengthUnit::kCentimetre;
  if (t == "mm") return LengthUnit::kMillimetre;
  if (t == "in" || t == "inch" || t == "inches") return LengthUnit::kInch;
  if (t == "cmu") return LengthUnit::kCmu;
  return std::nullopt;
}

UnitGuess GuessLengthUnit(double thigh_plus_shin) {
  const LengthUnit units[] = {LengthUnit::kMetre, LengthUnit::kCentimetre, LengthUnit::kInch,
                              LengthUnit::kMillimetre, LengthUnit::kCmu};
  UnitGuess best;
  double best_distance = INFINITY;
  for (LengthUnit unit : units) {
    const double hip = thigh_plus_shin * kHipHeightPerLegLength * MetresPerUnit(unit);
    const double distance = std::abs(std::log(hip / kTypicalHipHeightM));
    if (distance < best_distance) {
      best_distance = distance;
      best.unit = unit;
      best.hip_height_m = hip;
    }
  }
  std::ostringstream why;
  if (!(best.hip_height_m >= kMinPlausibleHipHeightM &&
        best.hip_height_m <= kMaxPlausibleHipHeightM)) {
    why << "cannot tell the length unit: thigh + shin measure " << thigh_plus_shin
        << " file units, which is no adult body in m, cm, mm, inches or CMU units; pass "
           "the unit (--source-units m|cm|mm|in|cmu)";
    throw std::runtime_error(why.str());
  }
  why << "thigh + shin = " << thigh_plus_shin << " file units; as "
      << (best.unit == LengthUnit::kCmu ? "CMU units (1/0.45 inch)" : LengthUnitName(best.unit))
      << " the standing hips are ~" << std::round(best.hip_height_m * 100) / 100 << " m";
  best.reason = why.str();
  return best;
}

}  // namespace poise
