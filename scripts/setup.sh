#!/usr/bin/env bash
# Installs rcnav's build dependencies from Debian 12 packages. Idempotent: installs only
# what is missing. Run as root (or with sudo available).
#   bash scripts/setup.sh            build dependencies (and the Python module's: python3-dev,
#                                    pybind11-dev, python3-numpy, python3-pytest)
#   bash scripts/setup.sh --compare  also MDP, scikit-learn and SciPy, for the
#                                    side-by-side check bench/compare/compare_mdp.py
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsuitesparse-dev libtbb-dev libode-dev libopenblas-dev
  libbenchmark-dev catch2 libtomlplusplus-dev libcli11-dev libfmt-dev
  libspectra-dev nlohmann-json3-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
)
case "${1:-}" in
  "") ;;
  --compare) packages+=(python3-scipy python3-mdp python3-sklearn) ;;
  *) echo "setup: unknown option '$1' (use --compare or nothing)" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
