# The paper's main case (Sec. III, Figs. 5-8 at h = 1.8 mm): N = 2291 beads in
# 60 mm x 60 mm (phi = 0.5), the field ramped from 0 to 300 G at 30 G/s for
# 10 s, then held for 10 s.  Every other value is the paper's default.
# With the paper's stated e_s = 0.7, alpha = 0.044 this ramp buckles h/a = 1.6-1.8 into stars
# (one lid bead on three floor beads), not the paper's labyrinth; the calibration es088,
# --set contact.e_floor=0.88 --set contact.floor_tilt_max=0.061 (as scenes/study/fig5_8_es088.yaml),
# keeps Fig. 3's width and gives the labyrinth of chains (docs/fidelity.md).
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
