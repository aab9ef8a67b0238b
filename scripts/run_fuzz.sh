#!/usr/bin/env bash
# Builds the BVH fuzzer with clang in build-fuzz/ and runs it for a bounded
# time. Exits non-zero when libFuzzer finds a crash, a sanitizer report, a
# leak or a hang; the input is saved in build-fuzz/fuzz-artifacts/.
#
#   scripts/run_fuzz.sh [SECONDS]     (default 60)
#
# A crashing input must become a regression test in
# native/tests/bvh_reader_test.cpp. Replay one with:
#   build-fuzz/bin/bvh_fuzz build-fuzz/fuzz-artifacts/crash-...
set -euo pipefail

seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [[ "$seconds" -eq 0 ]]; then
  echo "usage: $0 [SECONDS]  (a positive whole number of seconds, got '$seconds')" >&2
  exit 2
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"

cmake -S "$root" -B "$build" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPOISE_WITH_FUZZ=ON \
  -DPOISE_WITH_TORCH=OFF \
  -DPOISE_WITH_PYTHON=OFF \
  -DPOISE_WITH_TESTS=OFF
cmake --build "$build" --target bvh_fuzz -j2

# New inputs go to a scratch corpus; the committed seeds stay as they are.
work="$build/fuzz-corpus"
artifacts="$build/fuzz-artifacts"
mkdir -p "$work" "$artifacts"

set +e
"$build/bin/bvh_fuzz" \
  -max_total_time="$seconds" \
  -timeout=10 \
  -rss_limit_mb=2048 \
  -max_len=8192 \
  -print_final_stats=1 \
  -dict="$root/native/fuzz/bvh.dict" \
  -artifact_prefix="$artifacts/" \
  "$work" "$root/native/fuzz/corpus"
status=$?
set -e

if [[ $status -ne 0 ]]; then
  echo "run_fuzz.sh: the fuzzer failed (exit $status); inputs in $artifacts:" >&2
  ls -1 "$artifacts" >&2 || true
  exit "$status"
fi
echo "run_fuzz.sh: no crash in ${seconds}s"
