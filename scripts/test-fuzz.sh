#!/usr/bin/env bash
# Builds the fuzz targets (tests/fuzz: libFuzzer, ASan, UBSan) into build/fuzz, replays the saved regressions
# (tests/fuzz/regressions/<target>/), then fuzzes every target for FUZZ_SECONDS (default 30), two at a time.
# The whole-pipeline target `generate` links the release library of scripts/test.sh (build/release, built here
# when missing) and takes its seeds and regressions from tests/fuzz/make_generate_corpus.py (the venv's bestpick).
# Fails on any crash, leak, timeout (an input that runs > 10 s, or a target's own -timeout), more than 2 GB, or a
# sanitizer report; the inputs
# that caused them are left in build/fuzz/artifacts/<target>/. The checked-in seed corpus is not modified: each run
# starts from a scratch copy.
#   FUZZ_SECONDS=600 FUZZ_TARGETS="mesh_ply mesh_stl" bash scripts/test-fuzz.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build fuzz
source scripts/ccache.sh

seconds=${FUZZ_SECONDS:-30}
parallel=${FUZZ_PARALLEL:-2}
jobs=${FUZZ_BUILD_JOBS:-$(nproc)}
fuzz_dir=tests/fuzz
build=build/fuzz
start=$(date +%s)

# The release library the whole-pipeline target links (a no-op after scripts/test.sh), and its inputs.
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DBESTPICK_BUILD_TESTS=ON -DBESTPICK_BUILD_BENCH=ON \
  >/dev/null
cmake --build build/release -j "$jobs" --target bestpick
[ -x .venv/bin/python ] || bash scripts/setup.sh
generated=$build/generated
rm -rf "$generated"
.venv/bin/python "$fuzz_dir/make_generate_corpus.py" "$generated"
cmake -S "$fuzz_dir" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
  -DBESTPICK_LIBRARY="$PWD/build/release/src/libbestpick.so" >/dev/null
cmake --build "$build" -j "$jobs"
built=$(date +%s)
echo "test-fuzz: build took $((built - start)) s"

# Targets: name, extension, max_len, dictionary (targets.txt); FUZZ_TARGETS picks some of them.
mapfile -t lines < <(grep -E '^[a-z]' "$fuzz_dir/targets.txt")
selected=()
for line in "${lines[@]}"; do
  read -r name _ _ _ extra <<<"$line"
  if [ -z "${FUZZ_TARGETS:-}" ] || [[ " $FUZZ_TARGETS " == *" $name "* ]]; then selected+=("$line"); fi
done

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}
# The targets save their inputs here (one folder per process); removed when the script ends.
scratch=$(mktemp -d "${TMPDIR:-/tmp}/bestpick-fuzz.XXXXXX")
[ -d /dev/shm ] && [ -w /dev/shm ] && { rmdir "$scratch"; scratch=$(mktemp -d /dev/shm/bestpick-fuzz.XXXXXX); }
trap 'rm -rf "$scratch"' EXIT
export BESTPICK_FUZZ_SCRATCH=$scratch
logs=$build/logs
rm -rf "$logs" "$build/artifacts" "$build/corpus-run"
mkdir -p "$logs"

# 1. Every input that once broke a loader is replayed first (one run each, same limits).
failed=0
for line in "${selected[@]}"; do
  read -r name _ _ _ extra <<<"$line"
  inputs=()
  regressions=$fuzz_dir/regressions/$name
  [ "$name" = generate ] && regressions=$generated/regressions
  if [ -d "$regressions" ]; then
    mapfile -t inputs < <(find "$regressions" -type f ! -name '*.md' ! -name '.gitkeep' | sort)
  fi
  [ ${#inputs[@]} -eq 0 ] && continue
  # shellcheck disable=SC2086  # $extra: the target's own libFuzzer flags (targets.txt), one word each
  if "$build/fuzz_$name" -timeout=10 -rss_limit_mb=2048 $extra "${inputs[@]}" >"$logs/$name.regressions.log" 2>&1; then
    echo "test-fuzz: $name: ${#inputs[@]} regression inputs pass"
  else
    echo "test-fuzz: $name: a regression input fails, see $logs/$name.regressions.log"
    tail -n 30 "$logs/$name.regressions.log"
    failed=1
  fi
done

# 2. Fuzz each target for $seconds from a scratch copy of its seeds.
fuzz_one() {
  local name=$1 max_len=$2 dict=$3 extra=$4
  local corpus=$build/corpus-run/$name artifacts=$build/artifacts/$name/
  mkdir -p "$corpus" "$artifacts"
  local seeds=$fuzz_dir/corpus/$name dictionary=()
  [ "$name" = generate ] && seeds=$generated/corpus
  [ "$dict" != "-" ] && dictionary=(-dict="$fuzz_dir/dict/$dict")
  cp -r "$seeds/." "$corpus/"
  # timeout(1) as a backstop: libFuzzer stops itself after max_total_time, unless a loader hangs in a way it
  # cannot interrupt (generous: the whole-pipeline target first runs all its seeds, a minute or two).
  timeout --signal=KILL $((seconds + 600)) "$build/fuzz_$name" "$corpus" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -detect_leaks=1 -max_len="$max_len" \
    "${dictionary[@]}" -artifact_prefix="$artifacts" -print_final_stats=1 $extra >"$logs/$name.log" 2>&1
}

pids=()
names=()
report() {  # waits for the oldest run and prints its result
  local pid=${pids[0]} name=${names[0]} rc=0
  wait "$pid" || rc=$?
  pids=("${pids[@]:1}")
  names=("${names[@]:1}")
  local runs rate
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$logs/$name.log" | grep -oE '[0-9]+$' || echo "?")
  rate=$(grep -oE 'stat::average_exec_per_sec: *[0-9]+' "$logs/$name.log" | grep -oE '[0-9]+$' || echo "?")
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$build/artifacts/$name")" ] ||
    grep -qE '^(==[0-9]+==ERROR|SUMMARY: (Address|Undefined|Leak)Sanitizer)|runtime error:|contract violated' \
      "$logs/$name.log"; then
    echo "test-fuzz: $name FAILED (exit $rc, $runs runs); input in $build/artifacts/$name/, log $logs/$name.log:"
    grep -E 'ERROR|SUMMARY|runtime error|contract violated|#[0-9] 0x' "$logs/$name.log" | head -n 25
    failed=1
  else
    echo "test-fuzz: $name: $runs runs in ${seconds} s ($rate/s), no failure"
  fi
}
for line in "${selected[@]}"; do
  read -r name _ max_len dict extra <<<"$line"
  fuzz_one "$name" "$max_len" "$dict" "$extra" &
  pids+=($!)
  names+=("$name")
  [ ${#pids[@]} -ge "$parallel" ] && report
done
while [ ${#pids[@]} -gt 0 ]; do report; done

echo "test-fuzz: $(( $(date +%s) - start )) s in all (build $((built - start)) s)"
exit "$failed"
