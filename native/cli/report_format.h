// Text a person reads about a retarget: shared by inspect, retarget and com.
#pragma once

#include <ostream>

#include "poise/io/retarget.h"

namespace poise::cli {

void PrintRetargetSummary(std::ostream& out, const RetargetReport& report);

}  // namespace poise::cli
