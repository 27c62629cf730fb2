# Reduced Fig. 4: phi = 0.194 in 45 mm x 45 mm (N = 500), 1 s, epsilon over the last 0.5 s;
# the same three fields as scenes/fig4.yaml (--set field.b=30G | 100G | 300G).
cell: {lx: 45 mm, ly: 45 mm, h: 1.5 mm}
init: {n: 500}
field: {b: 100 G}
run: {duration: 1 s}
output: {snapshot_interval: 0, observables_interval: 5 ms}
analysis: {velocity_pdf: true, velocity_central: true, window: 0.5 s, velocity_interval: 5 ms}
