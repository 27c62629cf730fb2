# A figure panel: one snapshot seen from the top and from the side, each with its label.
#
#   magbeads panel examples/panel/top_and_side.yaml     # writes examples/panel/top_and_side.png
#
# Paths are relative to this file.  snapshot.xyz: 120 beads in a 16 mm x 16 mm cell, h = 1.8 mm,
# after 1 s with the field at 300 G (tests/data/scenes/tiny.yaml with cell.lx = cell.ly = 16 mm,
# init.n = 120, run.duration = 1 s).  A panel's view takes the keys of a scene's view (README,
# "Views"); lengths carry units.
output: top_and_side.png
columns: 1          # one panel per row: the top view above the side view
padding: 8          # [px] around and between the panels
font_size: 16       # [px] of the labels
panels:
  - snapshot: snapshot.xyz
    view: {view: top, width: 480, height: 420, color_by: height, colorbar: true, scalebar: true,
           overlay: "t = {t} s   B = {B} G"}
    label: "(a) top view, coloured by height above the cell bottom"
  - snapshot: snapshot.xyz
    view: {view: side, side_axis: y, width: 480, height: 120, color_by: height, slab: [6 mm, 10 mm],
           scalebar: true}
    label: "(b) side view of the band 6 mm < y < 10 mm"
