# Pinned: the paper's numerics (direct dipole sum every step, 10 mm cutoff, no tail) at
# 200 G on side walls, h = 1.6 mm; 200 beads in 16 mm x 16 mm, 0.1 s.
cell: {lx: 16 mm, ly: 16 mm, h: 1.6 mm}
init: {n: 200, speed: 0.05 m/s}
field: {points: [[0 s, 200 G]]}
magnetic: {far_every: 1, cutoff: 10 mm, tail: none}
run: {duration: 0.1 s, threads: 1}
output: {observables_interval: 1 ms, snapshot_interval: 0}
