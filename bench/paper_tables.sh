#!/usr/bin/env bash
# The paper-style comparison in one run (issue 5): generates the fixed benchmark sets with the
# synthetic engine, trains the forests, runs LCHF (without and with iterations, and each
# modality) and the LINEMOD and PPF baselines on the same frames, and writes the evaluation
# (Markdown/CSV/JSON tables, PR curves, F1 bars) to docs/results/<set>/.
# Usage: bench/paper_tables.sh [BUILD_DIR] [WORK_DIR]      (make results)
set -euo pipefail
build=${1:-build/release}
work=${2:-build/bench-sets}
here=$(cd "$(dirname "$0")/.." && pwd)
lchf="$build/bin/lchf"
out="$here/docs/results"
mkdir -p "$work" "$out"

run_set() {  # name, synth args..., then -- objects
  local name=$1; shift
  local synth=() objects=()
  while [ "$1" != "--" ]; do synth+=("$1"); shift; done; shift
  objects=("$@")
  local set="$work/$name"
  [ -f "$set/models/models_info.json" ] || "$lchf" synth --out "$set" "${synth[@]}" >/dev/null
  local forests_rgbd=() forests_rgb=() forests_depth=()
  # Forests are cached by the format they were trained for (v3: background and colour priors).
  for obj in "${objects[@]}"; do
    for features in rgbd rgb depth; do
      local f="$work/${name}_obj${obj}_${features}.v3.lchf"
      [ -f "$f" ] || "$lchf" train --dataset "$set" --obj-id "$obj" --features "$features" --out "$f" >/dev/null
    done
    forests_rgbd+=(--forest "$work/${name}_obj${obj}_rgbd.v3.lchf")
    forests_rgb+=(--forest "$work/${name}_obj${obj}_rgb.v3.lchf")
    forests_depth+=(--forest "$work/${name}_obj${obj}_depth.v3.lchf")
  done
  local r="$work/$name-results"
  mkdir -p "$r"
  # The paper's detector alone: one rotation mode per peak, no rendering, every leaf starting
  # at p_fg = 1 (no background or colour priors), Eq. 9 undamped.
  "$lchf" detect --dataset "$set" "${forests_rgbd[@]}" --iterations 10 --verify 0 --no-background-prior --update-rate 1 --out "$r/lchf-paper.csv" >/dev/null
  # The default detector: with the rendering verification and the pose search.
  "$lchf" detect --dataset "$set" "${forests_rgbd[@]}" --iterations 0 --out "$r/lchf-no-iterations.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${forests_rgbd[@]}" --iterations 10 --out "$r/lchf.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${forests_rgb[@]}" --iterations 10 --out "$r/lchf-rgb.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${forests_depth[@]}" --iterations 10 --out "$r/lchf-depth.csv" >/dev/null
  # Beyond the paper: the in-plane search (templates turned in 8 steps of 45 degrees; 20 peaks,
  # as a peak's copies in neighbouring turns share them), without and with iterations, and
  # with every iteration verified.
  local in_plane=("${forests_rgbd[@]}" --in-plane-search 8 --hypotheses 20)
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 0 --out "$r/lchf-in-plane-no-iterations.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 10 --out "$r/lchf-in-plane.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 10 --verify-iterations --out "$r/lchf-in-plane-verified.csv" >/dev/null
  # What the turns about the axis (cups) and the quarter turns (cartons) do: the in-plane row
  # without them.
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 0 --axis-turns 0 --no-quarter-turns --out "$r/lchf-in-plane-no-turns-no-iterations.csv" >/dev/null
  # What explaining away does (instances side by side in the pile): the in-plane row without it.
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 0 --explain-away 0 --out "$r/lchf-in-plane-no-explaining-away-no-iterations.csv" >/dev/null
  # What the leaves' background and colour priors do: the in-plane rows without them.
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 0 --no-background-prior --out "$r/lchf-in-plane-no-priors-no-iterations.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${in_plane[@]}" --iterations 10 --no-background-prior --out "$r/lchf-in-plane-no-priors.csv" >/dev/null
  "$lchf" baseline --method linemod --dataset "$set" --obj-id "${objects[@]}" --out "$r/linemod.csv" >/dev/null
  "$lchf" baseline --method ppf --dataset "$set" --obj-id "${objects[@]}" --out "$r/ppf.csv" >/dev/null
  echo "== $name"
  local all=("$r/lchf.csv" "$r/lchf-no-iterations.csv" "$r/lchf-paper.csv" "$r/lchf-rgb.csv" "$r/lchf-depth.csv"
             "$r/lchf-in-plane.csv" "$r/lchf-in-plane-no-iterations.csv" "$r/lchf-in-plane-verified.csv"
             "$r/lchf-in-plane-no-turns-no-iterations.csv" "$r/lchf-in-plane-no-explaining-away-no-iterations.csv"
             "$r/lchf-in-plane-no-priors.csv" "$r/lchf-in-plane-no-priors-no-iterations.csv"
             "$r/linemod.csv" "$r/ppf.csv")
  "$lchf" eval --dataset "$set" --all-images --out "$out/$name" --results "${all[@]}"
  # The same results under BOP's Visible Surface Discrepancy (correct below 0.3).
  "$lchf" eval --dataset "$set" --all-images --metric vsd --out "$out/$name/vsd" --results "${all[@]}" >/dev/null
}

sets=${SETS:-"bin-picking household"}  # SETS=bin-picking runs one
# Bin picking: coffee cups and juice cartons piled in a bin, heavy occlusion.
[[ " $sets " == *" bin-picking "* ]] && run_set bin-picking --container bin --objects 1 2 --instances 5 --scenes 2 --frames 5 --seed 99 -- 1 2
# Household: several objects on a table with clutter.
[[ " $sets " == *" household "* ]] && run_set household --objects 3 4 5 6 --instances 1 --distractors 5 --scenes 2 --frames 5 --seed 5 -- 3 4 5 6
echo "tables and charts written to docs/results/"
exit 0
