#!/usr/bin/env bash
# Installs the Debian 12 packages of the named groups (as root, or through sudo; a no-op when all are there):
#   build  what building and running bestpick needs (the default; scripts/setup.sh and demo.sh)
#   test   what the C++ tests add (GoogleTest; scripts/test.sh, test-sanitizers.sh)
#   fuzz   clang's libFuzzer and sanitizer runtimes and its OpenMP (scripts/test-fuzz.sh)
#   root   debootstrap, for the wheel's clean-room test and the cold demo's timing (scripts/clean-root.sh)
#   docs   Doxygen, for the C++ API reference (scripts/docs.sh)
#   bash scripts/install-deps.sh build test
set -euo pipefail

groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(build)
packages=()
for group in "${groups[@]}"; do
  case $group in
    build)
      packages+=(build-essential cmake ninja-build pkg-config git ccache
        libeigen3-dev libfcl-dev libccd-dev libassimp-dev libopencv-dev libcgal-dev libgmp-dev libmpfr-dev
        libboost-dev libqhull-dev nlohmann-json3-dev libpng-dev
        python3 python3-dev python3-venv python3-pip) ;;
    test) packages+=(libgtest-dev) ;;
    fuzz) packages+=(clang-14 libclang-rt-14-dev libomp-14-dev llvm-14) ;;
    root) packages+=(debootstrap) ;;
    docs) packages+=(doxygen) ;;
    *)
      echo "install-deps: error: unknown group '$group' (build, test, fuzz, root or docs)" >&2
      exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: the Debian packages of ${groups[*]} are present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
