# The default scene: a 30 mm x 30 mm patch of the paper's main case (phi = 0.5,
# h = 1.8 mm, Sec. III) with the field ramped to 300 G in 1 s and held for 1 s.
# With the model's default calibration the beads end in chains touching floor and lid in
# turn (Fig. 1b): `magbeads analyze OUT/snapshots/final.xyz --scene scenes/demo.yaml` gives a
# lid fraction of 0.34 and g(rho)'s second peak at 1.97 d_rho (2 d_rho for chains, 1.73 for the
# stars that the printed calibration, --set contact.calibration=printed, leaves).
# Films one movie, film.mp4: the top view, a side band across the middle of the cell
# and strip charts of the field and of the fraction of beads at the lid (1/2 for
# zigzag chains, 1/4 for stars), with a cursor at the frame's time.  Each view can
# be filmed on its own too: output.views takes the same view keys (README, "Views").
cell: {lx: 30 mm, ly: 30 mm, h: 1.8 mm}
init: {n: 573}
field: {points: [[0 s, 0 G], [1 s, 300 G]]}
run: {duration: 2 s}
analysis: {structure: true, window: 0 s, interval: 50 ms}
output:
  observables_interval: 10 ms
  snapshot_interval: 0.5 s
  films:
    - name: film
      width: 1280
      height: 720
      columns: 2
      panels:
        - view: {view: top, width: 640, height: 640, overlay: "t = {t} s   B = {B} G", colorbar: true,
                 scalebar: true}
          label: top view, coloured by height
          row_span: 3
        - view: {view: side, width: 600, height: 120, slab: [14 mm, 16 mm], scalebar: true}
          label: side view of the band 14 mm < y < 16 mm
        - chart: {column: B_T, width: 600, height: 220}
          label: field
        - chart: {column: lid_fraction, width: 600, height: 220}
          label: fraction of the beads at the lid
