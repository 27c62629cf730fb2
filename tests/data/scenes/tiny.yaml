# A tiny magnetised, vibrated system for CLI and regression tests (about a second to run).
cell: {lx: 12 mm, ly: 12 mm, h: 1.8 mm}
init: {n: 60}
field: {points: [[0 s, 0 G], [0.01 s, 300 G]]}
run: {duration: 0.03 s, seed: 7}
output: {observables_interval: 1 ms, snapshot_interval: 10 ms}
