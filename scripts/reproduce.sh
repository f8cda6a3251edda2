#!/usr/bin/env bash
# The main command: reproduce the paper's experiments on the embedded dataset (or a real nuScenes).
#
#   bash scripts/reproduce.sh [--preset mini|val] [--dataroot D --version V] [--masks SRC]
#                             [--threads N] [--only NAME...] [--out DIR] [--resume] [--slurm N]
#
# Steps: build sotbench (Release, build/, ccache if present) when needed; generate the preset's
# dataset when absent (mini: data/synth-mini-seed0, val: data/synth-val-seed0); when an experiment
# names learned-tracker weights that results/weights/ lacks, generate the `train` preset
# (data/train, seed 1) and run those trainings (configs/train/NAME.json; about 1 h 40 min for all four, one after another);
# the protocol fingerprint (and the caches' entries of other builds removed); every experiment config configs/experiments/paper/*.json in name order
# (`sotbench run --paper`, shared cue and track caches, run folders under runs/<preset>/; with
# --slurm N `sotbench slurm --shards N --wait`, the merged run being runs/<preset>/<name>, the shards in <name>.slurm/), each
# report copied to results/<preset>/<name>/; the paper's Fig. 1 (`sotbench stats`:
# results/<preset>/fig1.{png,json,md}); the paper's Fig. 3 from Table I's run (`sotbench
# render-tracklets`: results/<preset>/table1-tracklets.png); the depth associations' quality (`sotbench cue-quality`,
# generated data only); then every experiment's main table (with the paper's rows) on stdout, and
# the paper's claims checked against the reports (scripts/claims.py -> results/<preset>/claims.md).
#
# Environment: BUILD_DIR (default build), DATA_DIR (default data), RUNS_DIR (default runs: the run
# folders and the cue cache), PAPER_CONFIGS (default configs/experiments/paper: the folder whose
# *.json are run).
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
usage: bash scripts/reproduce.sh [--preset mini|val] [--dataroot D --version V] [--masks SRC]
                                 [--threads N] [--only NAME...] [--out DIR] [--resume]
                                 [--slurm N]

Reproduces the paper's tables: builds sotbench if needed, generates the dataset if absent, trains
the learned trackers whose weights results/weights/ lacks (about 1 h 40 min for all four), runs every
experiment config configs/experiments/paper/*.json and prints each main table beside the paper's.

  --preset mini|val     the embedded dataset (default mini: data/synth-mini-seed0, about 10 min
                        on 2 cores; val: data/synth-val-seed0, 150 scenes, about 30 min)
  --dataroot D          a nuScenes dataroot instead of a preset (with --version)
  --version V           its version folder (e.g. v1.0-trainval)
  --masks SRC           coco:FILE or png:DIR (a segmentor's masks), files, files@WxH or oracle:
                        the mask source of every cue variant that reads mask files; needed on
                        real nuScenes, which has no mask files (Table V's 800x450 run then
                        reads SRC resized to 800x450)
  --threads N           threads of every step (0 = all cores; results do not depend on it)
  --only NAME...        run only these experiments (configs/experiments/paper/NAME.json)
  --out DIR             where the reports go (default results/<preset>, or results/nuscenes
                        with --dataroot)
  --resume              continue the run folders of a killed reproduction (same build and
                        configs); without it every experiment runs afresh
  --slurm N             run each experiment on Slurm (`sotbench slurm --shards N --wait`: an
                        array job of N shards, then a merge job, waited for; sbatch from PATH,
                        a file system the nodes share); the reports are made from the merged
                        run folder, the same as without it; not with --resume
  -h, --help            this text

Outputs: results/<preset>/<name>/{report.md,tables.tex,results.csv,drift.csv,results.json,tracklets.csv.gz,*.png} per
experiment, results/<preset>/fig1.{png,json,md}, table1-tracklets.png (with table1),
fingerprint.json, generation_report.{json,md} (the difficulty floors and the fidelity table), associations.json, claims.md (scripts/claims.py); run folders (predictions) under runs/<preset>/.
EOF
}

fail() {  # one clear line, exit 2 (as sotbench's usage errors)
  echo "reproduce.sh: error: $*" >&2
  exit 2
}

# ---- options (all checked before anything is built or run) ----
preset="" dataroot="" version="" masks="" masks_given=0 threads=0 out="" resume_runs=0 slurm=0 slurm_given=0
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --resume) resume_runs=1; shift ;;
    --preset|--dataroot|--version|--masks|--threads|--out|--slurm)
      if [ $# -lt 2 ] || [ -z "$2" ]; then fail "$1 needs a value"; fi
      case "$1" in
        --preset) preset=$2 ;;
        --dataroot) dataroot=$2 ;;
        --version) version=$2 ;;
        --masks) masks=$2; masks_given=1 ;;
        --threads) threads=$2 ;;
        --out) out=$2 ;;
        --slurm) slurm=$2; slurm_given=1 ;;
      esac
      shift 2 ;;
    --only)
      shift
      if [ $# -eq 0 ] || [ "${1#--}" != "$1" ]; then fail "--only needs at least one experiment name"; fi
      while [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; do only+=("${1%.json}"); shift; done ;;
    *) fail "unknown option '${1:0:80}' (see --help)" ;;
  esac
done

if [ -n "$dataroot" ] || [ -n "$version" ]; then
  [ -z "$preset" ] || fail "--preset and --dataroot exclude each other"
  [ -n "$dataroot" ] || fail "--version needs --dataroot"
  [ -n "$version" ] || fail "--dataroot needs --version (e.g. v1.0-trainval)"
  [ -d "$dataroot" ] || fail "--dataroot '$dataroot': no such folder"
  [ -d "$dataroot/$version" ] || fail "--version '$version': no folder $dataroot/$version"
  # Real nuScenes has no mask files (generated datasets have masks/): the cues need --masks.
  if [ $masks_given -eq 0 ] && [ ! -d "$dataroot/masks" ]; then
    fail "$dataroot has no mask files (masks/): give --masks coco:FILE or png:DIR (a segmentor's masks), or --masks oracle"
  fi
  label=nuscenes
  generated=0
else
  preset=${preset:-mini}
  case "$preset" in
    mini|val) ;;
    *) fail "--preset '${preset:0:80}': expected mini or val" ;;
  esac
  dataroot=${DATA_DIR:-data}/synth-${preset}-seed0
  version=v1.0-synth-${preset}
  label=$preset
  generated=1
fi
if [ $masks_given -eq 1 ]; then
  case "$masks" in
    files|files@?*|oracle) ;;
    coco:?*) [ -f "${masks#coco:}" ] || fail "--masks $masks: no such file" ;;
    png:?*) [ -d "${masks#png:}" ] || fail "--masks $masks: no such folder" ;;
    *) fail "--masks '${masks:0:80}': expected coco:FILE, png:DIR, files, files@WxH or oracle" ;;
  esac
fi
if ! [[ "$threads" =~ ^[0-9]{1,4}$ ]] || [ "$threads" -gt 1024 ]; then fail "--threads '${threads:0:80}': expected 0..1024"; fi
if ! [[ "$slurm" =~ ^[0-9]{1,6}$ ]] || [ "$slurm" -gt 100000 ]; then fail "--slurm '${slurm:0:80}': expected a shard count 1..100000"; fi
if [ "$slurm" -eq 0 ] && [ $slurm_given -eq 1 ]; then fail "--slurm '$slurm': expected a shard count 1..100000"; fi
if [ "$slurm" -gt 0 ] && [ $resume_runs -eq 1 ]; then
  fail "--slurm and --resume exclude each other (a Slurm task resumes its own shard when requeued; a new submission starts afresh)"
fi
if [ "$slurm" -gt 0 ] && ! command -v sbatch >/dev/null 2>&1; then fail "--slurm: no sbatch in PATH (Slurm's client commands)"; fi
out=${out:-results/$label}
if [ -e "$out" ] && [ ! -d "$out" ]; then fail "--out '${out:0:80}': not a folder"; fi
runs=${RUNS_DIR:-runs}/$label
configs_dir=${PAPER_CONFIGS:-configs/experiments/paper}

shopt -s nullglob
all_configs=("$configs_dir"/*.json)
shopt -u nullglob
[ ${#all_configs[@]} -gt 0 ] || fail "no experiment configs in $configs_dir/"
configs=()
if [ ${#only[@]} -eq 0 ]; then
  configs=("${all_configs[@]}")
else
  for name in "${only[@]}"; do
    [ -f "$configs_dir/$name.json" ] || fail "--only $name: no $configs_dir/$name.json (have: $(basename -a "${all_configs[@]}" | sed 's/\.json$//' | tr '\n' ' '))"
    configs+=("$configs_dir/$name.json")
  done
fi
command -v python3 >/dev/null 2>&1 || fail "python3 is needed (scripts/setup.sh installs it)"

# ---- helpers ----
build=${BUILD_DIR:-build}
sotbench=$build/src/cli/sotbench
start=$SECONDS
hms() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }

# Copies a file atomically (a reader never sees half of it).
install_file() {
  cp "$1" "$2.tmp.$$"
  mv "$2.tmp.$$" "$2"
}

# The main table of a report: its first section after the fingerprint and the notes.
main_table() {
  awk '/^## / { if (done) exit; if ($0 != "## Protocol fingerprint" && $0 != "## Notes") { show = 1; done = 1 } else show = 0 }
       show' "$1"
}

# ---- build (first: the plan below is the program's) ----
echo "build: $build (sotbench)"
launcher=()
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
fi
cmake --build "$build" --target sotbench -j"$(nproc)"

# ---- the plan: the configs read by the runner's own reader (a bad config stops here, named) ----
plan_out=$("$sotbench" plan --config "${configs[@]}" --lines missing_files) || fail "a config of the reproduction is not valid (above)"
mapfile -t weights_needed <<< "$plan_out"
trainings=()
for w in "${weights_needed[@]}"; do
  [ -n "$w" ] || continue
  name=$(basename "$(dirname "$w")")
  if [ "$w" != "results/weights/$name/weights.pt" ] || [ ! -f "configs/train/$name.json" ]; then
    fail "an experiment names the weights $w, which do not exist, and no configs/train/<name>.json makes them"
  fi
  trainings+=("$name")
done
steps=(dataset)
if [ ${#trainings[@]} -gt 0 ]; then
  steps+=("training data")
  for t in "${trainings[@]}"; do steps+=("train $t"); done
fi
steps+=(fingerprint)
for c in "${configs[@]}"; do steps+=("$(basename "$c" .json)"); done
steps+=("Fig. 1 (stats)")
# Fig. 3: the baseline without and with cues on a few tracklets of Table I's run.
fig3=0
for c in "${configs[@]}"; do
  if [ "$(basename "$c")" = table1.json ]; then fig3=1; fi
done
if [ $fig3 -eq 1 ]; then steps+=("Fig. 3 (render-tracklets)"); fi
# The cue quality needs mask files that name their annotation: generated data, its own masks.
quality=0
# (Checked before the dataset step: a preset generated below has them too.)
if { [ $generated -eq 1 ] || [ -d "$dataroot/masks" ]; } && { [ $masks_given -eq 0 ] || [ "$masks" = files ]; }; then
  quality=1
  steps+=("cue quality")
fi
total=${#steps[@]}
step=0
done_work=0 done_seconds=0 left_work=0
begin_step() {
  step=$((step + 1))
  local eta=""
  if [ "$done_work" -gt 0 ] && [ "$left_work" -gt 0 ] && [ "$done_seconds" -gt 0 ]; then
    eta=", ETA of the experiments $(hms $((left_work * done_seconds / done_work)))"
  fi
  echo "step $step/$total: ${steps[$((step - 1))]} (elapsed $(hms $((SECONDS - start)))$eta)"
}

echo "reproduce: $label ($dataroot, $version), ${#configs[@]} experiment(s), reports into $out/, run folders in $runs/"

# ---- dataset ----
begin_step
if [ $generated -eq 1 ]; then
  # Table V reads the 800x450 segmentor run (masks@800x450/), which datasets generated by
  # earlier builds lack: those are generated again (deterministic: their other files come out the same).
  if [ -f "$dataroot/generation_report.json" ] && [ -d "$dataroot/$version" ] && [ -d "$dataroot/masks@800x450" ]; then
    echo "$dataroot: already generated (generation is deterministic; remove it to regenerate)"
  else
    if [ -d "$dataroot/$version" ]; then echo "$dataroot: has no masks@800x450/ (the 800x450 segmentor run of Table V): generating it again"; fi
    rm -rf "$dataroot"
    images=()
    if [ "$preset" = val ]; then
      echo "generating the val preset without JPEGs (150 scenes: about 6 min on 2 cores)"
      images=(--no-images)
    fi
    "$sotbench" generate --preset "$preset" --seed 0 "${images[@]}" --threads "$threads" --out "$dataroot"
  fi
else
  echo "$dataroot/$version: a nuScenes dataroot (not generated)"
fi

# ---- trainings (only the missing weights) ----
if [ ${#trainings[@]} -gt 0 ]; then
  begin_step
  echo "missing weights: ${trainings[*]}; training them (one after another, one torch thread each: about 25 min each)"
  train_data=$("$sotbench" plan --train "configs/train/${trainings[0]}.json" --lines dataroot) || fail "configs/train/${trainings[0]}.json is not valid (above)"
  if [ -f "$train_data/generation_report.json" ]; then
    echo "$train_data: already generated"
  else
    rm -rf "$train_data"
    "$sotbench" generate --preset train --seed 1 --threads "$threads" --out "$train_data"
  fi
  for t in "${trainings[@]}"; do
    begin_step
    train_out=$("$sotbench" plan --train "configs/train/$t.json" --lines out) || fail "configs/train/$t.json is not valid (above)"
    if [ ! -f "$train_out/weights.pt" ]; then
      resume=()
      if [ -f "$train_out/checkpoint.pt" ]; then resume=(--resume); fi
      mkdir -p "$train_out"
      "$sotbench" train --config "configs/train/$t.json" "${resume[@]}" 2>&1 | tee "$train_out/train.log.partial"
      mv "$train_out/train.log.partial" "$train_out/train.log"
    fi
    mkdir -p "results/weights/$t"
    # loss.csv gzipped (a line per step of floating-point numbers: 0.45 MB of 1.17 for p2p-lite); weights.pt last: its presence means complete.
    if [ -f "$train_out/loss.csv" ]; then
      gzip -9 -n -c "$train_out/loss.csv" > "results/weights/$t/loss.csv.gz.tmp.$$"
      mv "results/weights/$t/loss.csv.gz.tmp.$$" "results/weights/$t/loss.csv.gz"
      rm -f "results/weights/$t/loss.csv"
    fi
    for f in loss.png config.json train.log weights.pt; do
      if [ -f "$train_out/$f" ]; then install_file "$train_out/$f" "results/weights/$t/$f"; fi
    done
  done
fi

# ---- fingerprint ----
begin_step
mkdir -p "$out" "$runs"
# The caches' entries of another build are never read again (the program's identity is in every
# key) and nothing else evicts them: removed first, so a rebuilt program does not fill the disk.
for cache in "$runs/cue-cache" "$runs/track-cache"; do
  if [ -d "$cache" ]; then "$sotbench" cache --prune "$cache"; fi
done
for report in generation_report.json generation_report.md; do
  if [ -f "$dataroot/$report" ]; then install_file "$dataroot/$report" "$out/$report"; fi
done
"$sotbench" tracklets --dataroot "$dataroot" --version "$version" --split val --threads "$threads" --json "$out/fingerprint.json"
work_out=$("$sotbench" plan --config "${configs[@]}" --dataroot "$dataroot" --version "$version" --threads "$threads" --frames --lines work) ||
  fail "cannot plan the experiments on $dataroot"
mapfile -t work <<< "$work_out"
[ ${#work[@]} -eq ${#configs[@]} ] || fail "sotbench plan gave ${#work[@]} work counts for ${#configs[@]} configs"
for w in "${work[@]}"; do left_work=$((left_work + w)); done

# ---- experiments ----
run_args=(--dataroot "$dataroot" --version "$version" --threads "$threads" --cue-cache "$runs/cue-cache" --track-cache "$runs/track-cache" --paper)
if [ $masks_given -eq 1 ]; then run_args+=(--masks "$masks"); fi
for i in "${!configs[@]}"; do
  config=${configs[$i]}
  name=$(basename "$config" .json)
  begin_step
  t0=$SECONDS
  folder=$runs/$name
  # A fresh run folder each time (a finished one may come from an older build); --resume continues
  # a killed run (same final bytes as an uninterrupted one).
  resume=()
  if [ $resume_runs -eq 1 ] && [ -f "$folder/run.json" ]; then
    resume=(--resume)
  else
    rm -rf "$folder"
  fi
  if [ "$slurm" -gt 0 ]; then
    # N shards as an array job, then the merge job, waited for (sotbench slurm --wait exits 2 when
    # the merge fails: a failed task leaves its shard unfinished, which the merge names). The shards
    # and the jobs' logs go to <name>.slurm/; the merged run is the run folder itself, so its
    # reports name the same predictions file as a run without Slurm.
    rm -rf "$folder.slurm"
    if ! "$sotbench" slurm --config "$config" --out "$folder.slurm" --merged "$folder" --shards "$slurm" --wait "${run_args[@]}" \
      > "$runs/$name.log" 2>&1; then
      cat "$runs/$name.log"
      fail "step $step/$total: $name failed on Slurm (log: $runs/$name.log; the jobs' logs: $folder.slurm/slurm/)"
    fi
    tail -n 1 "$runs/$name.log"
  else
    if ! "$sotbench" run --config "$config" --out "$folder" "${resume[@]}" "${run_args[@]}" > "$runs/$name.log"; then
      cat "$runs/$name.log"
      fail "step $step/$total: $name failed (log: $runs/$name.log)"
    fi
    grep '^run: ' "$runs/$name.log" || true
  fi
  staging=$out/$name.partial-$$
  rm -rf "$staging"
  mkdir -p "$staging"
  for f in "$folder"/report/report.md "$folder"/report/tables.tex "$folder"/report/results.csv "$folder"/report/drift.csv "$folder"/report/results.json "$folder"/report/*.png; do
    if [ -f "$f" ]; then cp "$f" "$staging/"; fi
  done
  # The per-tracklet scores (scripts/claims.py's standard errors), gzipped: grouped by tracklet, they
  # compress to a ninth.
  gzip -9 -n -c "$folder/report/tracklets.csv" > "$staging/tracklets.csv.gz"
  rm -rf "${out:?}/$name"
  mv "$staging" "$out/$name"
  done_work=$((done_work + work[i]))
  left_work=$((left_work - work[i]))
  done_seconds=$((done_seconds + SECONDS - t0))
done

# ---- Fig. 1 ----
begin_step
fig_masks=files
if [ $masks_given -eq 1 ]; then fig_masks=$masks; fi
staging=$out/fig1.partial-$$
rm -rf "$staging"
mkdir -p "$staging"
"$sotbench" stats --dataroot "$dataroot" --version "$version" --split val --cues default --masks "$fig_masks" --threads "$threads" \
  --png "$staging/fig1.png" --json "$staging/fig1.json" > "$staging/stats.out"
grep -v '^wrote ' "$staging/stats.out" > "$staging/fig1.md" || true
rm "$staging/stats.out"
for f in png json md; do mv "$staging/fig1.$f" "$out/fig1.$f"; done
rmdir "$staging"
cat "$out/fig1.md"

# ---- Fig. 3 ----
if [ $fig3 -eq 1 ]; then
  begin_step
  table1_run=$runs/table1
  "$sotbench" render-tracklets --run "$table1_run" --runs p2p-lite/cues-off p2p-lite-cues/cues-on --pick 3 \
    --threads "$threads" --out "$out/table1-tracklets.png"
fi

# ---- depth associations (the masks name their annotation only in generated mask files) ----
if [ $quality -eq 1 ]; then
  begin_step
  "$sotbench" cue-quality --dataroot "$dataroot" --version "$version" --split val --masks files oracle --threads "$threads" \
    --json "$out/associations.json"
fi

# ---- the tables ----
echo
echo "== the main tables (ours beside the paper's; every table in $out/<name>/report.md) =="
for config in "${configs[@]}"; do
  name=$(basename "$config" .json)
  echo
  echo "### $name ($out/$name/report.md)"
  main_table "$out/$name/report.md"
done
echo
echo "== the paper's claims on this data ($out/claims.md, python3 scripts/claims.py $out) =="
python3 scripts/claims.py "$out" > "$out/claims.md.partial-$$"
mv "$out/claims.md.partial-$$" "$out/claims.md"
cat "$out/claims.md"
echo "reproduce: done in $(hms $((SECONDS - start)))"
