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
# Prints how long a phase took: wall seconds and the CPU seconds of the processes it ran
# (children's user + system time, from bash's `times`), so that CI's budget can be tracked.
# (`times` runs in this shell, not in a command substitution, which would report its own.)
times_file=$(mktemp)
trap 'rm -f "$times_file"' EXIT
phase() {
  local name=$1; shift
  local wall0=$SECONDS cpu0 cpu1
  times > "$times_file"; cpu0=$(tail -1 "$times_file")
  "$@"
  times > "$times_file"; cpu1=$(tail -1 "$times_file")
  echo "== $name: $((SECONDS - wall0)) s wall, $(echo "$cpu0 $cpu1" | awk '{ for (i = 1; i <= 4; i++) { split($i, t, /[ms]/); v[i] = t[1] * 60 + t[2] } printf "%.0f", v[3] + v[4] - v[1] - v[2] }') s CPU"
}
for preset in release asan; do
  echo "== rcnav tests: $preset"
  werror=OFF
  if [[ "$preset" == "release" ]]; then werror=$werror_release; fi
  cmake --preset "$preset" -DRCNAV_WERROR="$werror" >/dev/null
  phase "$preset build" cmake --build --preset "$preset" -j "$jobs"
  phase "$preset tests" ctest --preset "$preset" -j "$jobs"
done
