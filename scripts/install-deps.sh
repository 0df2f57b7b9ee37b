#!/usr/bin/env bash
# Installs the Debian 12 packages bestpick builds with (run as root; a no-op when all are there).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev libopencv-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libqhull-dev nlohmann-json3-dev libgtest-dev pybind11-dev libpng-dev
  python3 python3-dev python3-venv python3-pip
  # The fuzz targets (scripts/test-fuzz.sh): clang's libFuzzer and sanitizer runtimes, its OpenMP.
  clang-14 libclang-rt-14-dev libomp-14-dev llvm-14
  # The wheel's clean-room test (scripts/test-wheel.sh): a minimal Debian 12 root made with debootstrap.
  debootstrap
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all Debian packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
