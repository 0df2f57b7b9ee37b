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
.venv/bin/python -m pip install -q ".[test,plot,sim,cluster]"
echo "setup: bestpick $(.venv/bin/python -c 'import bestpick; print(bestpick.__version__)') installed in .venv"
