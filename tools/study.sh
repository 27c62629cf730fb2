#!/bin/bash
# The fidelity study of docs/fidelity.md: which reading of the paper's model (Sec. II), or
# which point of the curve of equal Fig. 3 width, gives its buckled labyrinth.  Every reading
# is a set of scene keys (the README's contact.* keys, or the field and duration); each is run
# on the single bead of Fig. 3 (scenes/study/fig3_seeds.yaml, 4 seeds) and on the 30 mm patch
# under the paper's ramp (scenes/study/patch.yaml, 3 seeds, the heights of --heights or those
# of the scene), two sweeps side by side with one thread each; then tools/study_table.py
# prints the means over seeds with their standard errors.
#
#   tools/study.sh [--bin PATH] [--out DIR] [--stage fig3|patch|all] [--heights "1.6mm 1.8mm"]
#                  [READING...]
#
# READING names rows of the table below (all of them when none is given).  A sweep folder
# that exists is resumed (`--resume`), so a stopped study goes on where it was.  The patch
# sweeps go to OUT/patch_<heights>/READING (OUT/patch/READING without --heights).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/magbeads; out=runs/study; stage=all; heights=""
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    --stage) stage="$2"; shift ;;
    --heights) heights="$2"; shift ;;
    -*) echo "usage: tools/study.sh [--bin PATH] [--out DIR] [--stage fig3|patch|all] [--heights H...] [READING...]" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done
[ -x "$bin" ] || { echo "study: no magbeads binary at $bin (build first, or --bin)" >&2; exit 2; }

# name | stages | scene keys (--set arguments, separated by ";").  The curve_* rows lie on the
# curve of equal Fig. 3 width through the paper's (e_s, alpha) = (0.7, 0.044): alpha* is read
# off scenes/study/fig3_grid.yaml by tools/equal_width.py.  The last rows change the protocol,
# not the model: a longer hold at 300 G, and the ramp rate (a 10 ms ramp is the quench), with
# the paper's (e_s, alpha) and with the calibration es088 (the curve's point at e_s = 0.88).
es088="contact.e_floor=0.88;contact.floor_tilt_max=0.061"
readings() {
  cat <<EOF
paper|fig3 patch|
vertical|fig3 patch|contact.floor_damping=vertical
relative|fig3 patch|contact.floor_damping=relative
pair_mass|fig3 patch|contact.wall_mass=pair
tilt_angle|fig3 patch|contact.floor_tilt=angle
gamma_literal|fig3 patch|contact.gamma_n=4.19e-6
lid_frictionless|fig3 patch|contact.lid_friction=false
curve_0.8|fig3 patch|contact.e_floor=0.8;contact.floor_tilt_max=0.036
curve_0.85|fig3 patch|contact.e_floor=0.85;contact.floor_tilt_max=0.033
curve_0.87|fig3 patch|contact.e_floor=0.87;contact.floor_tilt_max=0.047
curve_0.88|fig3 patch|$es088
curve_0.9|fig3 patch|contact.e_floor=0.9;contact.floor_tilt_max=0.087
curve_0.95|fig3 patch|contact.e_floor=0.95;contact.floor_tilt_max=0.107
curve_0.85_lid_frictionless|fig3|contact.e_floor=0.85;contact.floor_tilt_max=0.033;contact.lid_friction=false
curve_0.88_lid_frictionless|fig3|$es088;contact.lid_friction=false
hold_10|patch|run.duration=21 s
ramp_300|patch|field.ramp={rate: 300 G/s, to: 300 G}
quench|patch|field.ramp={rate: 30000 G/s, to: 300 G}
ramp_3|patch|field.ramp={rate: 3 G/s, to: 300 G};run.duration=101 s
es088_hold_10|patch|$es088;run.duration=21 s
es088_ramp_300|patch|$es088;field.ramp={rate: 300 G/s, to: 300 G}
es088_quench|patch|$es088;field.ramp={rate: 30000 G/s, to: 300 G}
es088_ramp_3|patch|$es088;field.ramp={rate: 3 G/s, to: 300 G};run.duration=101 s
EOF
}

want() {  # is reading $1 asked for?
  [ ${#names[@]} = 0 ] && return 0
  local n
  for n in "${names[@]}"; do [ "$n" = "$1" ] && return 0; done
  return 1
}
names=("$@")

jobs_run() {  # runs the commands on stdin two at a time
  xargs -d '\n' -P 2 -I{} bash -c '{}'
}

resume() {  # --resume for a sweep folder that an earlier call started
  [ -d "$1" ] && echo " --resume"
  return 0
}

# The patch stage's folder names its heights, so that a second call with other heights starts
# sweeps of its own instead of resuming (and being refused by) the first call's.
pdir=$out/patch
[ -n "$heights" ] && pdir=$out/patch_$(echo $heights | tr ' ' '_')

cmds=()
while IFS='|' read -r name stages keys; do
  want "$name" || continue
  sets=""
  IFS=';' read -r -a kv <<< "$keys"
  for k in "${kv[@]}"; do sets="$sets --set '$k'"; done
  if { [ "$stage" = fig3 ] || [ "$stage" = all ]; } && [[ " $stages " == *" fig3 "* ]]; then
    cmds+=("$bin sweep scenes/study/fig3_seeds.yaml -o $out/fig3/$name --threads 1$(resume $out/fig3/$name)$sets > $out/logs/fig3_$name.log 2>&1 || true")
  fi
  if { [ "$stage" = patch ] || [ "$stage" = all ]; } && [[ " $stages " == *" patch "* ]]; then
    hs=""
    [ -n "$heights" ] && hs=" --set 'sweep.cell.h=[$(echo $heights | sed 's/ /, /g')]'"
    cmds+=("$bin sweep scenes/study/patch.yaml -o $pdir/$name --threads 1$(resume $pdir/$name)$sets$hs > $out/logs/$(basename $pdir)_$name.log 2>&1 || true")
  fi
done < <(readings)
mkdir -p "$out/logs"
printf '%s\n' "${cmds[@]}" | jobs_run

for s in $out/fig3 $pdir; do
  dirs=()
  while IFS='|' read -r name stages keys; do
    want "$name" && [ -f "$s/$name/sweep.json" ] && dirs+=("--label" "$name=$s/$name")
  done < <(readings)
  [ ${#dirs[@]} -gt 0 ] && { echo "== $s"; python3 tools/study_table.py "${dirs[@]}"; }
done
