#!/usr/bin/env bash
# What a large system pays for the size of its data against what it pays for its own layout
# (bench/cells.cpp): CELLS cells of N_PER_CELL beads stepped in rounds of BLOCK steps per cell,
# one cell of N_PER_CELL beads, and one cell of CELLS x N_PER_CELL beads (scaling_bench), on 1
# and 2 threads.  Configurations are interleaved over the repetitions; the table gives the
# median (and minimum) ns per bead-step of each.
#
#   bash bench/cells.sh [--bin DIR] [--reps R] [--cells C] [--n N_PER_CELL] [--settle S] [--steps T] [--blocks "1 5 20 300"] [--threads "1 2"]
#
# DIR holds cells_bench and scaling_bench (default build/release/bench).  Every block must
# divide the timed steps.  Raw rows go to stderr as they come.
set -euo pipefail
bin=build/release/bench
reps=3
cells=50
n=2000
settle=200
steps=300
blocks="1 5 20 300"
threads="1 2"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --cells) cells="$2"; shift 2 ;;
    --n) n="$2"; shift 2 ;;
    --settle) settle="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --blocks) blocks="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "cells.sh: unknown argument '$1' (see the header of bench/cells.sh)" >&2; exit 2 ;;
  esac
done
for exe in cells_bench scaling_bench; do
  [[ -x "$bin/$exe" ]] || { echo "cells.sh: no $bin/$exe; build first (cmake --build --preset release)" >&2; exit 2; }
done
for b in $blocks; do
  (( steps % b == 0 )) || { echo "cells.sh: block $b does not divide $steps steps" >&2; exit 2; }
done

raw=$(mktemp)
trap 'rm -f "$raw"' EXIT
big=$((cells * n))
echo "# $reps repetitions, $cells cells of $n beads, settle $settle, $steps timed steps; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)" >&2
for ((r = 1; r <= reps; ++r)); do
  for t in $threads; do
    v=$("$bin/scaling_bench" "$t" "$big" "$settle" "$steps" | awk '{print $6}')
    echo "$t|one cell of $big beads|$v" | tee -a "$raw" >&2
    for b in $blocks; do
      v=$("$bin/cells_bench" "$t" "$cells" "$n" "$settle" "$steps" "$b" | awk '{print $6}')
      unit=steps; [[ $b == 1 ]] && unit=step
      echo "$t|$cells cells of $n, $b $unit at a time|$v" | tee -a "$raw" >&2
    done
    v=$("$bin/cells_bench" "$t" 1 "$n" "$settle" "$steps" "$steps" | awk '{print $6}')
    echo "$t|one cell of $n beads|$v" | tee -a "$raw" >&2
  done
done

/usr/bin/python3 - "$raw" <<'PY'
import statistics, sys
rows = [l.rstrip("\n").split("|") for l in open(sys.argv[1]) if l.strip()]
names, threads, vals = [], [], {}
for t, name, v in rows:
    if name not in names: names.append(name)
    if t not in threads: threads.append(t)
    vals.setdefault((name, t), []).append(float(v))
print("| ns per bead-step, median (min) | " + " | ".join(f"{t} thread{'s' if t != '1' else ''}" for t in threads) + " |")
print("|---|" + "---|" * len(threads))
for name in names:
    cells = []
    for t in threads:
        v = vals.get((name, t), [])
        cells.append(f"{statistics.median(v):.1f} ({min(v):.1f})" if v else "-")
    print(f"| {name} | " + " | ".join(cells) + " |")
PY
