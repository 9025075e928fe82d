#!/usr/bin/env bash
# Detection over a dataset's frames, split over the tasks of the array: task K of N runs every
# N-th frame from the K-th (`lchf detect --shard slurm`) with every forest of the run and writes
# parts/part_K.csv and its frame list. Environment (set by submit.sh):
#   LCHF_BIN, LCHF_WORK  as for train_objects.sbatch (forests/ holds the forests)
#   LCHF_DATASET         the BOP dataset to detect in
#   LCHF_DETECT_ARGS     more `lchf detect` options: preset, scenes, image ids (optional)
#SBATCH --output=%x_%A_%a.log
set -euo pipefail
forests=()
for f in "$LCHF_WORK"/forests/*.lchf; do forests+=(--forest "$f"); done
task=$(( SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} + 1 ))
mkdir -p "$LCHF_WORK/parts"
# shellcheck disable=SC2086
"$LCHF_BIN" detect --dataset "$LCHF_DATASET" "${forests[@]}" --shard slurm --out "$LCHF_WORK/parts/part_$task.csv" \
  ${LCHF_DETECT_ARGS:-}
