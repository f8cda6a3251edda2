#!/usr/bin/env bash
# The main job: build sotbench (Release), generate the default dataset (the `mini` preset, 10 scenes
# with official val scene names), build the protocol's tracklets on it, generate its virtual cues
# (totals and points per annotation, raw and with cues), the paper's Fig. 1 (stats) and the depth
# associations' quality (cue-quality), run the classical trackers' experiment (configs/experiments/classical.json)
# and evaluate every run found under results/runs/ (tracker
# predictions), printing the tables.
# Environment: DATA_DIR (default data/), PRESET (default mini), SEED (default 0), BUILD_DIR (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
preset=${PRESET:-mini}
seed=${SEED:-0}
data=${DATA_DIR:-data}/synth-${preset}-seed${seed}
version=v1.0-synth-${preset}
out=results/${preset}
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

echo "== build =="
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build "$build" --target sotbench -j"$(nproc)"
sotbench=$build/src/app/sotbench

echo "== generate the ${preset} dataset (seed ${seed}) into ${data} =="
if [ -f "$data/generation_report.json" ] && [ -d "$data/$version" ]; then
  echo "already generated (remove $data to regenerate; generation is deterministic)"
else
  rm -rf "$data"
  "$sotbench" generate --preset "$preset" --seed "$seed" --out "$data"
fi
mkdir -p "$out"
cp "$data/generation_report.json" "$out/generation_report.json.tmp" && mv "$out/generation_report.json.tmp" "$out/generation_report.json"

echo "== protocol fingerprint (split val) =="
"$sotbench" tracklets --dataroot "$data" --version "$version" --split val --json "$out/fingerprint.json"

echo "== virtual cues (MVCP; the simulated segmentor's mask files; default cue configuration) =="
"$sotbench" cues --dataroot "$data" --version "$version" --split val --masks files --json "$out/cues.json"

echo "== points per annotation, raw and with cues (the paper's Fig. 1): $out/fig1.png, $out/stats.json =="
"$sotbench" stats --dataroot "$data" --version "$version" --split val --cues default --masks files --png "$out/fig1.png" --json "$out/stats.json"

echo "== depth associations: cues on their own object's box ($out/associations.json) =="
"$sotbench" cue-quality --dataroot "$data" --version "$version" --split val --masks files oracle --json "$out/associations.json"

echo "== experiment: kalman, p2p-style, m2track-style, cues off and on (configs/experiments/classical.json) =="
# A fresh run folder each time (the run is deterministic; --resume would continue a killed one); its
# report files are copied to $out/classical/ (committed for the mini preset).
rm -rf "$out/classical-run"
"$sotbench" run --config configs/experiments/classical.json --dataroot "$data" --version "$version" --out "$out/classical-run"
mkdir -p "$out/classical"
for f in report.md results.csv results.json tables.tex success_Mean.png success_Car.png precision_Pedestrian.png; do
  cp "$out/classical-run/report/$f" "$out/classical/$f"
done
sed -n '/^## Success/,/^## By/p' "$out/classical/report.md" | sed '$d'

echo "== other tracker predictions =="
shopt -s nullglob
runs=(results/runs/"$preset"/*.jsonl results/runs/"$preset"/*.csv)
if [ ${#runs[@]} -eq 0 ]; then
  echo "no other tracker predictions under results/runs/$preset/;"
  echo "evaluate any tracker's predictions with: $sotbench eval --dataroot $data --version $version --predictions FILE --out DIR"
else
  args=()
  for r in "${runs[@]}"; do args+=(--predictions "$r"); done
  "$sotbench" eval --dataroot "$data" --version "$version" "${args[@]}" --out "$out/eval" --reference paper
  cat "$out/eval/report.md"
fi
