# A movie of the field ramp: a 30 mm x 30 mm patch of the main case (phi = 0.5,
# h = 1.8 mm) filmed from above while B rises from 0 to 300 G at the paper's
# 30 G/s (Sec. III), then held for 2 s; the current time and field are shown.
# 12 s of simulated time, 30 frames per simulated second: a few minutes on 2 cores.
cell: {lx: 30 mm, ly: 30 mm, h: 1.8 mm}
init: {n: 573}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 12 s}
output:
  snapshot_interval: 1 s
  views:
    - {name: ramp_top, view: top, width: 1080, height: 1080, overlay: "t = {t} s   B = {B} G",
       colorbar: true, scalebar: true}
