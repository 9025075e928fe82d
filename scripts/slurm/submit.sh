#!/usr/bin/env bash
# Submits a whole run to Slurm: a job array that trains one forest per object, a job array that
# detects over the dataset's frames in shards once every forest is trained
# (--dependency=afterok), and a job that merges the shards and evaluates once every shard is
# done. Prints the three job ids (train detect merge), one per line. docs/cluster.md says more.
#
#   scripts/slurm/submit.sh --lchf BIN --train-set DIR --dataset DIR --objects "1 5 8" --shards N
#                           --work DIR [--partition P] [--train-args "..."] [--detect-args "..."]
#                           [--eval-args "..."] [--cpus N]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
partition="" cpus=2 train_args="" detect_args="" eval_args=""
while [ $# -gt 0 ]; do
  case "$1" in
    --lchf) bin=$(readlink -f "$2"); shift 2 ;;
    --train-set) train_set=$(readlink -f "$2"); shift 2 ;;
    --dataset) dataset=$(readlink -f "$2"); shift 2 ;;
    --objects) objects=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --work) mkdir -p "$2"; work=$(readlink -f "$2"); shift 2 ;;
    --partition) partition=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --train-args) train_args=$2; shift 2 ;;
    --detect-args) detect_args=$2; shift 2 ;;
    --eval-args) eval_args=$2; shift 2 ;;
    *) echo "submit.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
for v in bin train_set dataset objects shards work; do
  if [ -z "${!v:-}" ]; then echo "submit.sh: --${v//_/-} is required" >&2; exit 2; fi
done
read -r -a ids <<< "$objects"
common=(--parsable --chdir "$work" --cpus-per-task "$cpus")
[ -n "$partition" ] && common+=(--partition "$partition")
export LCHF_BIN=$bin LCHF_TRAIN_SET=$train_set LCHF_DATASET=$dataset LCHF_OBJECTS=$objects LCHF_WORK=$work
export LCHF_TRAIN_ARGS=$train_args LCHF_DETECT_ARGS=$detect_args LCHF_EVAL_ARGS=$eval_args
train=$(sbatch "${common[@]}" --job-name lchf-train --array "0-$(( ${#ids[@]} - 1 ))" --export ALL "$here/train_objects.sbatch")
detect=$(sbatch "${common[@]}" --job-name lchf-detect --array "0-$(( shards - 1 ))" --dependency "afterok:$train" \
  --export ALL "$here/detect_shards.sbatch")
merge=$(sbatch "${common[@]}" --job-name lchf-merge --dependency "afterok:$detect" --export ALL "$here/merge_eval.sbatch")
printf '%s\n%s\n%s\n' "$train" "$detect" "$merge"
