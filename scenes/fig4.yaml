# Fig. 4 (Sec. III): N = 2000 beads in 90 mm x 90 mm (phi = 0.194), the field switched on
# at t = 0 and the cell vibrated for 10 s; epsilon = E_m / E_k over the last 2 s (Eq. 7-8)
# is in summary.json (last_2s.epsilon).  The paper does not give its three fields; we take
#   gas / clusters:   --set field.b=30G
#   quasi-elastic:    --set field.b=100G   (this file's default)
#   crystal:          --set field.b=300G
# and report the epsilon each reaches.  Reduced variant: scenes/ci/fig4.yaml.
cell: {lx: 90 mm, ly: 90 mm, h: 1.5 mm}
init: {n: 2000}
field: {b: 100 G}
run: {duration: 10 s}
output: {snapshot_interval: 0}
analysis: {velocity_pdf: true, velocity_central: true, window: 2 s, velocity_interval: 5 ms}
