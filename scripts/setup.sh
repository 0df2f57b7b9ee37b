#!/usr/bin/env bash
# Everything bestpick needs on a fresh Debian 12 machine: the Debian packages, a virtual environment in .venv and
# the package itself (pip builds the C++ core). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
source scripts/ccache.sh
PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
# The bindings compile against the build tools' pybind11 (scripts/build-tools.sh), as the wheel's build does: the
# wheel then reuses this build whole.
tools=$(bash scripts/build-tools.sh)
.venv/bin/python -m pip install -q -C cmake.define.pybind11_DIR="$("$tools/bin/python" -m pybind11 --cmakedir)" \
  ".[test,plot,sim,cluster]"
echo "setup: bestpick $(.venv/bin/python -c 'import bestpick; print(bestpick.__version__)') installed in .venv"
