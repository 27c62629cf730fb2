# Choosing the default calibration (docs/fidelity.md, section 6): the single bead of Fig. 3
# (scenes/fig3.yaml: 90 mm x 90 mm, h = 1.5 mm, B = 0) at the candidate points of the
# equal-width curve's chain branch and around them, four seeds each; tools/equal_width.py
# reads alpha*(e_s) off them, tools/study_table.py gives sigma and the kurtosis.  About 4 s a
# run on one core.  The candidates' rows:
#   magbeads sweep scenes/study/candidates_fig3.yaml -o runs/study/cand_fig3_086 --threads 1 --set 'sweep.contact.e_floor=[0.86]' --set 'sweep.contact.floor_tilt_max=[0.03, 0.036, 0.04, 0.044]'
#   magbeads sweep scenes/study/candidates_fig3.yaml -o runs/study/cand_fig3_0875 --threads 1 --set 'sweep.contact.e_floor=[0.875]' --set 'sweep.contact.floor_tilt_max=[0.047, 0.054, 0.061]'
#   magbeads sweep scenes/study/candidates_fig3.yaml -o runs/study/cand_fig3_087 --threads 1 --set 'sweep.contact.e_floor=[0.87]' --set 'sweep.contact.floor_tilt_max=[0.047]'
#   magbeads sweep scenes/study/candidates_fig3.yaml -o runs/study/cand_fig3_088 --threads 1 --set 'sweep.contact.e_floor=[0.88]' --set 'sweep.contact.floor_tilt_max=[0.061]'
cell: {lx: 90 mm, ly: 90 mm, h: 1.5 mm}
init: {n: 1}
field: {b: 0 G}
run: {duration: 101 s}
output: {snapshot_interval: 0, observables_interval: 0.1 s, checkpoint_interval: 0}
analysis: {velocity_pdf: true, window: 100 s, velocity_interval: 1 ms, velocity_bin: 2 mm/s, velocity_max: 0.3 m/s}
sweep:
  contact.e_floor: [0.87]
  contact.floor_tilt_max: [0.047]
  run.seed: [1, 2, 3, 4]
