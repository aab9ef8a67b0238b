// Where the CLI finds the shipped model when --model is not given.
#pragma once

#include <string>

namespace poise::cli {

// $POISE_MODEL if set, else models/poise_default.pmdl beside the installed
// binary (../share/poise/), else the one in the source tree.
std::string DefaultModelPath();

}  // namespace poise::cli
