// Length units of BVH files, and telling them apart.
//
// BVH files carry no unit. Poise judges it from the skeleton: an adult's
// standing hip height is about 0.9-1.05 m, i.e. about 1.1 x (thigh + shin).
// The unit that puts the measured legs closest to that wins; if none gives a
// plausible body (hips 0.45-1.6 m) the caller must say which unit it is.
#pragma once

#include <optional>
#include <string>

namespace poise {

// kCmu: the CMU motion capture database's own unit, 1 / 0.45 inch = 5.6444 cm,
// in which files converted from its ASF/AMC without scaling are written.
enum class LengthUnit { kMetre, kCentimetre, kMillimetre, kInch, kCmu };

double MetresPerUnit(LengthUnit unit);
const char* LengthUnitName(LengthUnit unit);  // "m", "cm", "mm", "in", "cmu"
// Parses "m", "cm", "mm", "in", "inch", "inches", "cmu" (any case).
std::optional<LengthUnit> ParseLengthUnit(const std::string& text);

struct UnitGuess {
  LengthUnit unit = LengthUnit::kCentimetre;
  double hip_height_m = 0;  // the standing hip height this unit implies
  std::string reason;       // one sentence for reports
};

// Guesses the unit from the thigh + shin length measured in file units.
// Throws std::runtime_error naming the length when no unit is plausible.
UnitGuess GuessLengthUnit(double thigh_plus_shin);

}  // namespace poise
