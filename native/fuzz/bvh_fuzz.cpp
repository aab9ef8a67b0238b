// libFuzzer target for the BVH reader (and, on what it accepts, the writer).
//
// Invariants checked on every input:
//  - ParseBvh either returns a document or throws BvhError; anything else
//    (a crash, a sanitizer report, another exception, a hang) is a bug.
//  - A returned document is complete: ChannelCount() values in every frame.
//  - WriteBvhText accepts it, and ParseBvh reads the text back as the same
//    document (values to 1e-9 relative).
// Crashing inputs go into tests/bvh_reader_test.cpp as regression tests.
//
//   scripts/run_fuzz.sh [SECONDS]

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "poise/io/bvh.h"

namespace {

[[noreturn]] void Die(const char* what) {
  std::fprintf(stderr, "bvh_fuzz: invariant broken: %s\n", what);
  std::abort();
}

bool Same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

void CheckSame(const poise::BvhDocument& a, const poise::BvhDocument& b) {
  if (a.joints.size() != b.joints.size()) Die("round trip: joint count");
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const poise::BvhJoint& x = a.joints[j];
    const poise::BvhJoint& y = b.joints[j];
    if (x.name != y.name || x.parent != y.parent || x.channels != y.channels) {
      Die("round trip: joint");
    }
    for (int i = 0; i < 3; ++i) {
      if (!Same(x.offset[i], y.offset[i])) Die("round trip: OFFSET");
    }
    if (x.end_site.has_value() != y.end_site.has_value()) Die("round trip: End Site");
    if (x.end_site) {
      for (int i = 0; i < 3; ++i) {
        if (!Same((*x.end_site)[i], (*y.end_site)[i])) Die("round trip: End Site OFFSET");
      }
    }
  }
  if (!Same(a.frame_time, b.frame_time)) Die("round trip: frame time");
  if (a.frames != b.frames) {
    if (a.frames.size() != b.frames.size()) Die("round trip: frame count");
    for (std::size_t f = 0; f < a.frames.size(); ++f) {
      for (std::size_t c = 0; c < a.frames[f].size(); ++c) {
        if (!Same(a.frames[f][c], b.frames[f][c])) Die("round trip: value");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  poise::BvhDocument doc;
  try {
    doc = poise::ParseBvh(text, "<fuzz>");
  } catch (const poise::BvhError&) {
    return 0;  // malformed input, reported properly
  }
  const std::size_t channels = doc.ChannelCount();
  if (doc.joints.empty() || doc.frames.empty()) Die("empty document returned");
  if (!(doc.frame_time > 0 && doc.frame_time <= 1)) Die("frame time out of range");
  for (const auto& row : doc.frames) {
    if (row.size() != channels) Die("row length != ChannelCount()");
  }
  std::string written;
  try {
    written = poise::WriteBvhText(doc);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    Die("WriteBvhText rejected a document ParseBvh returned");
  }
  try {
    CheckSame(doc, poise::ParseBvh(written, "<written>"));
  } catch (const poise::BvhError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    Die("ParseBvh rejected WriteBvhText's output");
  }
  return 0;
}
