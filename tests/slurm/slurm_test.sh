#!/usr/bin/env bash
# `sotbench slurm` against a real Slurm: a one-machine cluster (tests/slurm/cluster.sh: munged,
# slurmctld, slurmd in a scratch folder, stopped at the end whatever happens), then
#   1. a config (kalman, cues off and on) submitted as 3 shards with --wait: the merged folder is
#      byte for byte one unsharded `sotbench run` of it (predictions.jsonl, failures.json, run.json,
#      every part);
#   2. a slow config (the external tracker, whose client sleeps before each tracklet) submitted as
#      2 shards; task 0 requeued (scontrol requeue) once it runs and has written a part but not all;
#      it restarts (Restarts=1), resumes (its log says how many tracklets were finished earlier)
#      and the merge is byte for byte the unsharded run;
#   3. a config whose replayed predictions lack tracklet 1 (shard 1/2), strict: task 1 fails, the
#      merge job fails, its log names the shard, and no merged folder exists;
#   4. a bad config refused before anything is submitted (exit 2, no new job, no folder).
#
#   bash tests/slurm/slurm_test.sh SOTBENCH_BINARY TINY_DATAROOT SOURCE_ROOT
#
# Exit 77 (ctest: skipped) with a message when not root or when Slurm or MUNGE is not installed
# (Debian slurm-wlm and munge; scripts/setup.sh installs them).
set -euo pipefail
sotbench=$1 dataroot=$2 source_root=$3
version=v1.0-synth-tiny

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: the Slurm test starts slurmctld, slurmd and munged as root (SlurmUser=root); run it as root (CI does)"
  exit 77
fi
for program in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  if ! command -v "$program" >/dev/null 2>&1; then
    echo "SKIPPED: $program not found: install Debian's slurm-wlm and munge (scripts/setup.sh)"
    exit 77
  fi
done
[ -f "$dataroot/$version/scene.json" ] || { echo "FAIL: no tiny dataset at $dataroot (ctest fixture tiny_dataset)"; exit 1; }

start=$SECONDS
scratch=$(mktemp -d /tmp/sotbench-slurm-test.XXXXXX)
# shellcheck source=tests/slurm/cluster.sh
source "$source_root/tests/slurm/cluster.sh"
finish() {
  cluster_stop
  rm -rf "$scratch"
}
trap finish EXIT

fail() {
  echo "FAIL: $*"
  echo "--- slurmctld log (last lines)"
  tail -n 15 "$scratch/cluster/log/slurmctld.log" 2>/dev/null || true
  exit 1
}

# A job's field from scontrol (finished jobs stay listed: MinJobAge=600).
job_field() {  # JOB FIELD
  scontrol show job -o "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -1
}

# Waits until the job has ended (every task of an array); fails after $2 seconds.
wait_job() {  # JOB SECONDS
  local deadline=$((SECONDS + $2))
  while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
    [ $SECONDS -lt $deadline ] || fail "job $1 has not ended after $2 s"
    sleep 0.5
  done
}

# Byte identity of a merged run folder and an unsharded one: the files merge promises.
same_run() {  # MERGED REFERENCE WHAT
  local f
  for f in predictions.jsonl failures.json run.json; do
    cmp "$1/$f" "$2/$f" || fail "$3: $f differs from the unsharded run's"
  done
  diff -r "$1/parts" "$2/parts" >/dev/null || fail "$3: the parts differ from the unsharded run's"
  [ -s "$1/predictions.jsonl" ] || fail "$3: no predictions"
  echo "ok: $3: predictions.jsonl, failures.json, run.json and $(find "$1/parts" -type f | wc -l) parts byte for byte the unsharded run's"
}

# Submission ids from `sotbench slurm`'s line "array job A (N tasks), merge job M; ...".
array_of() { sed -n 's/^array job \([0-9]*\) ([0-9]* tasks\{0,1\}), merge job \([0-9]*\).*/\1/p' "$1"; }
merge_of() { sed -n 's/^array job \([0-9]*\) ([0-9]* tasks\{0,1\}), merge job \([0-9]*\).*/\2/p' "$1"; }

cluster_start "$scratch/cluster" || fail "the cluster did not start"
echo "ok: cluster up (node $(hostname -s) idle) in $((SECONDS - start)) s"

# A folder name that needs quoting in the scripts and in #SBATCH lines.
work="$scratch/it's a run"
mkdir -p "$work"
config() {  # FILE TRACKERS-JSON [EXTRA-JSON-MEMBERS]
  printf '{"dataset": {"dataroot": "%s", "version": "%s"}, "split": "all", "trackers": %s%s}\n' "$dataroot" "$version" "$2" "${3:-}" > "$1"
}

# ---- 1. three shards, merged = the unsharded run ----
config "$work/a.json" '[{"name": "kalman"}]' ', "variants": [{"cues": false}, {"cues": true}]'
"$sotbench" run --config "$work/a.json" --out "$work/ref-a" --threads 2 > "$work/ref-a.log" 2>&1 || { cat "$work/ref-a.log"; fail "the unsharded run"; }
t0=$SECONDS
"$sotbench" slurm --config "$work/a.json" --shards 3 --out "$work/a" --threads 1 --time 00:10:00 --mem 500M --wait > "$work/a.log" 2>&1 ||
  { cat "$work/a.log"; cat "$work/a/slurm/"*.out 2>/dev/null; fail "sotbench slurm --wait (1)"; }
echo "ok: 3 shards submitted, run and merged in $((SECONDS - t0)) s: $(tail -n 1 "$work/a.log")"
grep -q '^#SBATCH --array=0-2$' "$work/a/slurm/array.sh" || fail "array.sh has no --array=0-2"
grep -q '^#SBATCH --time=00:10:00$' "$work/a/slurm/array.sh" || fail "array.sh has no --time"
[ "$(job_field "$(merge_of "$work/a.log")" JobState)" = COMPLETED ] || fail "the merge job is not COMPLETED"
same_run "$work/a/merged" "$work/ref-a" "3 shards"

# ---- 2. a requeued task resumes; the merge is still the unsharded run ----
# The client sleeps 0.5 s before each tracklet: with one thread a shard takes about tracklets/2 x
# 0.5 s, long enough to see task 0 running with some but not all of its parts written.
client=("sh" "-c" "sleep 0.5; exec python3 $source_root/scripts/external_client_stdlib.py")
config "$work/b.json" "[{\"name\": \"external\", \"params\": {\"command\": [\"${client[0]}\", \"${client[1]}\", \"${client[2]}\"]}}]"
"$sotbench" run --config "$work/b.json" --out "$work/ref-b" --threads 2 > "$work/ref-b.log" 2>&1 || { cat "$work/ref-b.log"; fail "the unsharded slow run"; }
tracklets=$(find "$work/ref-b/parts" -type f | wc -l)
shard0=$(((tracklets + 1) / 2))
t0=$SECONDS
"$sotbench" slurm --config "$work/b.json" --shards 2 --out "$work/b" --threads 1 > "$work/b.log" 2>&1 || { cat "$work/b.log"; fail "sotbench slurm (2)"; }
array=$(array_of "$work/b.log") merge=$(merge_of "$work/b.log")
if [ -z "$array" ] || [ -z "$merge" ]; then cat "$work/b.log"; fail "no job ids in the output of sotbench slurm"; fi
[ "$(job_field "$merge" Dependency)" != "(null)" ] || fail "the merge job has no dependency"
job_field "$merge" Dependency | grep -q "afterany:${array}" || fail "the merge job's dependency is $(job_field "$merge" Dependency), not afterany:$array"
deadline=$((SECONDS + 60))
done_parts=0
while :; do
  state=$(squeue -h -j "${array}_0" -o %T 2>/dev/null || true)
  done_parts=0
  if [ -d "$work/b/shard-0/parts" ]; then done_parts=$(find "$work/b/shard-0/parts" -name '*.jsonl' | wc -l); fi
  [ "$state" = RUNNING ] && [ "$done_parts" -ge 1 ] && break
  [ "$done_parts" -lt "$shard0" ] || fail "task 0 wrote all its $shard0 parts before it could be requeued: the client is not slow enough"
  [ $SECONDS -lt $deadline ] || fail "task ${array}_0 is not running with a part written after 60 s (state '$state')"
  sleep 0.2
done
scontrol requeue "${array}_0" || fail "scontrol requeue ${array}_0"
echo "ok: task ${array}_0 requeued while running, with $done_parts of its $shard0 parts written"
wait_job "$merge" 150
echo "ok: the requeued array and its merge ended $((SECONDS - t0)) s after the submission"
[ "$(job_field "${array}_0" Restarts)" = 1 ] || fail "task ${array}_0 was not restarted (Restarts=$(job_field "${array}_0" Restarts))"
[ "$(job_field "${array}_0" JobState)" = COMPLETED ] || fail "task ${array}_0 is $(job_field "${array}_0" JobState) after its requeue"
grep -Eq '^run: [0-9]+ tracklets \([1-9][0-9]* finished earlier\)' "$work/b/slurm/run-${array}_0.out" ||
  { cat "$work/b/slurm/run-${array}_0.out"; fail "task 0's second start did not resume finished tracklets"; }
echo "ok: task 0 restarted once and resumed: $(grep -Eo '^run: [0-9]+ tracklets \([0-9]+ finished earlier\)' "$work/b/slurm/run-${array}_0.out" | tail -1)"
[ "$(job_field "$merge" JobState)" = COMPLETED ] || fail "the merge job after the requeue is $(job_field "$merge" JobState)"
same_run "$work/b/merged" "$work/ref-b" "2 shards, task 0 requeued"

# ---- 3. a failing task: the merge job fails, names the shard, leaves no merged folder ----
# replay plays run A's kalman/cues-off predictions back; tracklet 1 (shard 1/2) is taken out, so
# the strict run of shard 1 stops at it (exit 2) and the shard misses its part.
token=$(head -n 1 "$work/ref-a/parts/000001.jsonl" | python3 -c 'import json, sys; print(json.load(sys.stdin)["tracklet"])')
grep -v "\"$token\"" "$work/ref-a/predictions.jsonl" > "$work/without-1.jsonl"
[ "$(wc -l < "$work/without-1.jsonl")" -lt "$(wc -l < "$work/ref-a/predictions.jsonl")" ] || fail "tracklet 1's records not removed"
config "$work/c.json" "[{\"name\": \"replay\", \"params\": {\"predictions\": \"$work/without-1.jsonl\", \"tracker\": \"kalman\", \"variant\": \"cues-off\"}}]" \
  ', "on_error": "fail"'
t0=$SECONDS
code=0
"$sotbench" slurm --config "$work/c.json" --shards 2 --out "$work/c" --threads 1 --wait > "$work/c.log" 2>&1 || code=$?
[ $code -eq 2 ] || { cat "$work/c.log"; fail "sotbench slurm --wait exits $code though task 1 fails (expected 2)"; }
echo "ok: sotbench slurm --wait exits 2 after $((SECONDS - t0)) s: $(tail -n 1 "$work/c.log")"
array=$(sed -n 's/^array job \([0-9]*\) .*/\1/p' "$work/c.log" | head -1)
merge=$(sed -n 's/.*the merge job \([0-9]*\) failed.*/\1/p' "$work/c.log")
if [ -z "$array" ] || [ -z "$merge" ]; then cat "$work/c.log"; fail "no job ids in the output of the failed submission"; fi
[ "$(job_field "${array}_1" JobState)" = FAILED ] || fail "task ${array}_1 is $(job_field "${array}_1" JobState), not FAILED"
[ "$(job_field "${array}_0" JobState)" = COMPLETED ] || fail "task ${array}_0 is $(job_field "${array}_0" JobState), not COMPLETED"
[ "$(job_field "$merge" JobState)" = FAILED ] || fail "the merge job $merge is $(job_field "$merge" JobState), not FAILED"
[ "$(job_field "$merge" ExitCode)" = 2:0 ] || fail "the merge job's exit code is $(job_field "$merge" ExitCode), not 2"
grep -q 'shard 1/2 has no sound part for tracklet 1' "$work/c/slurm/merge-$merge.out" ||
  { cat "$work/c/slurm/merge-$merge.out"; fail "the merge log does not name shard 1/2"; }
[ ! -e "$work/c/merged" ] || fail "a failed merge left $work/c/merged"
compgen -G "$work/c/merged.partial-*" >/dev/null && fail "a failed merge left a staging folder"
echo "ok: task 1 FAILED, merge job FAILED (exit 2), its log: $(grep -o 'shard 1/2 has no sound part for tracklet 1' "$work/c/slurm/merge-$merge.out"), no merged folder"

# ---- 4. a bad config is refused before anything is submitted ----
jobs_before=$(scontrol show job -o | grep -c '^JobId=')
config "$work/d.json" '[{"name": "kalmann"}]'
set +e
"$sotbench" slurm --config "$work/d.json" --shards 2 --out "$work/d" > "$work/d.log" 2>&1
code=$?
set -e
[ $code -eq 2 ] || { cat "$work/d.log"; fail "a bad config exits $code, not 2"; }
grep -q "d.json: trackers\[0\].name: unknown tracker \"kalmann\"" "$work/d.log" || { cat "$work/d.log"; fail "the bad config's message"; }
[ "$(wc -l < "$work/d.log")" -eq 1 ] || { cat "$work/d.log"; fail "the bad config's error is not one line"; }
[ ! -e "$work/d" ] || fail "a refused submission left $work/d"
[ "$(scontrol show job -o | grep -c '^JobId=')" -eq "$jobs_before" ] || fail "a refused submission made a job"
[ -z "$(squeue -h -o %i)" ] || fail "jobs are queued after the refused submission: $(squeue -h -o %i | tr '\n' ' ')"
echo "ok: a bad config: exit 2, $(cat "$work/d.log"); no job, no folder"

echo "PASS: the Slurm test in $((SECONDS - start)) s"
