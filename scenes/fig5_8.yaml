# Figs. 5-8 (Sec. III-IV): N = 2291 in 60 mm x 60 mm (phi = 0.5), B ramped 0 -> 300 G over
# 10 s then held 10 s, one cell height per run: tools/reproduce.sh runs
#   --set cell.h=1.2mm, 1.3mm, ..., 2.0mm and 1.92mm, 1.95mm, 1.98mm   (h/a = 1.2 ... 2.0, the paper's range)
# Over the last 2 s, every 0.1 s: d_z, d_rho (Fig. 6) and N_c (Fig. 7) in structure.csv,
# g(rho) with its spread and the top-bead variant (Fig. 8) in g_rho.csv; Fig. 5's 30 mm x
# 30 mm snapshots, coloured by height, are rendered from snapshots/final.xyz.
# Reduced variant: scenes/ci/fig5_8.yaml.
# The sandpaper's (e_s, alpha) is the model's default calibration, (0.875, 0.064) on the chain
# branch of Fig. 3's equal-width curve, which gives the paper's labyrinth of chains at
# h/a = 1.6-1.8; the paper's printed (0.7, 0.044) buckles this ramp into four-bead stars
# instead: --set contact.calibration=printed (docs/fidelity.md, sections 6-7).
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
output: {snapshot_interval: 0}
analysis: {structure: true, g_rho: true, window: 2 s, interval: 0.1 s}
