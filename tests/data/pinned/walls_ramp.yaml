# Pinned: side walls, the field ramped 0 -> 300 G within the run (near/far split, tail, sort).
# 200 beads in 16 mm x 16 mm at h = 1.8 mm, 0.2 s.
cell: {lx: 16 mm, ly: 16 mm, h: 1.8 mm}
init: {n: 200, speed: 0.05 m/s}
field: {points: [[0 s, 0 G], [0.15 s, 300 G]]}
run: {duration: 0.2 s, threads: 1}
output: {observables_interval: 1 ms, snapshot_interval: 0}
