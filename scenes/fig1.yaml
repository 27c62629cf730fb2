# Fig. 1 (Sec. I): top and side views of a confined system of buckled chains.  The paper's
# main case at h = 1.8 mm (N = 2291 in 60 mm x 60 mm, phi = 0.5, 0 -> 300 G in 10 s, held
# 10 s); tools/reproduce.sh renders snapshots/final.xyz from above and from the side
# (`magbeads render ... --view top|side`).  For Fig. 1(a), the crystal, run with
# --set cell.h=1.2mm.  Reduced variant: scenes/ci/fig1.yaml.
# The sandpaper's (e_s, alpha) is the model's default calibration, (0.875, 0.064) on the chain
# branch of Fig. 3's equal-width curve, which gives the paper's labyrinth of chains at
# h/a = 1.6-1.8; the paper's printed (0.7, 0.044) buckles this ramp into four-bead stars
# instead: --set contact.calibration=printed (docs/fidelity.md, sections 6-7).
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
output: {snapshot_interval: 0}
analysis: {structure: true, window: 2 s, interval: 0.1 s}
