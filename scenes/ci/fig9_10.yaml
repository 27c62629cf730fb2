# Reduced Figs. 9-10: the idealized system of scenes/fig9_10.yaml (N = 672, periodic,
# h = 2.0 mm, 300 G), 0.5 s instead of 10 s, sampled over the last 0.25 s.
init: {kind: idealized, n_x: 14, n_y: 8, phi: 0.5}
cell: {h: 2.0 mm}
field: {b: 300 G}
run: {duration: 0.5 s}
output: {snapshot_interval: 0, observables_interval: 5 ms}
analysis: {theta: true, g_rho: true, structure: true, window: 0.25 s, interval: 0.025 s}
