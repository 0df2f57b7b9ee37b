#!/usr/bin/env bash
# The C++ suite under AddressSanitizer + UndefinedBehaviorSanitizer (any report fails the run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test
source scripts/ccache.sh

jobs=$(nproc)
# -g1: line tables only, enough for the reports' stack traces, and lighter than full debug info on CGAL's templates
# (this build is CI's longest step).
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DBESTPICK_SANITIZE="address;undefined" -DBESTPICK_BUILD_TESTS=ON -DBESTPICK_BUILD_BENCH=OFF
cmake --build build/asan -j "$jobs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# ZooGrasps: whole grasp sets of ten parts, a minute in a release build; DemoCycle: the filleted demo con-rod's
# whole grasp set once per test, 35-40 s each under ASan (a mesh 26 times finer than the sharp one). scripts/test.sh
# runs both; the same code paths run here on the other tests' smaller parts and scenes.
ctest --test-dir build/asan --output-on-failure -j "$jobs" -E "^(ZooGrasps|DemoCycle)\."
