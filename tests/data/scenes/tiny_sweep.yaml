# tiny.yaml as a sweep: two heights x two seeds, four variants of about 0.1 s each.
cell: {lx: 12 mm, ly: 12 mm}
init: {n: 60}
field: {points: [[0 s, 0 G], [0.01 s, 300 G]]}
run: {duration: 0.03 s}
output: {observables_interval: 1 ms, snapshot_interval: 10 ms}
sweep:
  cell.h: [1.6 mm, 1.8 mm]
  run.seed: [1, 2]
