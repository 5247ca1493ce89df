#!/usr/bin/env bash
# Builds and runs the whole rcnav test suite: the Release build (tuned for this machine)
# and the sanitizer build (ASan + UBSan), so memory errors fail the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
for preset in release asan; do
  echo "== rcnav tests: $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done
