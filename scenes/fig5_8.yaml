# Figs. 5-8 (Sec. III-IV): N = 2291 in 60 mm x 60 mm (phi = 0.5), B ramped 0 -> 300 G over
# 10 s then held 10 s, one cell height per run: tools/reproduce.sh runs
#   --set cell.h=1.2mm, 1.3mm, ..., 2.0mm and 1.92mm, 1.95mm, 1.98mm   (h/a = 1.2 ... 2.0, the paper's range)
# Over the last 2 s, every 0.1 s: d_z, d_rho (Fig. 6) and N_c (Fig. 7) in structure.csv,
# g(rho) with its spread and the top-bead variant (Fig. 8) in g_rho.csv; Fig. 5's 30 mm x
# 30 mm snapshots, coloured by height, are rendered from snapshots/final.xyz.
# Reduced variant: scenes/ci/fig5_8.yaml.
# With the paper's stated e_s = 0.7, alpha = 0.044 this ramp buckles h/a = 1.6-1.8 into stars
# (one lid bead on three floor beads), not the paper's labyrinth; the calibration es088,
# --set contact.e_floor=0.88 --set contact.floor_tilt_max=0.061 (as scenes/study/fig5_8_es088.yaml),
# keeps Fig. 3's width and gives the labyrinth of chains (docs/fidelity.md).
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
output: {snapshot_interval: 0}
analysis: {structure: true, g_rho: true, window: 2 s, interval: 0.1 s}
