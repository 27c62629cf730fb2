base: &b {h: 1.8 mm, lx: 30 mm}
cell: *b
cell.h: 2 mm
field.points: [[0 s, 0 G], [1 s, 2000 G], [2 s, 0.2 T]]
magnetic: {chi: 2.98, cutoff: 10 mm}
run: !!map {duration: 1 s}
