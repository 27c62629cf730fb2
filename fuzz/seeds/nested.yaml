# Deep flow nesting and odd forms the loader must refuse cleanly.
cell: {h: [[[[[[[[[[1.8 mm]]]]]]]]]]}
field: {ramp: {rate: 30 G/s, to: 300 G, start: 0 s}}
output:
  views:
    - {name: top, view: top, width: 64, height: 64, crop: [0, 0, 10 mm, 10 mm], png: true, mp4: false}
    - {name: side, view: side, side_axis: x, slab: [0, 1 mm], color_by: speed}
init: {kind: file, file: ../data/two_beads.xyz}
run: {dt: 1e-5 s, duration: .inf, seed: 0x10}
contact: {k_n: .nan, e_bead: 1, mu: 0, k_t: 1e6 N s/m}
