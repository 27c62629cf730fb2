# Fig. 1 (Sec. I): top and side views of a confined system of buckled chains.  The paper's
# main case at h = 1.8 mm (N = 2291 in 60 mm x 60 mm, phi = 0.5, 0 -> 300 G in 10 s, held
# 10 s); tools/reproduce.sh renders snapshots/final.xyz from above and from the side
# (`magbeads render ... --view top|side`).  For Fig. 1(a), the crystal, run with
# --set cell.h=1.2mm.  Reduced variant: scenes/ci/fig1.yaml.
# With the paper's stated e_s = 0.7, alpha = 0.044 this ramp buckles h/a = 1.6-1.8 into stars
# (one lid bead on three floor beads), not the paper's labyrinth; the calibration es088,
# --set contact.e_floor=0.88 --set contact.floor_tilt_max=0.061 (as scenes/study/fig5_8_es088.yaml),
# keeps Fig. 3's width and gives the labyrinth of chains (docs/fidelity.md).
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
output: {snapshot_interval: 0}
analysis: {structure: true, window: 2 s, interval: 0.1 s}
