#!/usr/bin/env bash
# Cost per bead-step from N = 2,000 to N = 100,000 at phi = 0.5 (bench/scaling.cpp), with 1
# and 2 threads.  Configurations are interleaved (every N and thread count once per
# repetition) so that a change in the machine's load spreads over all of them; the table
# gives the median of the repetitions of each column.
#
#   bash bench/scaling.sh [--bin DIR] [--reps R] [--settle S] [--steps T] [--threads "1 2"] [--n "2000 ... 100000"] [key=value]...
#
# DIR holds scaling_bench (default build/release/bench).  Raw rows go to stderr as they come.
set -euo pipefail
bin=build/release/bench
reps=3
settle=1000
steps=500
threads="1 2"
sizes="2000 5000 10000 20000 50000 100000"
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --settle) settle="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --n) sizes="$2"; shift 2 ;;
    *=*) extra+=("$1"); shift ;;
    *) echo "scaling.sh: unknown argument '$1' (see the header of bench/scaling.sh)" >&2; exit 2 ;;
  esac
done
exe="$bin/scaling_bench"
[[ -x "$exe" ]] || { echo "scaling.sh: no $exe; build first (cmake --build --preset release)" >&2; exit 2; }

raw=$(mktemp)
trap 'rm -f "$raw"' EXIT
header=$("$exe" --header)
echo "# $reps repetitions, settle $settle steps, $steps timed steps, ${extra[*]:-defaults}; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)" >&2
echo "$header" >&2
for ((r = 1; r <= reps; ++r)); do
  for n in $sizes; do
    for t in $threads; do
      row=$("$exe" "$t" "$n" "$settle" "$steps" "${extra[@]}")
      echo "$row" >&2
      echo "$row" >>"$raw"
    done
  done
done

# Medians per (threads, N); per thread count the spread of ns/bstep and cpu_ns over N and the
# memory per bead.
/usr/bin/python3 - "$raw" "$header" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
cols = sys.argv[2].split()
groups = {}
for r in rows:
    groups.setdefault((int(r[0]), int(r[1])), []).append([float(v) for v in r])
print("| " + " | ".join(cols) + " |")
print("|" + "---|" * len(cols))
for key in sorted(groups):
    med = [statistics.median(c) for c in zip(*groups[key])]
    cells = [f"{int(v)}" if i in (0, 1) else (f"{v:.0f}" if cols[i] in ("B/bead", "rebuilds") else f"{v:.4g}")
             for i, v in enumerate(med)]
    print("| " + " | ".join(cells) + " |")
for t in sorted({k[0] for k in groups}):
    for name in ("ns/bstep", "cpu_ns"):
        i = cols.index(name)
        meds = [statistics.median(r[i] for r in groups[k]) for k in sorted(groups) if k[0] == t]
        print(f"threads {t}: {name} max/min over N = {max(meds) / min(meds):.3f}")
    # The same per dipole pair evaluation: the cost of the work done, apart from how many
    # pairs a bead has (fewer in small closed cells, whose walls cut the r_c disc).
    if "pairs/b" in cols:
        i, q = cols.index("cpu_ns"), cols.index("pairs/b")
        per = [statistics.median(r[i] / r[q] for r in groups[k]) for k in sorted(groups) if k[0] == t]
        what = "dipole pair evaluation"
        if "k" in cols and any(r[cols.index("k")] > 1 for g in groups.values() for r in g):
            what = "pair of the r_c list (k > 1: a far-part pair every k steps, plus the near part)"
        print(f"threads {t}: cpu_ns per {what} {min(per):.3f}-{max(per):.3f}, max/min over N = {max(per) / min(per):.3f}")
    # Memory per bead without the process's fixed cost: the slope of VmHWM between the
    # smallest and the largest N.
    ks = sorted(k for k in groups if k[0] == t)
    if len(ks) > 1:
        h = cols.index("HWM_MiB")
        lo, hi = (statistics.median(r[h] for r in groups[k]) for k in (ks[0], ks[-1]))
        print(f"threads {t}: VmHWM slope {(hi - lo) * 1048576 / (ks[-1][1] - ks[0][1]):.0f} bytes per bead")
PY
