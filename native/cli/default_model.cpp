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

namespace {

std::string Shipped(const char* name, const std::string& source_dir) {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto installed = exe.parent_path().parent_path() / "share" / "poise" / name;
    if (std::filesystem::exists(installed)) return installed.string();
  }
  return source_dir + "/" + name;
}

}  // namespace

std::string DefaultPathSuite() { return Shipped("suite.json", POISE_SOURCE_PATHS); }
std::string DefaultGaitReference() { return Shipped("gait_reference.json", POISE_SOURCE_PATHS); }

}  // namespace poise::cli
