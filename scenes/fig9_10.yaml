# Figs. 9-10 (Sec. V): the idealized system.  Upright triangles whose top beads sit on the
# hexagonal lattice of Eq. 10, n_x = 14, n_y = 8, phi = 0.5: the loader derives
# L_x = n_x s = 32.66 mm, L_y = n_y sqrt(3) s = 32.33 mm, N = 672 (Eq. 11) and periodic
# sides; h = 2.0 mm, B = 300 G from the start, 10 s.  Over the last second (as Fig. 10b):
# wedges' theta and opening angles (theta.csv, wedges.csv), g(rho) (Fig. 8 "idealized"),
# structure.  Fig. 9 colours final.xyz by domain (`magbeads analyze -o`, then
# `render --color domain`).  Other seeds: --set run.seed=2.  Reduced: scenes/ci/fig9_10.yaml.
init: {kind: idealized, n_x: 14, n_y: 8, phi: 0.5}
cell: {h: 2.0 mm}
field: {b: 300 G}
run: {duration: 10 s}
output: {snapshot_interval: 0}
analysis: {theta: true, g_rho: true, structure: true, window: 1 s, interval: 0.05 s}
