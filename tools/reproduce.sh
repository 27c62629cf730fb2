#!/bin/bash
# Reproduces the paper's figures: runs the figure scenes, renders their snapshots, draws the
# plots (tools/plot_figures.py) and writes docs/reproduction.md (tools/make_report.py) with
# every number taken from the runs' outputs and the wall time of each run.
#
#   tools/reproduce.sh [--reduced] [--bin PATH] [--out DIR] [--threads N]
#
# --reduced runs scenes/ci/*.yaml (small cells, ~1 s of simulated time: minutes in all) and
# writes docs/reproduction.md labelled as such; without it, the full scenes/fig*.yaml
# (20 s runs of 2291 beads: ~13 min each on 2 cores, hours in all).
set -euo pipefail
cd "$(dirname "$0")/.."
orig="$*"
reduced=0; bin=build/release/magbeads; out=""; threads=()
while [ $# -gt 0 ]; do
  case "$1" in
    --reduced) reduced=1 ;;
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    --threads) threads=(--threads "$2"); shift ;;
    *) echo "usage: tools/reproduce.sh [--reduced] [--bin PATH] [--out DIR] [--threads N]" >&2; exit 2 ;;
  esac
  shift
done
if [ $reduced = 1 ]; then
  sc=scenes/ci; out=${out:-runs/reproduction-reduced}; img=docs/img/reproduction-reduced
  heights="1.2 1.4 1.6 1.8 2.0"
else
  sc=scenes; out=${out:-runs/reproduction}; img=docs/img/reproduction
  heights="1.2 1.3 1.4 1.5 1.6 1.7 1.8 1.9 2.0"
fi
[ -x "$bin" ] || { echo "reproduce: no magbeads binary at $bin (build first, or --bin)" >&2; exit 2; }
py=/usr/bin/python3
mkdir -p "$out" "$img"
times="$out/walltimes.tsv"
: > "$times"

# run NAME SCENE [--set ...]: one run into $out/NAME, its wall time into walltimes.tsv.
run() {
  local name=$1 scene=$2; shift 2
  local t0; t0=$(date +%s%N)
  mkdir -p "$(dirname "$out/$name")"
  "$bin" run "$scene" -o "$out/$name" --force "${threads[@]}" "$@" > "$out/$name.log" 2>&1 ||
    { echo "reproduce: $name failed, see $out/$name.log" >&2; tail -3 "$out/$name.log" >&2; return 1; }
  local ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  printf '%s\t%d.%03d\t%s %s\n' "$name" $((ms / 1000)) $((ms % 1000)) "$scene" "$*" >> "$times"
  echo "reproduce: $name done"
}
# render NAME VIEW COLOUR SNAPSHOT: a PNG into the image folder.
render() { "$bin" render "$4" --view "$2" --color "$3" --width 800 --height 800 -o "$img/$1.png" > /dev/null; }

# Fig. 1: buckled chains, top and side.
run fig1 $sc/fig1.yaml
render fig1_top top height "$out/fig1/snapshots/final.xyz"
render fig1_side side height "$out/fig1/snapshots/final.xyz"
# Fig. 3: one bead, velocity PDFs.
run fig3 $sc/fig3.yaml
# Fig. 4: three fields.
for b in 30 100 300; do
  run fig4/B=${b}G $sc/fig4.yaml --set field.b=${b}G
  render fig4_B${b}G top fixed "$out/fig4/B=${b}G/snapshots/final.xyz"
done
# Figs. 5-8: one run per height.
for h in $heights; do
  run fig5_8/h=${h}mm $sc/fig5_8.yaml --set cell.h=${h}mm
  render fig5_h${h} top height "$out/fig5_8/h=${h}mm/snapshots/final.xyz"
done
# Figs. 9-10: the idealized system, coloured by herringbone domain.
run fig9_10 $sc/fig9_10.yaml
"$bin" analyze "$out/fig9_10/snapshots/final.xyz" -o "$out/fig9_10/annotated.xyz" > "$out/fig9_10/analyze.json"
render fig9_domains top domain "$out/fig9_10/annotated.xyz"

$py tools/plot_figures.py -o "$img" "$out/fig3" "$out/fig5_8" "$out/fig9_10"
args=(--runs "$out" --img "$img" -o docs/reproduction.md --command "tools/reproduce.sh $orig")
[ $reduced = 1 ] && args+=(--reduced)
$py tools/make_report.py "${args[@]}"
echo "reproduce: docs/reproduction.md written; runs in $out, figures in $img"
