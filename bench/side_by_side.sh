#!/usr/bin/env bash
# The paper's main case in LAMMPS (Debian's lammps, the decks in bench/lammps,
# described in its README.md) and in magbeads, in one run on this machine, from
# the same start state (LAMMPS's start.data), 3000 steps each; prints steps/s
# and the ratio.  Run on a quiet machine, from the repository root, after
# building Release:
#
#   bash bench/side_by_side.sh            # BUILD=build/release, RUNS=3, DECKS=bench/lammps
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${BUILD:-$repo/build/release}" && pwd)
RUNS=${RUNS:-3}
DECKS=${DECKS:-$repo/bench/lammps}
command -v lmp >/dev/null || { apt-get update && apt-get install -y lammps; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$DECKS" "$work/lammps"
cd "$work/lammps"
python3 "$repo/bench/lammps_to_xyz.py" start.data start.xyz

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
lammps_rate() {  # steps/s from LAMMPS's "Loop time of T on P procs for S steps"
  awk '/^Loop time of/ {print $9/$4}' log.lammps | tail -1
}
# The two-way rates follow the host's placement of the two vCPUs (docs/benchmarks.md): the
# core-to-core round trip before and after says which placement the run had.
latency() { [ -x "$BUILD/bench/core_latency" ] && "$BUILD/bench/core_latency" | sed "s/^/$1: /" || true; }
latency before
declare -A rate
for np in 1 2; do
  for r in $(seq "$RUNS"); do
    if [ "$np" = 1 ]; then lmp -in in.bench_rc10_B300 -nocite -screen none >/dev/null
    else mpirun --allow-run-as-root --oversubscribe -np 2 lmp -in in.bench_rc10_B300 -nocite -screen none >/dev/null; fi
    lammps_rate
  done | median > "lmp_$np.txt"
  rate[lmp$np]=$(cat "lmp_$np.txt")
  for r in $(seq "$RUNS"); do
    "$BUILD/bench/main_case_bench" "$np" 0 3000 start.xyz | awk '{print $9}'
  done | median > "mb_$np.txt"
  rate[mb$np]=$(cat "mb_$np.txt")
done
printf '%-28s %12s\n' "case (3000 steps, start.data)" "steps/s"
printf '%-28s %12.1f\n' "LAMMPS 1 rank" "${rate[lmp1]}" "LAMMPS 2 MPI ranks" "${rate[lmp2]}" \
  "magbeads 1 thread" "${rate[mb1]}" "magbeads 2 threads" "${rate[mb2]}"
awk -v a="${rate[mb2]}" -v b="${rate[lmp2]}" 'BEGIN {printf "ratio magbeads 2 threads / LAMMPS 2 ranks: %.2f\n", a/b}'
awk -v a="${rate[mb1]}" -v b="${rate[lmp1]}" 'BEGIN {printf "ratio magbeads 1 thread / LAMMPS 1 rank:   %.2f\n", a/b}'
latency after
