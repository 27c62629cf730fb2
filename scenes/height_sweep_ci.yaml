# A reduced height sweep for CI: height_sweep.yaml's phi = 0.5 in a 20 mm x 20 mm cell
# (N = 255), three heights h/a = 1.2, 1.6, 2.0, the field ramped from 0 to 300 G in 0.5 s
# and held for 0.5 s.  Short, but the crystal (h/a = 1.2: d_z near 0, N_c = 1) and the
# buckled chains at larger heights (d_z and N_c grow with h) already show.
cell: {lx: 20 mm, ly: 20 mm}
init: {n: 255}
field: {ramp: {rate: 600 G/s, to: 300 G}}
run: {duration: 1 s}
output: {observables_interval: 5 ms, snapshot_interval: 0}
sweep:
  cell.h: [1.2 mm, 1.6 mm, 2.0 mm]
