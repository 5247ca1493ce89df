#!/usr/bin/env bash
# The main job: builds rcnav (Release) and runs `rcnav reproduce` (quick protocol by default).
# Extra arguments go to rcnav reproduce, e.g. scripts/reproduce.sh --full --out results/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target rcnav
exec build/release/experiments/rcnav reproduce "$@"
