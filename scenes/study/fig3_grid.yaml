# Fidelity study, stage A: the single bead of Fig. 3 (scenes/fig3.yaml: 90 mm x 90 mm,
# h = 1.5 mm, B = 0, f = 300 Hz, Gamma = 2.23) on a grid of the sandpaper's restitution e_s
# and largest tilt alpha (Eq. 6), four seeds each.  Fig. 3's width sigma of the v_x PDF
# falls with e_s and rises with alpha, so it fixes a curve in (e_s, alpha) through the
# paper's (0.7, 0.044), not a point; tools/study_table.py gives sigma and the kurtosis with
# their standard errors between seeds, from which docs/reproduction.md reads alpha*(e_s),
# the alpha of equal width.  144 runs of 101 s, about 4 s each on one core; two sweeps side
# by side split the seeds:
#   magbeads sweep scenes/study/fig3_grid.yaml -o runs/study/fig3_grid_a --threads 1 --set 'sweep.run.seed=[1, 2]'
#   magbeads sweep scenes/study/fig3_grid.yaml -o runs/study/fig3_grid_b --threads 1 --set 'sweep.run.seed=[3, 4]'
# The single bead starts to reach the lid between e_s = 0.85 and 0.88, where sigma drops and
# the kurtosis rises; the rows between were run with
#   magbeads sweep scenes/study/fig3_grid.yaml -o runs/study/fig3_grid_c --threads 1 --set 'sweep.contact.e_floor=[0.85]' --set 'sweep.contact.floor_tilt_max=[0.03, 0.044, 0.06, 0.08]'
#   magbeads sweep scenes/study/fig3_grid.yaml -o runs/study/fig3_grid_e --threads 1 --set 'sweep.contact.e_floor=[0.86, 0.88]' --set 'sweep.contact.floor_tilt_max=[0.044, 0.06, 0.08]'
#   magbeads sweep scenes/study/fig3_grid.yaml -o runs/study/fig3_grid_g --threads 1 --set 'sweep.contact.e_floor=[0.87]' --set 'sweep.contact.floor_tilt_max=[0.03, 0.044, 0.06, 0.08]'
# and tools/equal_width.py runs/study/fig3_grid_* gives the table and alpha*(e_s).
cell: {lx: 90 mm, ly: 90 mm, h: 1.5 mm}
init: {n: 1}
field: {b: 0 G}
run: {duration: 101 s}
output: {snapshot_interval: 0, observables_interval: 0.1 s, checkpoint_interval: 0}
analysis: {velocity_pdf: true, window: 100 s, velocity_interval: 1 ms, velocity_bin: 2 mm/s, velocity_max: 0.3 m/s}
sweep:
  contact.e_floor: [0.5, 0.6, 0.7, 0.8, 0.9, 0.95]
  contact.floor_tilt_max: [0.03, 0.044, 0.06, 0.08, 0.11, 0.15]
  run.seed: [1, 2, 3, 4]
