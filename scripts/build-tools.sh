#!/usr/bin/env bash
# The pinned Python build tools, each set in a venv of its own, made once and kept while its pins and interpreter
# stay the same (the stamp file, written last, names them; a venv cut short has none and is made anew). Prints
# the venv's path.
#   bash scripts/build-tools.sh pybind11   build/tools/pybind11: pybind11 alone (scripts/setup.sh)
#   bash scripts/build-tools.sh wheel      build/wheel/tools: the wheel's builder and repairer (build, auditwheel,
#                                          patchelf) with the build backend and pybind11 (scripts/build-wheel.sh)
#
# Every build of the bindings (setup.sh's pip build and the wheel's) compiles against the pybind11 of
# build/tools/pybind11 (cmake.define.pybind11_DIR), so they run the same compile commands and the second takes
# every object from ccache (pip's isolated build would give pybind11's headers a new temporary path every time).
set -euo pipefail
cd "$(dirname "$0")/.."

AUDITWHEEL=auditwheel==6.8.2
PATCHELF=patchelf==0.17.2.4
BUILD=build==1.6.1
SCIKIT_BUILD_CORE=scikit-build-core==1.2.1
PYBIND11=pybind11==3.1.0

case ${1:-} in
  pybind11) venv=build/tools/pybind11; pins="$PYBIND11" ;;
  wheel) venv=build/wheel/tools; pins="$AUDITWHEEL $PATCHELF $BUILD $SCIKIT_BUILD_CORE $PYBIND11" ;;
  *) echo "build-tools: error: usage: bash scripts/build-tools.sh pybind11|wheel" >&2; exit 2 ;;
esac

PYTHON=${PYTHON:-python3}
stamp="$pins; $("$PYTHON" -VV | tr '\n' ' ')"  # the interpreter decides the wheel's tag (cp311 on Debian 12)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/pins" 2>/dev/null)" != "$stamp" ]; then
  echo "build-tools: making the venv $venv ($pins)" >&2
  rm -rf "$venv"
  mkdir -p "$(dirname "$venv")"
  "$PYTHON" -m venv "$venv"
  # shellcheck disable=SC2086
  if ! "$venv/bin/python" -m pip install -q $pins >&2; then
    echo "build-tools: error: could not install $pins from PyPI into $venv" >&2
    exit 1
  fi
  echo "$stamp" > "$venv/pins"
fi
echo "$venv"
