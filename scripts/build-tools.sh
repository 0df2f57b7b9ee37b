#!/usr/bin/env bash
# The build tools' venv, build/wheel/tools: the wheel's builder and repairer (build, auditwheel, patchelf) and the
# build backend with pybind11, all pinned. Made once and kept while its pins and interpreter are the same: the stamp
# file, written last, names them (a venv cut short has none and is made anew). Prints the venv's path.
#
# setup.sh and build-wheel.sh both compile the bindings against this venv's pybind11 (cmake.define.pybind11_DIR),
# so the two builds of build/python/<tag> run the same compile commands and the wheel compiles nothing again
# (pip's isolated build would give pybind11's headers a new temporary path every time).
set -euo pipefail
cd "$(dirname "$0")/.."

AUDITWHEEL=auditwheel==6.8.2
PATCHELF=patchelf==0.17.2.4
BUILD=build==1.6.1
SCIKIT_BUILD_CORE=scikit-build-core==1.2.1
PYBIND11=pybind11==3.1.0

PYTHON=${PYTHON:-python3}
tools=build/wheel/tools
pins="$AUDITWHEEL $PATCHELF $BUILD $SCIKIT_BUILD_CORE $PYBIND11"
stamp="$pins; $("$PYTHON" -VV | tr '\n' ' ')"  # the interpreter decides the wheel's tag (cp311 on Debian 12)
if [ ! -x "$tools/bin/python" ] || [ "$(cat "$tools/pins" 2>/dev/null)" != "$stamp" ]; then
  echo "build-tools: making the tools venv $tools ($pins)" >&2
  rm -rf "$tools"
  mkdir -p "$(dirname "$tools")"
  "$PYTHON" -m venv "$tools"
  # shellcheck disable=SC2086
  if ! "$tools/bin/python" -m pip install -q $pins >&2; then
    echo "build-tools: error: could not install $pins from PyPI into $tools" >&2
    exit 1
  fi
  echo "$stamp" > "$tools/pins"
fi
echo "$tools"
