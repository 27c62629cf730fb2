#!/usr/bin/env bash
# Error against run time for every accuracy knob (docs/accuracy.md): runs bench/accuracy_bench (force
# error, energy drift, observables) and bench/main_case_bench (steps/s, 1 and 2 threads) for
# each setting below, then tools/accuracy_report.py writes docs/accuracy.md and its plot.
#
#   bash bench/accuracy.sh [OUTDIR]          # everything (about 30 min on 2 quiet cores)
#   PARTS="speed" bash bench/accuracy.sh D   # only some parts: forces energy observables speed
#
# Settings: the paper's (direct sum within r_c = 10 a, every step, dt = 1e-5 s) and one knob
# changed at a time, plus the combinations the defaults are chosen from; every setting names
# its knobs explicitly, so the table does not change meaning when the defaults do (the
# default, magnetic.far_every auto = 20 with r_s = 2 mm, w = 0.8 mm, magnetic.near_every
# auto = 4, r_c = 6 mm with the mean-field tail and the far part in single precision, is
# "k20_rs2_m4_tail_rc6_farsingle(default)";
# near_every = 1 is the near part every step; magnetic.tail=none is the paper's truncation).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build/release}
OUT=${1:-runs/accuracy}
PARTS=${PARTS:-"forces energy observables speed"}
mkdir -p "$OUT"
SETTINGS=(
  "paper|magnetic.far_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "rc5|magnetic.far_every=1|magnetic.cutoff=5mm|magnetic.tail=none|magnetic.far_precision=double"
  "rc7.5|magnetic.far_every=1|magnetic.cutoff=7.5mm|magnetic.tail=none|magnetic.far_precision=double"
  "rc12.5|magnetic.far_every=1|magnetic.cutoff=12.5mm|magnetic.tail=none|magnetic.far_precision=double"
  "rc15|magnetic.far_every=1|magnetic.cutoff=15mm|magnetic.tail=none|magnetic.far_precision=double"
  "k2_rs1.5|magnetic.far_every=2|magnetic.near_cutoff=1.5mm|magnetic.switch_width=0.3mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k5_rs1.5|magnetic.far_every=5|magnetic.near_cutoff=1.5mm|magnetic.switch_width=0.3mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k10_rs1.5|magnetic.far_every=10|magnetic.near_cutoff=1.5mm|magnetic.switch_width=0.3mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs1.5|magnetic.far_every=20|magnetic.near_cutoff=1.5mm|magnetic.switch_width=0.3mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k50_rs1.5|magnetic.far_every=50|magnetic.near_cutoff=1.5mm|magnetic.switch_width=0.3mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k10_rs1.2|magnetic.far_every=10|magnetic.near_cutoff=1.2mm|magnetic.switch_width=0.2mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k10_rs2|magnetic.far_every=10|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_single|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.precision=single|magnetic.near_every=1|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k10_rs1.5_rc12.5|magnetic.far_every=10|magnetic.near_cutoff=1.5mm|magnetic.switch_width=0.3mm|magnetic.cutoff=12.5mm|magnetic.near_every=1|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_rc12.5|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.cutoff=12.5mm|magnetic.near_every=1|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_m2|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=2|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_m4|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=4|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_m5|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=5|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_m10|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=10|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "k20_rs2_m4_single|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=4|magnetic.precision=single|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "dt5e-6|magnetic.far_every=1|run.dt=5e-6s|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "dt2e-5|magnetic.far_every=1|run.dt=2e-5s|magnetic.cutoff=10mm|magnetic.tail=none|magnetic.far_precision=double"
  "tail_rc10|magnetic.far_every=1|magnetic.cutoff=10mm|magnetic.tail=mean_field|magnetic.far_precision=double"
  "tail_rc5|magnetic.far_every=1|magnetic.cutoff=5mm|magnetic.tail=mean_field|magnetic.far_precision=double"
  "tail_rc6|magnetic.far_every=1|magnetic.cutoff=6mm|magnetic.tail=mean_field|magnetic.far_precision=double"
  "tail_rc7.5|magnetic.far_every=1|magnetic.cutoff=7.5mm|magnetic.tail=mean_field|magnetic.far_precision=double"
  "k20_rs2_m4_tail_rc10|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=4|magnetic.cutoff=10mm|magnetic.tail=mean_field|magnetic.far_precision=double"
  "k20_rs2_m4_tail_rc6|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=4|magnetic.cutoff=6mm|magnetic.tail=mean_field|magnetic.far_precision=double"
  "k20_rs2_m4_tail_rc6_farsingle(default)|magnetic.far_every=20|magnetic.near_cutoff=2mm|magnetic.switch_width=0.8mm|magnetic.near_every=4|magnetic.cutoff=6mm|magnetic.tail=mean_field|magnetic.far_precision=single"
)
for part in $PARTS; do
  case $part in
    forces) "$BUILD/bench/accuracy_bench" forces "${SETTINGS[@]}" > "$OUT/forces.csv" ;;
    energy) "$BUILD/bench/accuracy_bench" energy "${SETTINGS[@]}" > "$OUT/energy.csv" ;;
    observables) "$BUILD/bench/accuracy_bench" observables "${SETTINGS[@]}" > "$OUT/observables.csv" ;;
    speed)
      # Steps/s of the main case (N = 2291, 300 G) from a settled state, interleaved so that
      # drifts of the machine touch every setting alike; median of RUNS.
      echo "setting,threads,steps_per_s" > "$OUT/speed.csv"
      for run in $(seq "${RUNS:-3}"); do
        for s in "${SETTINGS[@]}"; do
          name=${s%%|*}; sets=()
          [[ "$s" == *"|"* ]] && IFS='|' read -ra sets <<< "${s#*|}"
          for th in 1 2; do
            sps=$("$BUILD/bench/main_case_bench" $th 3000 3000 - 0.0005 "${sets[@]}" | awk '{print $9}')
            echo "$name,$th,$sps" >> "$OUT/speed.csv"
          done
        done
      done ;;
  esac
done
/usr/bin/python3 tools/accuracy_report.py "$OUT" docs/accuracy.md docs/img/accuracy.png
