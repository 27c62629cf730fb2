# The default scene: a 30 mm x 30 mm patch of the paper's main case (phi = 0.5,
# h = 1.8 mm, Sec. III) with the field ramped to 300 G in 1 s and held for 1 s.
# Chains of beads touching floor and lid alternately (Fig. 1b) form within the run.
# Films a top view and a side view (30 frames per simulated second); about 25 s on 2 cores.
cell: {lx: 30 mm, ly: 30 mm, h: 1.8 mm}
init: {n: 573}
field: {points: [[0 s, 0 G], [1 s, 300 G]]}
run: {duration: 2 s}
output:
  observables_interval: 10 ms
  snapshot_interval: 0.5 s
  views:
    - {name: top, view: top, width: 720, height: 720, overlay: "t = {t} s   B = {B} G", colorbar: true, scalebar: true}
    - {name: side, view: side, width: 960, height: 160, slab: [14 mm, 16 mm]}
