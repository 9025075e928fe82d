#!/usr/bin/env bash
# Runs every fuzz target (tests/fuzz, built by `make fuzz-build`) for SECONDS each, from a seed
# corpus of valid files (a generated dataset, a small forest, the results of one detection, an
# annotation project), the malformed cases in tests/fuzz/seeds/ and the committed corpus in
# tests/fuzz/corpus/. The corpus grows in
# FUZZ_DIR/corpus/ from run to run; a finding (crash, sanitizer report, hang over 10 s, memory
# over 2.5 GB, an exception other than DataError) is kept in FUZZ_DIR/findings/<target>/ and
# fails the run. Prints each target's executions and corpus size.
#   scripts/fuzz.sh FUZZ_DIR LCHF_BIN SECONDS
#   scripts/fuzz.sh FUZZ_DIR LCHF_BIN --ci
# --ci: every seed once (the valid files, the malformed cases and every input a past run found),
# no mutation: the same inputs on every machine, so that CI is red only for a regression.
# Mutation found new assimp failures within 20,000 runs from one run to the next, which would
# make CI red at random; that search is `make fuzz`'s.
set -euo pipefail
fuzz=$(readlink -f "$1")
lchf=$(readlink -f "$2")
if [ "$3" = "--ci" ]; then
  limit=(-runs=0)
  corpus_root=$fuzz/ci-corpus
  rm -rf "$corpus_root"
  what="the seeds once"
else
  limit=(-max_total_time="$3")
  corpus_root=$fuzz/corpus
  what="$3 s"
fi
root=$(cd "$(dirname "$0")/.." && pwd)
targets=(bop_json ply image forest results project recording)

gen=$fuzz/generated
if [ ! -f "$gen/done" ]; then
  rm -rf "$gen"
  mkdir -p "$gen"
  "$lchf" synth --out "$gen/set" --objects 1 --scenes 1 --frames 2 --instances 1 --distractors 1 --seed 5 > /dev/null 2>&1
  "$lchf" train --dataset "$gen/set" --obj-id 1 --out "$gen/forest.lchf" --trees 1 --level 0 --depth 6 --stride 16 \
    --background-frames 0 > /dev/null 2>&1
  "$lchf" detect --dataset "$gen/set" --forest "$gen/forest.lchf" --preset fast --out "$gen/results.csv" > /dev/null 2>&1
  "$fuzz/fuzz/fuzz_make_seeds" "$gen"
  touch "$gen/done"
fi

seeds=$fuzz/seeds
rm -rf "$seeds"
for t in "${targets[@]}"; do mkdir -p "$seeds/$t" "$corpus_root/$t" "$fuzz/findings/$t" "$fuzz/logs"; done
# A seed for a target whose first byte picks the reader: that byte, then the file.
kind() { { printf "\\x$(printf %02x "$2")"; cat "$3"; } > "$seeds/$1/$4"; }
scene=$gen/set/test/000000
kind bop_json 0 "$scene/scene_camera.json" scene_camera
kind bop_json 1 "$scene/scene_gt.json" scene_gt
kind bop_json 2 "$scene/scene_gt_info.json" scene_gt_info
kind bop_json 3 "$gen/set/models/models_info.json" models_info
kind bop_json 4 "$gen/set/camera.json" camera
cp "$gen/set/models/obj_000001.ply" "$seeds/ply/generated.ply"
depth=$(ls "$scene"/depth/* | head -1)
rgb=$(ls "$scene"/rgb/* | head -1)
mask=$(ls "$scene"/mask_visib/* | head -1)
kind image 0 "$depth" depth
kind image 1 "$rgb" colour
kind image 2 "$mask" mask
head -c 300 "$depth" > "$gen/truncated.png" && kind image 0 "$gen/truncated.png" depth_truncated
kind image 0 "$rgb" depth_is_colour
cp "$gen/forest.lchf" "$seeds/forest/generated.lchf"
head -c 2000 "$gen/forest.lchf" > "$seeds/forest/truncated.lchf"
kind results 0 "$gen/results.csv" results
kind results 1 "$gen/results.csv.frames.json" frame_list
cp "$gen/project.json" "$seeds/project/generated.json"
for t in "${targets[@]}"; do
  [ -d "$root/tests/fuzz/seeds/$t" ] && cp "$root/tests/fuzz/seeds/$t"/* "$seeds/$t/"
  # The committed corpus: what the long runs reached (minimised with -merge=1), replayed by CI.
  [ -d "$root/tests/fuzz/corpus/$t" ] && cp "$root/tests/fuzz/corpus/$t"/* "$seeds/$t/"
done

failed=()
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in "${targets[@]}"; do
  log=$fuzz/logs/$t.log
  run_limit=("${limit[@]}")
  if "$fuzz/fuzz/fuzz_$t" "${run_limit[@]}" -timeout=10 -rss_limit_mb=2560 -max_len=65536 \
       -artifact_prefix="$fuzz/findings/$t/" -print_final_stats=1 "$corpus_root/$t" "$seeds/$t" > "$log" 2>&1; then
    status=ok
  else
    status=FINDING
    failed+=("$t")
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  time_s=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o '[0-9]* second' | grep -o '[0-9]*' || echo '?')
  printf 'fuzz %-9s %-7s %8s runs in %s s (limit %s), corpus %s inputs (log: %s)\n' "$t" "$status" "$runs" "$time_s" "$what" \
    "$(ls "$corpus_root/$t" | wc -l)" "$log"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}: see $fuzz/findings/ and the logs" >&2
  for t in "${failed[@]}"; do grep -m 3 -E "ERROR|finding|runtime error" "$fuzz/logs/$t.log" >&2 || true; done
  exit 1
fi
