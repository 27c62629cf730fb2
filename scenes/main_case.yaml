# The paper's main case (Sec. III, Figs. 5-8 at h = 1.8 mm): N = 2291 beads in
# 60 mm x 60 mm (phi = 0.5), the field ramped from 0 to 300 G at 30 G/s for
# 10 s, then held for 10 s.  Every other value is the paper's default.
cell: {h: 1.8 mm}
field: {ramp: {rate: 30 G/s, to: 300 G}}
run: {duration: 20 s}
