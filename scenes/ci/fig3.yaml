# Reduced Fig. 3: as scenes/fig3.yaml (N = 1, 90 mm x 90 mm, h = 1.5 mm, B = 0), 11 s of
# which the last 10 s are sampled (10^4 velocity samples).
cell: {lx: 90 mm, ly: 90 mm, h: 1.5 mm}
init: {n: 1}
field: {b: 0 G}
run: {duration: 11 s}
output: {snapshot_interval: 0, observables_interval: 0.1 s, checkpoint_interval: 0}
analysis: {velocity_pdf: true, window: 10 s, velocity_interval: 1 ms, velocity_bin: 4 mm/s, velocity_max: 0.3 m/s}
