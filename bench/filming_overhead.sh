#!/usr/bin/env bash
# Extra wall time that filming adds to the paper's main case (N = 2291, 60 x 60 mm,
# h = 1.8 mm, B = 300 G): the same 0.5 s run without views, and with a 1920 x 1080
# top view and a 1920 x 1080 side view filmed to H.264 at 30 frames per simulated
# second.  Run from the repository root after a Release build, on a quiet machine:
#
#   bash bench/filming_overhead.sh        # BUILD=build/release, DURATION=0.5s
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${BUILD:-$repo/build/release}" && pwd)
DURATION=${DURATION:-0.5s}
work=$(mktemp -d)
wall() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["performance"]["wall_time_s"])' "$1/summary.json"; }
"$BUILD/magbeads" run "$repo/scenes/bench_main.yaml" -o "$work/plain" --set run.duration=$DURATION 2>/dev/null
"$BUILD/magbeads" run "$repo/scenes/bench_main.yaml" -o "$work/film" --set run.duration=$DURATION \
  --set 'output.views=[{name: top, width: 1920, height: 1080}, {name: side, view: side, width: 1920, height: 1080}]' 2>/dev/null
a=$(wall "$work/plain"); b=$(wall "$work/film")
frames=$(ls "$work/film" | grep -c mp4 || true)
python3 - "$a" "$b" <<'PY'
import sys
a, b = map(float, sys.argv[1:3])
print(f"main case, {a:.1f} s without views, {b:.1f} s filming two 1920x1080 views at 30 fps: +{100*(b-a)/a:.1f}%")
PY
rm -rf "$work"
