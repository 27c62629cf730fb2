#!/usr/bin/env bash
# Extra wall time that filming adds to the paper's main case (N = 2291, 60 x 60 mm,
# h = 1.8 mm, B = 300 G): the same run without views, with a 1920 x 1080 top view and a
# 1920 x 1080 side view filmed to H.264 at 30 frames per simulated second ("views"), and with
# one 1920 x 1080 film of a top view, a side band and two strip charts ("film").  The arms run
# interleaved, REPEAT rounds of plain / views / film, so that a drift of the machine's speed
# falls on all of them; each round prints its ratios, the last line their medians.  Run from
# the repository root after a Release build:
#
#   bash bench/filming_overhead.sh       # BUILD=build/release DURATION=2s REPEAT=2 THREADS=0 (0: the default)
#
# The figure is wall_time_s of summary.json: the steps and everything done between them
# (frames drawn, encoded and written), not the final joining of the movie's segments.  Each
# round also prints the CPU time of each run (user + system, every thread), which a machine
# shared with other jobs changes less than wall time.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${BUILD:-$repo/build/release}" && pwd)
DURATION=${DURATION:-2s}
REPEAT=${REPEAT:-2}
THREADS=${THREADS:-0}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wall() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["performance"]["wall_time_s"])' "$1/summary.json"; }
views='output.views=[{name: top, width: 1920, height: 1080}, {name: side, view: side, width: 1920, height: 1080}]'
film='output.films=[{name: film, width: 1920, height: 1080, columns: 2, panels: [
  {view: {view: top, width: 1000, height: 1000, overlay: "t = {t} s   B = {B} G", colorbar: true, scalebar: true},
   label: top view, row_span: 3},
  {view: {view: side, width: 860, height: 160, slab: [29 mm, 31 mm], scalebar: true}, label: side band},
  {chart: {column: epsilon, width: 860, height: 360, range: [0, 2]}, label: epsilon},
  {chart: {column: contacts, width: 860, height: 360, range: [0, 3000]}, label: contacts}]}]'
run() {  # run OUT [--set ...]: "wall cpu" [s] (cpu: user + system of the whole process), or "nan nan"
  local out=$1
  shift
  if /usr/bin/time -o "$out.time" -f "%U %S" "$BUILD/magbeads" run "$repo/scenes/bench_main.yaml" -o "$out" \
    --threads "$THREADS" --set run.duration=$DURATION "$@" > /dev/null 2>&1; then
    echo "$(wall "$out") $(awk '{print $1 + $2}' "$out.time")"
  else
    echo "nan nan"
  fi
}
echo "main case, $DURATION, --threads $THREADS (0: the default), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
ratios_v=() ratios_f=()
for r in $(seq "$REPEAT"); do
  read -r a ca < <(run "$work/plain$r")
  read -r b cb < <(run "$work/views$r" --set "$views")
  read -r c cc < <(run "$work/film$r" --set "$film")
  read -r rv rf < <(python3 -c "import sys; a,b,c=map(float,sys.argv[1:]); print(f'{100*(b-a)/a:.1f} {100*(c-a)/a:.1f}')" "$a" "$b" "$c")
  ratios_v+=("$rv") ratios_f+=("$rf")
  echo "round $r: wall ${a} s without views, ${b} s with two 1920x1080 views (+${rv}%), ${c} s with a 1920x1080 film (+${rf}%);" \
    "CPU time ${ca} s, ${cb} s, ${cc} s"
  rm -rf "$work/plain$r" "$work/views$r" "$work/film$r"
done
python3 - "${ratios_v[*]}" "${ratios_f[*]}" <<'PY'
import statistics, sys
v, f = ([float(x) for x in s.split()] for s in sys.argv[1:3])
print(f"median over {len(v)} rounds: two views +{statistics.median(v):.1f}%, the film +{statistics.median(f):.1f}%")
PY
