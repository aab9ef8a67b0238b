#include "default_model.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace poise::cli {

std::string DefaultModelPath() {
  if (const char* env = std::getenv("POISE_MODEL"); env && *env) return env;
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto installed =
        exe.parent_path().parent_path() / "share" / "poise" / "poise_default.pmdl";
    if (std::filesystem::exists(installed)) return installed.string();
  }
  return POISE_SOURCE_MODEL;
}

}  // namespace poise::cli
