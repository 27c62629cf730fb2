# Pinned: side walls, no field, the sandpaper floor at the paper's e_s and alpha.
# 120 beads in 12 mm x 12 mm, 0.2 s (20,000 steps): contacts, sandpaper draws and side walls.
cell: {lx: 12 mm, ly: 12 mm, h: 1.8 mm}
init: {n: 120, speed: 0.05 m/s}
field: {points: [[0 s, 0 G]]}
run: {duration: 0.2 s, threads: 1}
output: {observables_interval: 1 ms, snapshot_interval: 0}
