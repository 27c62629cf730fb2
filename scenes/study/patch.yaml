# Fidelity study, stage B: a 30 mm x 30 mm patch of the main case (N = 573, phi = 0.5, side
# walls) under the paper's protocol up to the end of the ramp: B from 0 to 300 G at 30 G/s
# (10 s), then 1 s at 300 G.  The structure is frozen by then: the paper's further 9 s at
# 300 G change neither the lid fraction nor N_c within the seeds' errors (the hold_10 rows of
# tools/study.sh).  Over the last second, every 0.1 s: the stars-and-chains measures, N_c,
# d_z, d_rho and g(rho) with its peaks.  Three heights, three seeds: tools/study.sh runs it
# once per reading of the model, and tools/study_table.py gives the mean over the seeds with
# its standard error.
cell: {lx: 30 mm, ly: 30 mm}
init: {n: 573}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 11 s}
output: {snapshot_interval: 0, observables_interval: 10 ms}
analysis: {structure: true, g_rho: true, window: 1 s, interval: 0.1 s}
sweep:
  cell.h: [1.6 mm, 1.8 mm, 2.0 mm]
  run.seed: [1, 2, 3]
