# The paper's main case (Sec. III, Figs. 5-8 at h = 1.8 mm): N = 2291 beads in
# 60 mm x 60 mm (phi = 0.5), the field ramped from 0 to 300 G at 30 G/s for
# 10 s, then held for 10 s.  Every other value is the model's default.
# The sandpaper's (e_s, alpha) is the model's default calibration, (0.875, 0.064) on the chain
# branch of Fig. 3's equal-width curve, which gives the paper's labyrinth of chains at
# h/a = 1.6-1.8; the paper's printed (0.7, 0.044) buckles this ramp into four-bead stars
# instead: --set contact.calibration=printed (docs/fidelity.md, sections 6-7).
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
