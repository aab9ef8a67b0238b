// COM path files: "frame,x,y,z", one row per frame at 30 fps, metres,
// Blender axes (what `poise com` writes and `poise generate` reads).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace poise::cli {

// Throws std::runtime_error naming the file and line on a bad header, a row
// that is not four numbers, a non-finite value or frames out of order.
std::vector<Eigen::Vector3d> ReadComCsv(const std::string& path);

}  // namespace poise::cli
