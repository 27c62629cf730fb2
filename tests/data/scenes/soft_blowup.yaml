# Fails numerically: contacts far too soft for the dipole attraction, so overlaps grow past
# output.max_overlap and the run must stop with exit code 3.  The stability margins refuse it
# up front (predicted overlap); it runs only with --allow-unstable.
cell: {lx: 12 mm, ly: 12 mm}
init: {n: 60}
contact: {k_n: 0.05}
field: {b: 300 G}
run: {duration: 0.2 s, dt: 1e-5 s}
