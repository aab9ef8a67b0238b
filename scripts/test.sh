#!/usr/bin/env bash
# Runs every test: C++ unit tests, the real-data tests (they skip, saying so,
# when ../shared/mocap is absent), the headless Blender tests, a bounded
# libFuzzer run and the format check, all through CTest.
#
#   scripts/test.sh               (after scripts/install.sh)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2
