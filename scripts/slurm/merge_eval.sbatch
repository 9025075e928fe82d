#!/usr/bin/env bash
# After every detection shard: merges the parts into results.csv (lchf merge checks that every
# frame was run exactly once and that no shard is missing) and evaluates it into report/.
# Environment (set by submit.sh): LCHF_BIN, LCHF_WORK, LCHF_DATASET, LCHF_DETECT_ARGS (its
# frame selection is the merge's too), LCHF_EVAL_ARGS (more `lchf eval` options, optional).
#SBATCH --output=%x_%j.log
set -euo pipefail
# The selection options of the detection (everything but the detector's own flags).
selection=()
read -r -a args <<< "${LCHF_DETECT_ARGS:-}"
for (( i = 0; i < ${#args[@]}; i++ )); do
  case "${args[$i]}" in
    --scenes|--image-ids|--frames|--frame-step)
      selection+=("${args[$i]}")
      while (( i + 1 < ${#args[@]} )) && [[ "${args[$((i + 1))]}" != --* ]]; do i=$(( i + 1 )); selection+=("${args[$i]}"); done ;;
  esac
done
"$LCHF_BIN" merge --dataset "$LCHF_DATASET" "${selection[@]}" --out "$LCHF_WORK/results.csv" "$LCHF_WORK"/parts/part_*.csv
# shellcheck disable=SC2086
"$LCHF_BIN" eval --dataset "$LCHF_DATASET" --results "$LCHF_WORK/results.csv" --out "$LCHF_WORK/report" ${LCHF_EVAL_ARGS:-} \
  > "$LCHF_WORK/eval.txt"
cat "$LCHF_WORK/eval.txt"
