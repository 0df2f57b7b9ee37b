#!/usr/bin/env bash
# Builds bestpick with what running it needs (scripts/setup.sh: the build's Debian packages, .venv, the package
# and its plot extra), then runs the demo on the data bestpick ships; its results go to ./bestpick-demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh plot
.venv/bin/bestpick demo
