# tiny.yaml run for 1 s with every observable of analysis: over its last 0.5 s, for the
# kill-and-resume tests of runs with analysis (snapshots every 0.25 s: snap_000002.xyz is
# written as the window opens, so a test can kill relative to it).
cell: {lx: 12 mm, ly: 12 mm, h: 1.8 mm}
init: {n: 60}
field: {points: [[0 s, 0 G], [0.01 s, 300 G]]}
run: {duration: 1 s, seed: 7}
output: {observables_interval: 1 ms, snapshot_interval: 0.25 s, checkpoint_interval: 1 ms}
analysis:
  window: 0.5 s
  interval: 20 ms
  velocity_pdf: true
  velocity_interval: 1 ms
  structure: true
  g_rho: true
  theta: true
