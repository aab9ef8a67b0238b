// A generated clip's gait as CSV, for plots (scripts/plot_feet.py): per frame
// the time (s), the COM (x, y, z), each foot's foot point (x, y, z; the lower
// of ankle and toe end, gait_metrics.h) and contact (0/1), metres, Z up.
#pragma once

#include <string>

#include "poise/rig/rig.h"

namespace poise::cli {

void WriteGaitTrack(const RigClip& clip, const std::string& path);

}  // namespace poise::cli
