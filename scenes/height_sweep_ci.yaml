# A reduced height sweep for CI: height_sweep.yaml's phi = 0.5 in a 20 mm x 20 mm cell
# (N = 255), three heights h/a = 1.2, 1.6, 2.0, the field ramped from 0 to 300 G in 0.5 s
# and held for 0.5 s.  Short, but the three phases already show (one seed, the model's
# defaults, OUT/sweep.csv): the crystal at h/a = 1.2
# (N_c = 1), buckled chains at 1.6 (lid fraction 0.35, g(rho)'s second peak at 1.96 d_rho,
# N_c = 4.5) and upright triangles at 2.0 (86 % of the beads, N_c = 2.5).
cell: {lx: 20 mm, ly: 20 mm}
init: {n: 255}
field: {ramp: {rate: 600 G/s, to: 300 G}}
run: {duration: 1 s}
output: {observables_interval: 5 ms, snapshot_interval: 0}
sweep:
  cell.h: [1.2 mm, 1.6 mm, 2.0 mm]
