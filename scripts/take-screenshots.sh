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
# A real frame with its detection: the LINEMOD cat on the real Kinect frame of
# ../shared/data/real_rgbd (its first scene), the default preset, in the studio's inspector.
real="$here/../shared/data/real_rgbd"
if [ -d "$real" ]; then
  "$build/bin/lchf" train --dataset "$real" --obj-id 6 --out "$tmp/cat.lchf" >/dev/null 2>&1
  run "$real" --forest "$tmp/cat.lchf" --detect --select 0 --size 1600x1000 --screenshot "$images/real-cat-detection.png"
  echo "real-frame picture written"
fi
# A detection trace (vote map and foreground probability) on a generated joystick scene.
"$build/bin/lchf" synth --out "$tmp/joy" --objects 4 --instances 3 --distractors 4 --frames 1 --seed 8 >/dev/null 2>&1
"$build/bin/lchf" train --dataset "$tmp/joy" --obj-id 4 --out "$tmp/joy.lchf" --trees 4 --stride 10 >/dev/null 2>&1
"$build/bin/lchf" detect --dataset "$tmp/joy" --forest "$tmp/joy.lchf" --out "$tmp/joy.csv" --iterations 4 --icp \
  --trace "$tmp/trace" >/dev/null 2>&1
trace=$(ls -d "$tmp"/trace/*obj000004 | head -n 1)
cp "$trace/iter_00_votes.png" "$images/trace-votes-iter0.png"
cp "$trace/iter_04_foreground.png" "$images/trace-foreground-iter4.png"
echo "trace pictures written"
# The studio's inspector on the same frame and forest at iterations 0, 5 and 10 (like the
# paper's Fig. 1): hypotheses, Hough votes, foreground probability, masks, the 3D view.
for k in 0 5 10; do
  run "$tmp/joy" --forest "$tmp/joy.lchf" --detect --iterations 10 --iteration "$k" --select 0 --size 1600x1000 \
    --screenshot "$images/inspector-iter$(printf %02d "$k").png"
done
echo "inspector pictures written"
# The annotation tools, from the widget tests that drive them (keypoints and residuals; an
# instance placed by point pairs and ICP, with its depth-difference map and the fused cloud).
LCHF_SCREENSHOT_DIR="$images" xvfb-run -a -s '-screen 0 1600x1000x24' "$build/tests/widgets/widget_tests" \
  --gtest_filter='AnnotationPanel.Keypoint*:AnnotationPanel.Place*' >/dev/null
echo "annotation pictures written"
