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
  "$lchf" detect --dataset "$set" "${forests_rgbd[@]}" --preset paper --out "$r/lchf-paper.csv" >/dev/null
  # With the rendering verification and the pose search, without the in-plane search (the
  # default before the real-like measurements; pinned so the rows stay what they were).
  local single=(--in-plane-search 1 --hypotheses 10)
  "$lchf" detect --dataset "$set" "${forests_rgbd[@]}" "${single[@]}" --iterations 0 --out "$r/lchf-no-iterations.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${forests_rgbd[@]}" "${single[@]}" --iterations 10 --out "$r/lchf.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${forests_rgb[@]}" "${single[@]}" --iterations 10 --out "$r/lchf-rgb.csv" >/dev/null
  "$lchf" detect --dataset "$set" "${forests_depth[@]}" "${single[@]}" --iterations 10 --out "$r/lchf-depth.csv" >/dev/null
  # Beyond the paper: the in-plane search (templates turned in 8 steps of 45 degrees; 20 peaks,
  # as a peak's copies in neighbouring turns share them), without and with iterations, and
  # with every iteration verified. Without iterations it is the default (the accurate preset).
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

# The real-like sets (the real-data issue): the LINEMOD meshes through our generator on real
# RGB-D frames, lying at any rotation: the evaluation frames of ../shared/data/real_rgbd as
# backgrounds (scene 900 images 4-5, Asus Xtion; scene 901, RealSense), never its training
# frames. Every preset, LINEMOD and PPF; then every forest on the real clutter frames (no
# LINEMOD object there: every valid detection is a false positive) and on the real LINEMOD cat
# frame. Skipped when ../shared/data/real_rgbd is absent.
real="$here/../shared/data/real_rgbd"
run_real_like() {  # name, synth args..., then -- objects
  local name=$1; shift
  local synth=() objects=()
  while [ "$1" != "--" ]; do synth+=("$1"); shift; done; shift
  objects=("$@")
  local set="$work/$name"
  [ -f "$set/models/models_info.json" ] || "$lchf" synth --out "$set" --models "$real/models" --any-rotation \
      --backgrounds "$real" --background-images 900:4 900:5 901:0 "${synth[@]}" >/dev/null
  local forests=()
  for obj in "${objects[@]}"; do forests+=(--forest "$(real_forest "$obj")"); done
  local r="$work/$name-results"
  mkdir -p "$r"
  for preset in paper fast accurate; do
    "$lchf" detect --dataset "$set" "${forests[@]}" --preset "$preset" --out "$r/lchf-$preset.csv" >/dev/null
  done
  "$lchf" baseline --method linemod --dataset "$set" --obj-id "${objects[@]}" --out "$r/linemod.csv" >/dev/null
  "$lchf" baseline --method ppf --dataset "$set" --obj-id "${objects[@]}" --out "$r/ppf.csv" >/dev/null
  echo "== $name"
  local all=("$r/lchf-accurate.csv" "$r/lchf-fast.csv" "$r/lchf-paper.csv" "$r/linemod.csv" "$r/ppf.csv")
  "$lchf" eval --dataset "$set" --all-images --out "$out/$name" --results "${all[@]}"
  "$lchf" eval --dataset "$set" --all-images --metric vsd --out "$out/$name/vsd" --results "${all[@]}" >/dev/null
}

# One forest per LINEMOD object, trained as a user would (`lchf train`, the defaults) from the
# mesh in the real dataset's models/ with its camera (LINEMOD's Kinect).
real_forest() {
  local f="$work/real-like_obj$1.v3.lchf"
  [ -f "$f" ] || "$lchf" train --dataset "$real" --obj-id "$1" --out "$f" >/dev/null
  echo "$f"
}

# False positives on the real clutter frames and the cat frame, by the default preset.
real_frames() {
  local r="$work/real-frames-results" forests=()
  mkdir -p "$r" "$out/real-frames"
  for obj in 1 5 6 8 9 10 11 12; do forests+=(--forest "$(real_forest "$obj")"); done
  "$lchf" detect --dataset "$real" "${forests[@]}" --scenes 900 --image-ids 4 5 --out "$r/clutter-900.csv" >/dev/null
  "$lchf" detect --dataset "$real" "${forests[@]}" --scenes 901 --out "$r/clutter-901.csv" >/dev/null
  "$lchf" detect --dataset "$real" --forest "$(real_forest 6)" --scenes 6 --all-hypotheses --out "$r/cat.csv" >/dev/null
  {
    echo "# Real frames, the default (accurate) preset"
    echo
    echo "False positives: valid detections of the 8 LINEMOD forests on real frames that hold none of"
    echo "those objects (scene 900 images 4-5, Asus Xtion; scene 901 image 0, RealSense)."
    echo
    echo "| frames | forests | valid detections | per frame and forest |"
    echo "| --- | ---: | ---: | ---: |"
    local rows
    rows=$(cat "$r/clutter-900.csv" "$r/clutter-901.csv" | grep -vc '^scene_id' || true)
    awk -v n="$rows" 'BEGIN { printf "| 3 | 8 | %d | %.3f |\n", n, n / 24 }'
    echo
    echo "The real LINEMOD Kinect frame (scene 6): the cat's hypotheses, best first, judged by ADD"
    echo "against its ground truth (correct below 0.1 d):"
    echo
    echo '```'
    "$lchf" eval --dataset "$real" --results "$r/cat.csv" --all-images 2>&1 | sed -n '1,4p'
    echo '```'
  } > "$out/real-frames/report.md"
  cat "$out/real-frames/report.md"
}

sets=${SETS:-"bin-picking household real-like real-like-pile real-frames"}  # SETS=bin-picking runs one
# Bin picking: coffee cups and juice cartons piled in a bin, heavy occlusion.
[[ " $sets " == *" bin-picking "* ]] && run_set bin-picking --container bin --objects 1 2 --instances 5 --scenes 2 --frames 5 --seed 99 -- 1 2
# Household: several objects on a table with clutter.
[[ " $sets " == *" household "* ]] && run_set household --objects 3 4 5 6 --instances 1 --distractors 5 --scenes 2 --frames 5 --seed 5 -- 3 4 5 6
# Real-like: four LINEMOD objects, two instances each, spread on the real frames' planes among
# clutter; and all eight piled together as in Linemod-Occluded.
if [ -d "$real/models" ]; then
  [[ " $sets " == *" real-like "* ]] &&
    run_real_like real-like --obj-ids 1 5 8 9 --instances 2 --scenes 12 --frames 1 --distractors 3 --seed 21 -- 1 5 8 9
  [[ " $sets " == *" real-like-pile "* ]] &&
    run_real_like real-like-pile --obj-ids 1 5 6 8 9 10 11 12 --container bin --instances 1 --scenes 4 --frames 1 --distractors 2 --seed 22 -- 1 5 6 8 9 10 11 12
  [[ " $sets " == *" real-frames "* ]] && real_frames
else
  echo "skipping the real-like sets and the real frames: $real is absent"
fi
echo "tables and charts written to docs/results/"
exit 0
