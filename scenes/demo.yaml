# The default scene: a 30 mm x 30 mm patch of the paper's main case (phi = 0.5,
# h = 1.8 mm, Sec. III) with the field ramped to 300 G in 1 s and held for 1 s.
# With the model's default calibration the beads end in chains touching floor and lid in
# turn (Fig. 1b): `magbeads analyze OUT/snapshots/final.xyz --scene scenes/demo.yaml` gives a
# lid fraction of 0.34 and g(rho)'s second peak at 1.97 d_rho (2 d_rho for chains, 1.73 for the
# stars that the printed calibration, --set contact.calibration=printed, leaves).
# Films a top view and a side view (30 frames per simulated second).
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
