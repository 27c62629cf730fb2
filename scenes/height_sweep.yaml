# The paper's height sweep (Figs. 5-8): the main case (Sec. III: N = 2291 beads in
# 60 mm x 60 mm, phi = 0.5, the field ramped from 0 to 300 G at 30 G/s for 10 s, then
# held for 10 s) at nine cell heights h/a = 1.2 ... 2.0 (a = 1 mm).  Every other value is
# the paper's default.  Run it with
#   magbeads sweep scenes/height_sweep.yaml -o runs/height_sweep
#   mpirun -np 9 --bind-to none magbeads sweep scenes/height_sweep.yaml -o runs/height_sweep --threads 2
# (one height per rank); runs/height_sweep/sweep.csv then holds epsilon, d_z, d_rho and
# N_c of every height.  Each variant is a 20 s run of the main case.
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
sweep:
  cell.h: [1.2 mm, 1.3 mm, 1.4 mm, 1.5 mm, 1.6 mm, 1.7 mm, 1.8 mm, 1.9 mm, 2.0 mm]
