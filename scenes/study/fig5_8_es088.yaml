# Fidelity study, stage C: the full main case of Figs. 5-8 (scenes/fig5_8.yaml: N = 2291 in
# 60 mm x 60 mm, B ramped 0 -> 300 G at 30 G/s, then 10 s at 300 G, window the last 2 s)
# with the sandpaper calibration es088 (e_s = 0.88, alpha = 0.061: a point of the curve of
# equal Fig. 3 width, docs/fidelity.md), three seeds per height.  About 4-8 min a run on one
# core; two sweeps side by side split the heights:
#   magbeads sweep scenes/study/fig5_8_es088.yaml -o runs/study/full_a --threads 1 --set 'sweep.cell.h=[1.8 mm]'
#   magbeads sweep scenes/study/fig5_8_es088.yaml -o runs/study/full_b --threads 1 --set 'sweep.cell.h=[2.0 mm]'
contact: {e_floor: 0.88, floor_tilt_max: 0.061}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
output: {snapshot_interval: 0}
analysis: {structure: true, g_rho: true, window: 2 s, interval: 0.1 s}
sweep:
  cell.h: [1.6 mm, 1.7 mm, 1.8 mm, 2.0 mm]
  run.seed: [1, 2, 3]
