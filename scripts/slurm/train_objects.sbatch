#!/usr/bin/env bash
# One forest per object: task i of the array trains the i-th object of LCHF_OBJECTS.
# Submitted by submit.sh (which sets --array, the job's name and the environment below):
#   LCHF_BIN        the lchf executable
#   LCHF_TRAIN_SET  the BOP dataset whose models/ holds the objects
#   LCHF_OBJECTS    object ids, space-separated
#   LCHF_WORK       the run's folder: forests/obj_<id>.lchf are written there
#   LCHF_TRAIN_ARGS more `lchf train` options (optional)
#SBATCH --output=%x_%A_%a.log
set -euo pipefail
read -r -a objects <<< "$LCHF_OBJECTS"
task=$(( SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} ))
obj=${objects[$task]}
mkdir -p "$LCHF_WORK/forests"
# shellcheck disable=SC2086  # the extra options are words
"$LCHF_BIN" train --dataset "$LCHF_TRAIN_SET" --obj-id "$obj" --out "$LCHF_WORK/forests/obj_$obj.lchf" ${LCHF_TRAIN_ARGS:-}
