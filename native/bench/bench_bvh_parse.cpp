// Parse-speed benchmark for ParseBvh.
//
//   poise_bench_bvh [FILE.bvh | DIRECTORY]
//
// Without an argument it uses the largest .bvh under ../shared/mocap (relative
// to the repository) or /work/shared/mocap. The file is read into memory once
// and parsed kRuns times; the report gives the median and the fastest run and
// the throughput of the median. Without a corpus it says so and exits 0, so
// that it can run anywhere.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "poise/io/bvh.h"

namespace fs = std::filesystem;

namespace {

constexpr int kRuns = 15;

// The largest .bvh under `dir` (recursively), or "" when there is none.
std::string LargestBvhUnder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "";
  std::string best;
  std::uintmax_t best_size = 0;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->path().extension() != ".bvh") continue;
    const std::uintmax_t size = it->file_size(ec);
    if (!ec && size > best_size) {
      best_size = size;
      best = it->path().string();
    }
  }
  return best;
}

std::string DefaultCorpusFile() {
  // native/bench/<this file> -> repository root -> ../shared/mocap
  const fs::path repo = fs::path(__FILE__).parent_path().parent_path().parent_path();
  for (const fs::path& dir : {repo / ".." / "shared" / "mocap", fs::path("/work/shared/mocap")}) {
    const std::string found = LargestBvhUnder(dir);
    if (!found.empty()) return found;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  if (argc > 1) {
    std::error_code ec;
    path = fs::is_directory(argv[1], ec) ? LargestBvhUnder(argv[1]) : argv[1];
    if (path.empty()) {
      std::printf("no .bvh file under %s: nothing to benchmark\n", argv[1]);
      return 0;
    }
  } else {
    path = DefaultCorpusFile();
    if (path.empty()) {
      std::printf(
          "no .bvh corpus found (../shared/mocap, /work/shared/mocap): "
          "nothing to benchmark; pass a file as argument\n");
      return 0;
    }
  }

  std::error_code ec;
  if (!fs::exists(path, ec)) {
    std::printf("%s does not exist: nothing to benchmark\n", path.c_str());
    return 0;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    return 1;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  std::vector<double> seconds;
  std::size_t frames = 0;
  for (int run = 0; run < kRuns; ++run) {
    const auto start = std::chrono::steady_clock::now();
    try {
      const poise::BvhDocument doc = poise::ParseBvh(text, path);
      frames = doc.frames.size();
    } catch (const poise::BvhError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
    const auto stop = std::chrono::steady_clock::now();
    seconds.push_back(std::chrono::duration<double>(stop - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  const double mb = static_cast<double>(text.size()) / 1e6;
  std::printf("file:   %s\n", path.c_str());
  std::printf("size:   %zu bytes (%.2f MB), %zu frames\n", text.size(), mb, frames);
  std::printf("runs:   %d\n", kRuns);
  std::printf("median: %.3f ms\n", median * 1e3);
  std::printf("min:    %.3f ms\n", seconds.front() * 1e3);
  std::printf("speed:  %.1f MB/s (median)\n", mb / median);
  return 0;
}
