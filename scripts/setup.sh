#!/usr/bin/env bash
# Builds and installs bestpick on a Debian 12 machine: the Debian packages of the build, a virtual environment in
# .venv and the package itself with the given extras (pip builds the C++ core). Idempotent.
#   bash scripts/setup.sh                          the package and the plot extra (what scripts/demo.sh needs)
#   bash scripts/setup.sh test,plot,sim,cluster    with the extras the tests need (scripts/test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

extras=${1:-plot}
[[ "$extras" =~ ^[a-z,]+$ ]] || { echo "setup: error: extras must be a comma-separated list, got '$extras'" >&2; exit 2; }
bash scripts/install-deps.sh build
source scripts/ccache.sh
PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
# The bindings compile against the pinned pybind11 of scripts/build-tools.sh, as the wheel's build does: the two
# builds then share their objects through ccache.
pybind11=$(bash scripts/build-tools.sh pybind11)
.venv/bin/python -m pip install -q -C cmake.define.pybind11_DIR="$("$pybind11/bin/python" -m pybind11 --cmakedir)" \
  ".[$extras]"
echo "setup: bestpick $(.venv/bin/python -c 'import bestpick; print(bestpick.__version__)') installed in .venv" \
  "(extras: $extras)"
