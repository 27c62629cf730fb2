# A sweep with bad values: every problem is reported at its value, and nothing is run.
cell: {lx: 12 mm, ly: 12 mm}
init: {n: 60}
run: {duration: 0.03 s}
sweep:
  cell.h: [1.8 mm, 0.5 mm, 3 kg]
  run.seed: [1, 2]
  contact.k_nn: [100, 200]
