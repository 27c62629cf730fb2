#!/bin/bash
# Reproduces the paper's figures: runs the figure scenes, renders their snapshots, draws the
# plots (tools/plot_figures.py) and writes docs/reproduction.md (tools/make_report.py) with
# every number taken from the runs' outputs and the wall time of each run.
#
#   tools/reproduce.sh [--reduced] [--bin PATH] [--out DIR] [--threads N] [--jobs J] [--keep]
#                      [--img DIR] [--report PATH]
#
# --out DIR holds the runs (default runs/reproduction or runs/reproduction-reduced); --img DIR
# the figures and --report PATH the report (default the docs/ ones named below), so that a
# reproduction can be made without touching the committed report (tools/check_reduced_report.sh).
# --keep reuses every run of OUT that finished (its summary.json says status ok), with the wall
# time it took, and runs only the others: a reproduction that was stopped goes on.
# --jobs J runs J simulations at once (each with --threads N, default 1 when J > 1): on a
# 2-core machine two 1-thread runs side by side do more steps per second in all than one
# 2-thread run. Fig. 1 is the h = 1.8 mm run of Figs. 5-8 (scenes/fig1.yaml is that scene),
# rendered top and side, so it is not simulated twice.
#
# --reduced runs scenes/ci/*.yaml (small cells, ~1 s of simulated time: minutes in all) and
# writes docs/reproduction-reduced.md labelled as such; without it, the full scenes/fig*.yaml
# (20 s runs of 2291 beads: ~14 min each on one core, about 75 min in all with --jobs 2).
set -euo pipefail
cd "$(dirname "$0")/.."
orig="$*"
reduced=0; bin=build/release/magbeads; out=""; threads=(); jobs=1; keep=0; img=""; report=""
usage="usage: tools/reproduce.sh [--reduced] [--bin PATH] [--out DIR] [--threads N] [--jobs J] [--keep] [--img DIR] [--report PATH]"
while [ $# -gt 0 ]; do
  case "$1" in --bin|--out|--threads|--jobs|--img|--report)
    [ $# -ge 2 ] || { echo "reproduce: $1 needs a value" >&2; exit 2; } ;;
  esac
  case "$1" in
    --reduced) reduced=1 ;;
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    --threads) threads=(--threads "$2"); shift ;;
    --jobs) jobs="$2"; shift ;;
    --keep) keep=1 ;;
    --img) img="$2"; shift ;;
    --report) report="$2"; shift ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
  shift
done
if [ $reduced = 1 ]; then
  sc=scenes/ci; out=${out:-runs/reproduction-reduced}; img=${img:-docs/img/reproduction-reduced}
  report=${report:-docs/reproduction-reduced.md}
  heights="1.2 1.4 1.6 1.8 2.0"
else
  sc=scenes; out=${out:-runs/reproduction}; img=${img:-docs/img/reproduction}
  report=${report:-docs/reproduction.md}
  heights="1.2 1.3 1.4 1.5 1.6 1.7 1.8 1.9 2.0"
fi
case "$jobs" in ''|*[!0-9]*|0) echo "reproduce: --jobs wants a positive integer" >&2; exit 2 ;; esac
[ "$jobs" -gt 1 ] && [ ${#threads[@]} = 0 ] && threads=(--threads 1)
[ -x "$bin" ] || { echo "reproduce: no magbeads binary at $bin (build first, or --bin)" >&2; exit 2; }
py=/usr/bin/python3
mkdir -p "$out" "$img"
times="$out/walltimes.tsv"
: > "$times"

# run NAME SCENE [--set ...]: one run into $out/NAME, its wall time into walltimes.tsv and
# a failure into failed.txt (so that runs in the background report it too).
run() {
  local name=$1 scene=$2; shift 2
  if [ $keep = 1 ] && [ -s "$out/$name/summary.json" ]; then
    local wall
    if wall=$($py -c 'import json, sys; s = json.load(open(sys.argv[1])); assert s["status"] == "ok"; print(s["performance"]["wall_time_s"])' "$out/$name/summary.json" 2> /dev/null); then
      printf '%s\t%.3f\t%s %s (reused)\n' "$name" "$wall" "$scene" "$*" >> "$times"
      echo "reproduce: $name reused (${wall%.*} s)"
      return 0
    fi
  fi
  local t0; t0=$(date +%s%N)
  mkdir -p "$(dirname "$out/$name")"
  if ! "$bin" run "$scene" -o "$out/$name" --force "${threads[@]}" "$@" > "$out/$name.log" 2>&1; then
    echo "reproduce: $name failed, see $out/$name.log" >&2; tail -3 "$out/$name.log" >&2
    echo "$name" >> "$out/failed.txt"; return 1
  fi
  local ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  printf '%s\t%d.%03d\t%s %s\n' "$name" $((ms / 1000)) $((ms % 1000)) "$scene" "$*" >> "$times"
  echo "reproduce: $name done ($((ms / 1000)) s)"
}
# launch NAME SCENE [--set ...]: run, in the background while fewer than --jobs are running.
launch() {
  if [ "$jobs" = 1 ]; then run "$@" || true; return; fi
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run "$@" &
}
# render NAME VIEW COLOUR SNAPSHOT [option ...]: a PNG into the image folder.
render() {
  local name=$1 view=$2 colour=$3 snap=$4; shift 4
  "$bin" render "$snap" --view "$view" --color "$colour" --width 800 --height 800 "$@" \
    -o "$img/$name.png" > /dev/null
}
rm -f "$out/failed.txt"

# The runs, longest first so that --jobs packs them well.
# Figs. 5-8 (and Fig. 1 at h = 1.8 mm): one run per height.
for h in $heights; do launch fig5_8/h=${h}mm $sc/fig5_8.yaml --set cell.h=${h}mm; done
# Fig. 4: three fields.
for b in 30 100 300; do launch fig4/B=${b}G $sc/fig4.yaml --set field.b=${b}G; done
# Figs. 9-10: the idealized system.
launch fig9_10 $sc/fig9_10.yaml
# Fig. 3: one bead, velocity PDFs.
launch fig3 $sc/fig3.yaml
wait
if [ -s "$out/failed.txt" ]; then
  echo "reproduce: failed runs: $(tr '\n' ' ' < "$out/failed.txt")" >&2; exit 1
fi

# The pictures, in the paper's windows where the full cells are larger: Fig. 1(b), the
# h = 1.8 mm run, top view and a side view of a 30 mm stretch through a 4 mm slab; Fig. 4,
# 35 mm x 35 mm of the 90 mm cell; Fig. 5, 30 mm x 30 mm of the 60 mm cell; Fig. 9, 25 mm x 25 mm
# of the idealized cell (32.6 mm x 32.3 mm).  The reduced runs' cells are shown whole.
rm -rf "$out/fig1"; ln -s fig5_8/h=1.8mm "$out/fig1"
c30="[15 mm, 15 mm, 45 mm, 45 mm]"
if [ $reduced = 0 ]; then
  render fig1_top top height "$out/fig1/snapshots/final.xyz" --crop "$c30"
  render fig1_side side height "$out/fig1/snapshots/final.xyz" --crop "$c30" --slab "[28 mm, 32 mm]" --width 1600 --height 240
  for b in 30 100 300; do
    render fig4_B${b}G top fixed "$out/fig4/B=${b}G/snapshots/final.xyz" --crop "[27.5 mm, 27.5 mm, 62.5 mm, 62.5 mm]"
  done
  for h in $heights; do render fig5_h${h} top height "$out/fig5_8/h=${h}mm/snapshots/final.xyz" --crop "$c30"; done
else
  render fig1_top top height "$out/fig1/snapshots/final.xyz"
  render fig1_side side height "$out/fig1/snapshots/final.xyz"
  for b in 30 100 300; do render fig4_B${b}G top fixed "$out/fig4/B=${b}G/snapshots/final.xyz"; done
  for h in $heights; do render fig5_h${h} top height "$out/fig5_8/h=${h}mm/snapshots/final.xyz"; done
fi
"$bin" analyze "$out/fig9_10/snapshots/final.xyz" -o "$out/fig9_10/annotated.xyz" > "$out/fig9_10/analyze.json"
if [ $reduced = 0 ]; then
  render fig9_domains top domain "$out/fig9_10/annotated.xyz" --crop "[3.8 mm, 3.65 mm, 28.8 mm, 28.65 mm]"
else
  render fig9_domains top domain "$out/fig9_10/annotated.xyz"
fi

$py tools/plot_figures.py -o "$img" "$out/fig3" "$out/fig5_8" "$out/fig9_10"
# The instruction set of the build's pair kernels: runs of another one differ in the last bits.
isa=$(sed -n 's/^MAGBEADS_PIN_ISA:INTERNAL=//p' "$(dirname "$bin")/CMakeCache.txt" 2> /dev/null || true)
args=(--runs "$out" --img "$img" -o "$report" --command "tools/reproduce.sh $orig" --isa "${isa:-unknown}")
[ $reduced = 1 ] && args+=(--reduced)
# REPRODUCE_NOTE: a sentence for the report on how the runs were made (for example machine load).
[ -n "${REPRODUCE_NOTE:-}" ] && args+=(--note "$REPRODUCE_NOTE")
$py tools/make_report.py "${args[@]}"
echo "reproduce: $report written; runs in $out, figures in $img"
