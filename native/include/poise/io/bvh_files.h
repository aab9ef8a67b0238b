// Finding BVH files: the folders and files given to `poise fidelity`,
// `poise train` and `poise eval`.
#pragma once

#include <string>
#include <vector>

namespace poise {

// Every .bvh file (extension in any case) below each folder, recursively, plus
// each path that is itself a file; sorted. Throws std::runtime_error for a
// path that does not exist.
std::vector<std::string> FindBvhFiles(const std::vector<std::string>& paths);

}  // namespace poise
