# Fig. 3 (Sec. II B, calibration): one bead in a 90 mm x 90 mm cell, h = 1.5 mm, B = 0,
# f = 300 Hz, Gamma = 2.23, the model's (e_s, alpha) (default (0.875, 0.064); the printed
# (0.7, 0.044) with --set contact.calibration=printed: the same width): PDFs of v_x and v_y with a Gaussian
# fit (velocity_pdf.csv; sigma and kurtosis in summary.json).  Velocities are sampled every
# 1 ms over the whole run after the first second, from the one bead wherever it is (the
# paper measures far from the walls; in 90 mm the bead rarely meets one).
# Reduced variant: scenes/ci/fig3.yaml.
cell: {lx: 90 mm, ly: 90 mm, h: 1.5 mm}
init: {n: 1}
field: {b: 0 G}
run: {duration: 101 s}
output: {snapshot_interval: 0, observables_interval: 0.1 s, checkpoint_interval: 0}
analysis: {velocity_pdf: true, window: 100 s, velocity_interval: 1 ms, velocity_bin: 2 mm/s, velocity_max: 0.3 m/s}
