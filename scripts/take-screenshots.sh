#!/usr/bin/env bash
# Takes the README's pictures: the real studio window under Xvfb, and two generated frames
# (a bin-picking and a household scene: colour, ground-truth overlay, depth).
# Usage: scripts/take-screenshots.sh BUILD_DIR SAMPLE_DIR
set -euo pipefail
build=${1:-build/release}
sample=${2:-build/sample-data}
here=$(cd "$(dirname "$0")/.." && pwd)
images="$here/docs/images"
mkdir -p "$images"
run() { xvfb-run -a -s '-screen 0 1600x1000x24' "$build/bin/lchf-studio" "$@"; }
run "$sample" --frame 3 --screenshot "$images/studio-synthetic.png"
lmo="$here/../shared/data/lmo_scene2_rgb"
if [ -d "$lmo" ]; then
  run "$lmo" --frame 3 --screenshot "$images/studio-lmo.png"
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/bin/lchf" synth --out "$tmp/bin" --container bin --objects 1 2 --instances 5 --frames 6 --seed 4 >/dev/null 2>&1
"$build/bin/lchf" preview "$tmp/bin" --frame 4 --out "$images/generated-bin-picking.png"
"$build/bin/lchf" synth --out "$tmp/household" --objects 1 2 3 4 5 6 --instances 1 --distractors 5 --frames 6 --seed 5 >/dev/null 2>&1
"$build/bin/lchf" preview "$tmp/household" --frame 2 --out "$images/generated-household.png"
echo "pictures written to docs/images/"
