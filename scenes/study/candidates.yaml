# Choosing the default calibration (docs/fidelity.md, section 6): the 30 mm x 30 mm patch of
# the main case (N = 573, phi = 0.5, side walls; as scenes/study/patch.yaml) under the
# paper's ramp (30 G/s to 300 G), then 1 s at 300 G; the structure over that last second,
# every 0.1 s.  Four heights, three seeds, about 30 s a run on one core.  One sweep per
# candidate (e_s, alpha), given with --set, for instance
#   magbeads sweep scenes/study/candidates.yaml -o runs/study/cand_C2 --threads 1 --set contact.e_floor=0.87 --set contact.floor_tilt_max=0.047
# and the edge and ramp-rate checks at h = 1.8 mm as in the header of tools/choose_calibration.py.
cell: {lx: 30 mm, ly: 30 mm}
init: {n: 573}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 11 s}
output: {snapshot_interval: 0, observables_interval: 10 ms}
analysis: {structure: true, g_rho: true, window: 1 s, interval: 0.1 s}
sweep:
  cell.h: [1.6 mm, 1.7 mm, 1.8 mm, 2.0 mm]
  run.seed: [1, 2, 3]
