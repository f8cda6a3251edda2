#!/usr/bin/env bash
# Whole-run benchmarks and the Google Benchmark programs -> results/benchmarks.md.
#
#   bash scripts/bench.sh [--preset val|mini] [--dataroot D] [--skip-slow] [--out FILE]
#
# Runs every Google Benchmark program (build/tests/bench_*, short --benchmark_min_time) and the
# whole runs under /usr/bin/time -v (wall, CPU, peak RSS): the table reader on the trainval-meta
# preset (beside the nuScenes devkit's load of the same tables when it is installed), `sotbench
# cues` over the preset, training throughput (and the shipped trainings' logs), and the full
# `sotbench run` + evaluation of configs/experiments/val-m2track-cues.json on the preset against
# the targets (<= 2 min, <= 4 GB). Writes FILE (default results/benchmarks.md) atomically
# with the machine it ran on. --skip-slow leaves out the trainval-meta steps (generating those
# tables takes about 13 min) and the trainval scale of bench_tables.
# Environment: BUILD_DIR (default build), DATA_DIR (default data), MIN_TIME (default 0.1 s per
# benchmark).
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
usage: bash scripts/bench.sh [--preset val|mini] [--dataroot D] [--skip-slow] [--out FILE]

Runs the Google Benchmark programs and the whole-run measurements (wall, CPU, peak RSS) and writes
FILE (default results/benchmarks.md) with the machine and, per number, the command that made it.

  --preset val|mini   dataset of the whole runs (default val: data/synth-val-seed0, generated
                      without JPEGs if absent, about 6 min; mini: data/synth-mini-seed0)
  --dataroot D        the preset's dataset elsewhere (generated with sotbench generate --preset P
                      --seed 0; generated there if absent)
  --skip-slow         leave out the trainval-meta reader (its tables take ~13 min to generate)
                      and bench_tables' trainval scale
  --out FILE          the Markdown file to write (default results/benchmarks.md)
  -h, --help          this text
EOF
}
fail() {
  echo "bench.sh: error: $*" >&2
  exit 2
}

preset=val skip_slow=0 out=results/benchmarks.md dataroot=""
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --skip-slow) skip_slow=1; shift ;;
    --preset|--out|--dataroot)
      if [ $# -lt 2 ] || [ -z "$2" ]; then fail "$1 needs a value"; fi
      case "$1" in
        --preset) preset=$2 ;;
        --out) out=$2 ;;
        --dataroot) dataroot=$2 ;;
      esac
      shift 2 ;;
    *) fail "unknown option '${1:0:80}' (see --help)" ;;
  esac
done
case "$preset" in
  val|mini) ;;
  *) fail "--preset '${preset:0:80}': expected val or mini" ;;
esac
if [ -d "$out" ]; then fail "--out '${out:0:80}': is a folder"; fi
if [ -e "$dataroot" ] && [ ! -d "$dataroot" ]; then fail "--dataroot '${dataroot:0:80}': not a folder"; fi
[ -x /usr/bin/time ] || fail "/usr/bin/time is needed (Debian package time)"
command -v python3 >/dev/null 2>&1 || fail "python3 is needed (scripts/setup.sh installs it)"
min_time=${MIN_TIME:-0.1}

build=${BUILD_DIR:-build}
data=${DATA_DIR:-data}
sotbench=$build/src/cli/sotbench
dataroot=${dataroot:-$data/synth-$preset-seed0}
version=v1.0-synth-$preset
meta=$data/synth-trainval-meta-seed0
work=$(mktemp -d "${TMPDIR:-/tmp}/sotbench-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
md=$work/benchmarks.md
start=$SECONDS

echo "== build (Release) =="
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
fi
mapfile -t benches < <(ninja -C "$build" -t targets all 2>/dev/null | sed -n 's/^\(bench_[a-z0-9_]*\): .*/\1/p' | sort -u)
[ ${#benches[@]} -gt 0 ] || fail "no bench_* targets in $build (configured with -DSOTBENCH_BENCHMARKS=OFF?)"
cmake --build "$build" -j"$(nproc)" --target sotbench "${benches[@]}"

echo "== datasets =="
if [ -f "$dataroot/generation_report.json" ] && [ -d "$dataroot/$version" ]; then
  echo "$dataroot: already generated"
else
  if [ -n "$(ls -A "$dataroot" 2>/dev/null)" ]; then
    fail "$dataroot holds no complete $preset dataset (no generation_report.json or $version/): remove it to generate it there"
  fi
  images=()
  if [ "$preset" = val ]; then images=(--no-images); echo "generating the val preset (about 6 min on 2 cores)"; fi
  "$sotbench" generate --preset "$preset" --seed 0 "${images[@]}" --out "$dataroot" >/dev/null
fi

# ---- the report, section by section ----
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=""
if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then dirty=" (with uncommitted changes)"; fi
{
  echo "# Benchmarks"
  echo
  echo "Written by \`bash scripts/bench.sh --preset $preset$([ $skip_slow -eq 1 ] && echo ' --skip-slow')\` on $(date -u '+%Y-%m-%d %H:%M UTC')."
  echo "Whole runs are measured with \`/usr/bin/time -v\` (wall clock, user + system CPU, maximum resident set size);"
  echo "the Google Benchmark programs with \`--benchmark_min_time=$min_time\`. Other work sharing the machine shows in the wall times"
  echo "(load average at the start: $(cut -d' ' -f1-3 /proc/loadavg))."
  echo
  echo "## Machine"
  echo
  echo "| what | value |"
  echo "| --- | --- |"
  echo "| CPU | $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1) |"
  echo "| cores | $(nproc) |"
  echo "| RAM | $(awk '/^MemTotal/ { printf "%.1f GB", $2 / 1048576 }' /proc/meminfo) |"
  echo "| OS | $(sed -n 's/^PRETTY_NAME=//p' /etc/os-release | tr -d '"'), kernel $(uname -r) |"
  echo "| compiler | $(c++ --version | head -n 1) |"
  echo "| build | $build, $(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt") |"
  echo "| git commit | $commit$dirty |"
  echo "| date | $(date -u '+%Y-%m-%d %H:%M:%S UTC') |"
} > "$md"

# Reads a /usr/bin/time -v file: prints "WALL_S CPU_S RSS_KB" (CPU = user + system).
time_fields() {
  python3 - "$1" <<'EOF'
import sys
t = {}
for line in open(sys.argv[1]):
    k, _, v = line.strip().rpartition(": ")
    t[k] = v
wall = t["Elapsed (wall clock) time (h:mm:ss or m:ss)"].split(":")
secs = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
cpu = float(t["User time (seconds)"]) + float(t["System time (seconds)"])
print(f"{secs:.1f} {cpu:.1f} {int(t['Maximum resident set size (kbytes)'])}")
EOF
}

# Runs a command under /usr/bin/time -v and appends a table row: what | command | wall | CPU | RSS.
# $1: what; $2: the command as shown; the rest: the command. Its output goes to $work/<n>.log.
rows=$work/rows
n=0
timed() {
  local what=$1 shown=$2 secs cpu rss_kb
  shift 2
  n=$((n + 1))
  echo "-- $what: $shown"
  if ! /usr/bin/time -v -o "$work/$n.time" "$@" > "$work/$n.log" 2>&1; then
    tail -n 20 "$work/$n.log"
    fail "'$shown' failed (see above)"
  fi
  read -r secs cpu rss_kb < <(time_fields "$work/$n.time")
  # shellcheck disable=SC2016  # the backquotes are Markdown
  printf '| %s | `%s` | %s s | %s s | %s MB |\n' "$what" "$shown" "$secs" "$cpu" \
    "$(LC_ALL=C awk -v k="$rss_kb" 'BEGIN { printf "%.0f", k / 1024 }')" >> "$rows"
  tail -n 1 "$rows"
}
table_head() {
  {
    echo
    echo "## $1"
    echo
    if [ -n "${2:-}" ]; then echo "$2"; echo; fi
    echo "| what | command | wall | CPU | peak RSS |"
    echo "| --- | --- | ---: | ---: | ---: |"
  } >> "$md"
  : > "$rows"
}
table_end() { cat "$rows" >> "$md"; }

# ---- whole run: the reader on trainval-meta ----
table_head "Reading the trainval-sized tables (trainval-meta preset)" \
  "The generated tables at the real v1.0-trainval record counts (datasets/synth/README.md); \`sotbench tracklets\` reads and indexes every table and builds the val tracklets."
if [ $skip_slow -eq 1 ] && [ ! -f "$meta/generation_report.json" ]; then
  echo "| reader | - | skipped (--skip-slow; the tables are not generated) | | |" >> "$rows"
else
  if [ ! -f "$meta/generation_report.json" ]; then
    rm -rf "$meta"
    timed "generate the trainval-meta tables" "sotbench generate --preset trainval-meta --out $meta" \
      "$sotbench" generate --preset trainval-meta --out "$meta"
  fi
  for r in 1 2 3; do  # three runs: the first after other work often pays for the page cache
    timed "read + index the tables, val tracklets (run $r of 3)" \
      "sotbench tracklets --dataroot $meta --version v1.0-synth-trainval-meta --split val" \
      "$sotbench" tracklets --dataroot "$meta" --version v1.0-synth-trainval-meta --split val
  done
  if python3 -c 'import nuscenes' >/dev/null 2>&1; then
    timed "the nuScenes devkit's load of the same tables" \
      "python3 -c 'from nuscenes.nuscenes import NuScenes; NuScenes(\"v1.0-synth-trainval-meta\", \"$meta\")'" \
      python3 -c 'import sys; from nuscenes.nuscenes import NuScenes; NuScenes(sys.argv[2], sys.argv[1], verbose=False)' "$meta" v1.0-synth-trainval-meta
  else
    echo "| the nuScenes devkit's load of the same tables | \`python3 -c 'import nuscenes'\` | devkit not installed | | |" >> "$rows"
  fi
fi
table_end

# ---- whole run: cues over the preset ----
table_head "Virtual cues over the $preset preset" \
  "Every keyframe of the val split, the simulated segmentor's mask files, the default cue configuration (src/cues/README.md); no cue cache."
timed "sotbench cues, $preset preset, val split" \
  "sotbench cues --dataroot $dataroot --version $version --split val --masks files --threads $(nproc) --json F" \
  "$sotbench" cues --dataroot "$dataroot" --version "$version" --split val --masks files --threads "$(nproc)" --json "$work/cues.json"
table_end

# ---- whole run: sotbench run + evaluation, one classical tracker with cues ----
table_head "Whole run: \`sotbench run\` + evaluation of the $preset preset" \
  "configs/experiments/val-m2track-cues.json: m2track-style with virtual cues (mask files, lambda 120, strategy 3, nearest), every val tracklet, then the OPE reports. The target for the val preset on this 2-core machine: <= 2 min wall and <= 4 GB peak RSS once the dataset exists."
timed "sotbench run + reports, m2track-style with cues" \
  "sotbench run --config configs/experiments/val-m2track-cues.json --dataroot $dataroot --version $version --out DIR --threads $(nproc)" \
  "$sotbench" run --config configs/experiments/val-m2track-cues.json --dataroot "$dataroot" --version "$version" --out "$work/run" --threads "$(nproc)"
table_end
read -r secs cpu rss_kb < <(time_fields "$work/$n.time")
{
  where=misses
  if LC_ALL=C awk -v s="$secs" -v k="$rss_kb" 'BEGIN { exit !(s <= 120 && k <= 4 * 1048576) }'; then where=meets; fi
  target_note=""
  if [ "$preset" != val ]; then target_note=" (measured on the mini preset: the target is for val)"; fi
  echo
  echo "Target (<= 2 min, <= 4 GB): $where it$target_note: $secs s wall, $(LC_ALL=C awk -v k="$rss_kb" 'BEGIN { printf "%.2f", k / 1048576 }') GB peak RSS."
} >> "$md"
{
  echo
  echo "The run's own summary line:"
  echo
  grep -E '^run: [0-9]+ tracklets' "$work/$n.log" | sed 's/^/    /' || true
} >> "$md"

# ---- training ----
table_head "Training the learned trackers" \
  "A short measured run of \`sotbench train\` per model (10 steps of batch 64, 256 points per frame, one torch thread, on at most 640 pairs of the $preset preset's val split; the time includes reading the keyframes), then the shipped trainings' own logs."
if "$sotbench" train --help >/dev/null 2>&1 && "$sotbench" trackers | grep -q '^p2p-lite'; then
  for model in p2p-lite m2track-lite; do
    cat > "$work/train-$model.json" <<EOF
{"model": "$model", "out": "$work/train-$model", "data": {"dataroot": "$dataroot", "version": "$version", "split": "val", "max_pairs": 640},
 "points": 256, "batch": 64, "max_steps": 10, "threads": 1, "checkpoint_every": 10}
EOF
    timed "sotbench train $model, 10 steps x 64 pairs" \
      "sotbench train --config F ($model, $preset val split, max_pairs 640, max_steps 10, threads 1)" \
      "$sotbench" train --config "$work/train-$model.json"
    echo "    $model: $(tr '\r' '\n' < "$work/$n.log" | grep '^trained ' | tail -n 1 || true)" >> "$work/train-lines"
  done
else
  echo "| sotbench train | - | not built with libtorch | | |" >> "$rows"
fi
table_end
{
  if [ -f "$work/train-lines" ]; then
    echo
    echo "The short trainings' summary lines:"
    echo
    cat "$work/train-lines"
  fi
  echo
  echo "The shipped trainings (the summary line of results/weights/NAME/train.log; configs/train/NAME.json):"
  echo
  shopt -s nullglob
  logs=(results/weights/*/train.log)
  shopt -u nullglob
  if [ ${#logs[@]} -eq 0 ]; then
    echo "    no results/weights/*/train.log yet"
  else
    for log in "${logs[@]}"; do
      summary=$(tr '\r' '\n' < "$log" | grep '^trained ' | tail -n 1 || true)
      if [ -z "$summary" ]; then summary=$(tr '\r' '\n' < "$log" | grep -v '^[[:space:]]*$' | tail -n 1 || true); fi
      echo "    $(basename "$(dirname "$log")"): $summary"
    done
  fi
} >> "$md"

# ---- the Google Benchmark programs ----
{
  echo
  echo "## Google Benchmark programs"
  echo
  echo "Each program in tests/benchmarks, run in the build folder as \`tests/NAME --benchmark_min_time=$min_time\` (environment and filter as shown); times per iteration."
  echo "The tracker programs bench_trackers and bench_m2track read the $preset preset's Car tracklets (bench_trackers at most 10,000 tracked frames), bench_learned a keyframe-sized cloud (BM_Track/MODEL/CUES: model 0 p2p-lite, 1 m2track-lite; cues 0 off, 1 on): items/s is tracker frames per second on one core."
} >> "$md"
# The programs run in the build folder: the dataset relative to it, so the shown command works from any clone.
build_dataroot=$(realpath --relative-to="$build" "$dataroot")
for bench in "${benches[@]}"; do
  env_args=() filter=() shown_env=""
  case "$bench" in
    bench_tables)  # BM_Tracklets: the tracklets command's work on the trainval-meta tables
      if [ $skip_slow -eq 1 ]; then
        filter=(--benchmark_filter=mini)
      else
        env_args=(SOTBENCH_BENCH_DATAROOT="$(realpath -m --relative-to="$build" "$meta")" SOTBENCH_BENCH_VERSION=v1.0-synth-trainval-meta)
      fi ;;
    bench_trackers)
      env_args=(SOTBENCH_BENCH_ROOT="$build_dataroot" SOTBENCH_BENCH_VERSION="$version") ;;
    bench_m2track)
      env_args=(SOTBENCH_BENCH_DATAROOT="$build_dataroot" SOTBENCH_BENCH_VERSION="$version") ;;
  esac
  if [ ${#env_args[@]} -gt 0 ]; then shown_env="${env_args[*]} "; fi
  echo "-- $bench"
  # From the build folder: programs find tests/data relative to their source file's (ccache) path.
  if ! (cd "$build" && env "${env_args[@]}" "./tests/$bench" --benchmark_min_time="$min_time" "${filter[@]}" \
      --benchmark_out="$work/$bench.json" --benchmark_out_format=json) > "$work/$bench.log" 2>&1; then
    tail -n 20 "$work/$bench.log"
    fail "$bench failed (see above)"
  fi
  python3 - "$work/$bench.json" "$bench" "cd $build && ${shown_env}tests/$bench --benchmark_min_time=$min_time ${filter[*]}" >> "$md" <<'EOF'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
print(f"\n### {sys.argv[2]}\n\n`{sys.argv[3].strip()}`\n")
print("| benchmark | wall | CPU | iterations | items/s | counters |")
print("| --- | ---: | ---: | ---: | ---: | --- |")
skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations", "real_time",
        "cpu_time", "time_unit", "items_per_second", "bytes_per_second", "family_index", "per_family_instance_index",
        "aggregate_name", "aggregate_unit", "label", "error_occurred", "error_message"}
for r in runs:
    if r.get("error_occurred"):
        print(f"| {r['name']} | error: {r.get('error_message', '')} | | | | |")
        continue
    unit = r.get("time_unit", "ns")
    items = f"{r['items_per_second']:,.0f}" if "items_per_second" in r else ""
    counters = ", ".join(f"{k} {v:,.4g}" for k, v in r.items() if k not in skip and isinstance(v, (int, float)))
    print(f"| {r['name']} | {r['real_time']:,.4g} {unit} | {r['cpu_time']:,.4g} {unit} | {r['iterations']:,} | {items} | {counters} |")
EOF
done

{
  echo
  echo "Written in $((SECONDS - start)) s."
} >> "$md"
mkdir -p "$(dirname "$out")"
cp "$md" "$out.tmp.$$"
mv "$out.tmp.$$" "$out"
echo "wrote $out ($((SECONDS - start)) s)"
