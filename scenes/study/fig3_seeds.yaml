# Fidelity study: the single bead of Fig. 3 (scenes/fig3.yaml) with four seeds, 101 s each,
# sampled over the last 100 s.  tools/study.sh runs it once per reading of the model
# (`--set contact.floor_damping=vertical`, ...) and tools/study_table.py gives the mean of
# sigma and the kurtosis over the seeds with their standard errors.
cell: {lx: 90 mm, ly: 90 mm, h: 1.5 mm}
init: {n: 1}
field: {b: 0 G}
run: {duration: 101 s}
output: {snapshot_interval: 0, observables_interval: 0.1 s, checkpoint_interval: 0}
analysis: {velocity_pdf: true, window: 100 s, velocity_interval: 1 ms, velocity_bin: 2 mm/s, velocity_max: 0.3 m/s}
sweep:
  run.seed: [1, 2, 3, 4]
