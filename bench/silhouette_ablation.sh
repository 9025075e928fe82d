#!/usr/bin/env bash
# The default row of the own sets, with and without silhouette scoring (the real-data issue's
# "must not get worse by more than 0.05"). Same set and forest names as bench/paper_tables.sh.
set -euo pipefail
# Usage (from the repository root, after make build): bash bench/silhouette_ablation.sh
# Writes build/tune/<set>/{default,no-sil}.csv and prints both evaluations.
lchf=build/release/bin/lchf; work=build/bench-sets
one() {
  local name=$1; shift; local synth=(); while [ "$1" != "--" ]; do synth+=("$1"); shift; done; shift
  local set="$work/$name" forests=()
  [ -f "$set/models/models_info.json" ] || "$lchf" synth --out "$set" "${synth[@]}" >/dev/null
  for obj in "$@"; do
    local f="$work/${name}_obj${obj}_rgbd.v3.lchf"
    [ -f "$f" ] || "$lchf" train --dataset "$set" --obj-id "$obj" --features rgbd --out "$f" >/dev/null 2>&1
    forests+=(--forest "$f")
  done
  mkdir -p build/tune/$name
  "$lchf" detect --dataset "$set" "${forests[@]}" --out build/tune/$name/default.csv >/dev/null 2>&1
  "$lchf" detect --dataset "$set" "${forests[@]}" --no-silhouette-scoring --out build/tune/$name/no-sil.csv >/dev/null 2>&1
  "$lchf" eval --dataset "$set" --all-images --results build/tune/$name/default.csv build/tune/$name/no-sil.csv 2>&1
}
one bin-picking --container bin --objects 1 2 --instances 5 --scenes 2 --frames 5 --seed 99 -- 1 2
one household --objects 3 4 5 6 --instances 1 --distractors 5 --scenes 2 --frames 5 --seed 5 -- 3 4 5 6
