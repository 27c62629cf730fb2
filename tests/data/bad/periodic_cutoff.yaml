# Periodic sides need r_c + skin below half the box.
cell: {lx: 15 mm, ly: 15 mm, periodic: true}
init: {n: 50}
field: {b: 300 G}
magnetic: {cutoff: 10 mm}
