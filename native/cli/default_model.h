// Where the CLI finds the shipped model when --model is not given.
#pragma once

#include <string>

namespace poise::cli {

// $POISE_MODEL if set, else models/poise_default.pmdl beside the installed
// binary (../share/poise/), else the one in the source tree.
std::string DefaultModelPath();

// The keyed path suite and the captured gait reference beside it, found the
// same way (share/poise/ beside the binary, else native/paths/ in the source).
std::string DefaultPathSuite();
std::string DefaultGaitReference();

}  // namespace poise::cli
