# Reduced Figs. 5-8: phi = 0.5 in 20 mm x 20 mm (N = 255), 0 -> 300 G in 0.5 s, held 0.5 s,
# structure and g(rho) every 0.05 s over the last 0.3 s; heights as in scenes/fig5_8.yaml
# (--set cell.h=...).  The crystal, the buckled chains with d_z on Eq. 9 and the rise of
# N_c already show; the labyrinths of the 20-s runs do not have time to grow.
cell: {lx: 20 mm, ly: 20 mm, h: 1.8 mm}
init: {n: 255}
field: {ramp: {rate: 600 G/s, to: 300 G}}
run: {duration: 1 s}
output: {snapshot_interval: 0, observables_interval: 5 ms}
analysis: {structure: true, g_rho: true, window: 0.3 s, interval: 0.05 s, g_rho_max: 6 mm}
