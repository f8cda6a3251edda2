#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in their own build folder, then runs each for FUZZ_SECONDS
# (default 60) from its committed seed corpus (tests/fuzz/corpus/<target>/), FUZZ_JOBS targets at a
# time (default: one per core). Fails when a target finds a crash, leak, sanitizer report or
# uncaught exception; the input that caused it is kept as <build>/crash-<target>-* and printed.
#   FUZZ_SECONDS=60 FUZZ_JOBS=2 FUZZ_BUILD_DIR=build-fuzz FUZZ_TARGETS="fuzz_tables fuzz_rle" bash scripts/fuzz.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-60}
TARGETS=${FUZZ_TARGETS:-"fuzz_tables fuzz_pcd_bin fuzz_npy_dict fuzz_mask_file fuzz_rle fuzz_records_jsonl fuzz_records_csv fuzz_coco_masks"}
LAUNCHER=()
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
if command -v ccache >/dev/null; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSOTBENCH_FUZZ=ON \
  -DSOTBENCH_BENCHMARKS=OFF "${LAUNCHER[@]}" \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j"${FUZZ_JOBS:-2}" --target $TARGETS

# fuzz_tables rewrites a table file per input: keep its scratch copy in memory when possible.
if [ -z "${TMPDIR:-}" ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One fuzzer per core at a time (FUZZ_JOBS, default nproc), each for SECONDS_EACH of its own
# process: the same fuzzing time per target as one after the other, in a fraction of the wall time.
# Each target's output goes to $BUILD_DIR/fuzz-<target>.log and is printed when it ends.
jobs=${FUZZ_JOBS:-$(nproc)}
fuzz_one() {
  local target=$1
  local corpus="tests/fuzz/corpus/${target}"
  local work="$BUILD_DIR/corpus-${target}"  # new inputs found go here, never into the committed corpus
  mkdir -p "$work"
  "$BUILD_DIR/tests/fuzz/$target" -max_total_time="$SECONDS_EACH" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$BUILD_DIR/crash-${target}-" "$work" "$corpus" > "$BUILD_DIR/fuzz-${target}.log" 2>&1
}
status=0
pids=()
names=()
finish_oldest() {  # waits for the oldest running target, prints its log and, when it failed, its reproducer
  local rc=0 target=${names[0]}
  wait "${pids[0]}" || rc=$?
  echo "== $target: ${SECONDS_EACH} s from tests/fuzz/corpus/$target =="
  cat "$BUILD_DIR/fuzz-$target.log"
  if [ $rc -ne 0 ]; then
    echo "fuzz: $target FAILED; reproducer: $(find "$BUILD_DIR" -maxdepth 1 -name "crash-$target-*" | head -1)"
    status=1
  fi
  pids=("${pids[@]:1}")
  names=("${names[@]:1}")
}
for target in $TARGETS; do
  fuzz_one "$target" &
  pids+=($!)
  names+=("$target")
  if [ ${#pids[@]} -ge "$jobs" ]; then finish_oldest; fi
done
while [ ${#pids[@]} -gt 0 ]; do finish_oldest; done
exit $status
