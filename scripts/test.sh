#!/usr/bin/env bash
# Builds and runs the whole rcnav test suite: the Release build (tuned for this machine)
# and the sanitizer build (ASan + UBSan), so memory errors fail the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
# In CI, rcnav's own sources must compile without warnings (the known GCC 12 false positives
# are silenced in cmake/rcnavOptions.cmake). Release only: the sanitizer build is not held to it.
werror_release=OFF
if [[ "${CI:-}" == "true" ]]; then werror_release=ON; fi
for preset in release asan; do
  echo "== rcnav tests: $preset"
  werror=OFF
  if [[ "$preset" == "release" ]]; then werror=$werror_release; fi
  cmake --preset "$preset" -DRCNAV_WERROR="$werror" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done
