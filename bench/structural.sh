#!/usr/bin/env bash
# Structural error against run time on the paper's own protocol (docs/accuracy.md, "The
# structure under the paper's protocol"): for each numerics setting below, the 30 mm patch of
# the main case (scenes/study/candidates.yaml: the paper's ramp to 300 G at 30 G/s, then 1 s
# at 300 G) at h/a = 1.6, 1.8 and 2.0, three seeds, and the single bead of Fig. 3
# (scenes/study/fig3_seeds.yaml, four seeds) for the settings that touch it (dt); then
# tools/structural_report.py writes the table and plot of docs/accuracy.md.
#
#   bash bench/structural.sh [OUTDIR]            # about 60 core-minutes: ~30 min on 2 cores
#   SETTINGS_ONLY="ref dt2e-5" bash bench/structural.sh D   # only some settings
#
# Two sweeps run side by side, one thread each (the fastest use of 2 cores); a sweep folder
# that exists is resumed, so a stopped study goes on where it was.  Every setting names its
# knobs explicitly, so the table keeps its meaning when the defaults change.  The model (the
# calibration e_s, alpha) is the model's default; CAL="contact.e_floor=0.7;..." runs another.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release/magbeads}
OUT=${1:-runs/structural}
CAL=${CAL:-}
mkdir -p "$OUT"
# name | knobs (--set arguments separated by ";") | fig3: whether the single bead is run too
SETTINGS=(
  "ref|run.dt=1e-5s;magnetic.far_every=1;magnetic.cutoff=10mm;magnetic.tail=none|fig3"
  "dt1e-5|run.dt=1e-5s|"
  "dt1.5e-5|run.dt=1.5e-5s|fig3"
  "dt2e-5|run.dt=2e-5s|fig3"
  "dt2.5e-5|run.dt=2.5e-5s|fig3"
  "dt3e-5|run.dt=3e-5s|fig3"
  "dt1e-5_m10|run.dt=1e-5s;magnetic.near_every=10|"
  "dt1e-5_rc5|run.dt=1e-5s;magnetic.cutoff=5mm|"
  "dt2e-5_m5|run.dt=2e-5s;magnetic.near_every=5|"
  "dt2e-5_rc10|run.dt=2e-5s;magnetic.cutoff=10mm|"
)
sets() {  # the --set arguments of "a;b;c" plus the calibration
  local IFS=';' k
  for k in $1 $CAL; do [ -n "$k" ] && printf -- '--set\n%s\n' "$k"; done
  return 0
}
cmds=()
for s in "${SETTINGS[@]}"; do
  IFS='|' read -r name knobs fig3 <<< "$s"
  if [ -n "${SETTINGS_ONLY:-}" ] && ! [[ " $SETTINGS_ONLY " == *" $name "* ]]; then continue; fi
  mapfile -t args < <(sets "$knobs")
  q=$(printf ' %q' "${args[@]}")
  for kind in patch fig3; do
    [ $kind = fig3 ] && [ -z "$fig3" ] && continue
    scene=scenes/study/candidates.yaml; extra="--set 'sweep.cell.h=[1.6 mm, 1.8 mm, 2.0 mm]'"
    [ $kind = fig3 ] && scene=scenes/study/fig3_seeds.yaml && extra=""
    dir="$OUT/$kind/$name"
    resume=""; [ -d "$dir" ] && resume=" --resume"
    cmds+=("$BIN sweep $scene -o $dir --threads 1$q $extra$resume > $dir.log 2>&1 || echo 'structural: $dir failed, see $dir.log' >&2")
  done
done
mkdir -p "$OUT/patch" "$OUT/fig3"
printf '%s\n' "${cmds[@]}" | xargs -d "\n" -P "${JOBS:-2}" -I{} bash -c "{}"
[ -n "${NO_REPORT:-}" ] || /usr/bin/python3 tools/structural_report.py "$OUT" docs/accuracy.md docs/img/accuracy_structure.png ${DEFAULT_SETTING:+--default "$DEFAULT_SETTING"}
