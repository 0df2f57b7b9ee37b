#!/usr/bin/env bash
# Sets up what the tests need (scripts/setup.sh with the test, plot, sim and cluster extras; GoogleTest), then
# builds and runs every test: the C++ suite and the consumer-project test (CTest), and the Python suite (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test
bash scripts/setup.sh test,plot,sim,cluster
source scripts/ccache.sh

jobs=$(nproc)
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DBESTPICK_BUILD_TESTS=ON -DBESTPICK_BUILD_BENCH=ON
cmake --build build/release -j "$jobs"
ctest --test-dir build/release --output-on-failure -j "$jobs"

# One process per core, each taking whole test files (--dist loadfile: a file's module fixtures are made once).
# Much of the suite waits on subprocesses and Python, so two processes on two cores finish well before one.
.venv/bin/python -m pytest -q --durations=15 -n "$jobs" --dist loadfile tests/python
