// The large mocap corpus, kept outside git in ../shared/mocap (see its
// README.md): every file must parse, agree with manifest.csv (an independent
// count of frames and joints), and survive read -> write -> read. Skipped where
// the corpus is not present.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "poise/io/bvh.h"
#include "poise_test_paths.h"

namespace poise {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = POISE_SHARED_MOCAP;

std::vector<fs::path> CorpusFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(kCorpus)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Splits one CSV line, honouring double quotes.
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

struct ManifestRow {
  std::size_t frames = 0;
  std::size_t joints = 0;
  std::string root;
};

// manifest.csv by relative path; empty when there is none.
std::map<std::string, ManifestRow> ReadManifest() {
  std::map<std::string, ManifestRow> rows;
  std::ifstream in(kCorpus / "manifest.csv");
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = SplitCsv(line);
  auto column = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) - header.begin();
  };
  const auto file = column("file"), frames = column("frames"), joints = column("joints"),
             root = column("root");
  const auto needed = static_cast<std::ptrdiff_t>(header.size());
  if (std::max({file, frames, joints, root}) >= needed) return rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitCsv(line);
    if (static_cast<std::ptrdiff_t>(f.size()) < needed) continue;
    rows[f[file]] = {std::stoul(f[frames]), std::stoul(f[joints]), f[root]};
  }
  return rows;
}

bool SameValue(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// First difference between two documents, or "".
std::string FirstDifference(const BvhDocument& a, const BvhDocument& b) {
  if (a.joints.size() != b.joints.size()) return "joint count";
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const BvhJoint& x = a.joints[j];
    const BvhJoint& y = b.joints[j];
    if (x.name != y.name || x.parent != y.parent || x.channels != y.channels) {
      return "joint " + x.name;
    }
    for (int i = 0; i < 3; ++i) {
      if (!SameValue(x.offset[i], y.offset[i])) return "OFFSET of " + x.name;
    }
    if (x.end_site.has_value() != y.end_site.has_value()) return "End Site of " + x.name;
    if (x.end_site) {
      for (int i = 0; i < 3; ++i) {
        if (!SameValue((*x.end_site)[i], (*y.end_site)[i])) return "End Site of " + x.name;
      }
    }
  }
  if (!SameValue(a.frame_time, b.frame_time)) return "frame time";
  if (a.frames.size() != b.frames.size()) return "frame count";
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    if (a.frames[f].size() != b.frames[f].size()) return "row length";
    for (std::size_t c = 0; c < a.frames[f].size(); ++c) {
      if (!SameValue(a.frames[f][c], b.frames[f][c])) {
        return "frame " + std::to_string(f) + " value " + std::to_string(c);
      }
    }
  }
  return "";
}

TEST(BvhCorpus, EveryFileParsesMatchesTheManifestAndRoundTrips) {
  if (!fs::is_directory(kCorpus)) {
    GTEST_SKIP() << "../shared/mocap not found: corpus test skipped (" << kCorpus.string() << ")";
  }
  const std::vector<fs::path> files = CorpusFiles();
  ASSERT_FALSE(files.empty()) << "no .bvh under " << kCorpus;
  const std::map<std::string, ManifestRow> manifest = ReadManifest();
  std::size_t checked_against_manifest = 0;
  for (const fs::path& path : files) {
    const std::string relative = fs::relative(path, kCorpus).generic_string();
    SCOPED_TRACE(relative);
    BvhDocument doc;
    try {
      doc = ReadBvh(path.string());
    } catch (const BvhError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    const auto row = manifest.find(relative);
    if (row != manifest.end()) {
      ++checked_against_manifest;
      EXPECT_EQ(doc.frames.size(), row->second.frames);
      EXPECT_EQ(doc.joints.size(), row->second.joints);
      EXPECT_EQ(doc.joints[0].name, row->second.root);
    }
    const BvhDocument back = ParseBvh(WriteBvhText(doc), relative + " (written)");
    EXPECT_EQ(FirstDifference(doc, back), "");
  }
  if (!manifest.empty()) {
    EXPECT_EQ(checked_against_manifest, files.size());
  }
  std::printf(
      "[ corpus   ] %zu files parsed and round-tripped, %zu checked "
      "against manifest.csv\n",
      files.size(), checked_against_manifest);
}

}  // namespace
}  // namespace poise
