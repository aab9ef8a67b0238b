// Where the tests find the checkout's files: the committed fixtures
// (native/tests/fixtures), the shipped and the paper models (models/), the
// gait reference (native/paths/gait_reference.json), and the optional large
// corpus ../shared/mocap beside the checkout (it may not exist: the tests
// that need it skip). The absolute paths are written at configure time into
// one generated source (poise_test_paths.cpp.in, the poise_test_paths
// library), so that the tests using them are not compiled with the
// checkout's location in them and a compiler cache can serve them to a clone
// in another folder.
#pragma once

namespace poise::test_paths {

const char* FixturesDir();        // native/tests/fixtures
const char* SharedMocapDir();     // ../shared/mocap (may not exist)
const char* ShippedModelPath();   // models/poise_default.pmdl
const char* PaperModelPath();     // models/paper_baseline.pmdl
const char* GaitReferencePath();  // native/paths/gait_reference.json

}  // namespace poise::test_paths

// The names the tests use.
#define POISE_FIXTURES_DIR (::poise::test_paths::FixturesDir())
#define POISE_SHARED_MOCAP (::poise::test_paths::SharedMocapDir())
#define POISE_SHIPPED_MODEL (::poise::test_paths::ShippedModelPath())
#define POISE_PAPER_MODEL (::poise::test_paths::PaperModelPath())
#define POISE_GAIT_REFERENCE (::poise::test_paths::GaitReferencePath())
