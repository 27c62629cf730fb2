# Pinned: periodic sides (minimum image), a constant 300 G, h = 2.0 mm.
# 200 beads in 16 mm x 16 mm, 0.2 s.
cell: {lx: 16 mm, ly: 16 mm, h: 2.0 mm, periodic: true}
init: {n: 200, speed: 0.05 m/s}
field: {points: [[0 s, 300 G]]}
run: {duration: 0.2 s, threads: 1}
output: {observables_interval: 1 ms, snapshot_interval: 0}
