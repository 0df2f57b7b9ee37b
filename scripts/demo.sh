#!/usr/bin/env bash
# Set up (scripts/setup.sh) and run the demo on the data bestpick ships.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/bestpick demo
