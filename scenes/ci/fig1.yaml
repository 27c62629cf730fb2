# Reduced Fig. 1 for CI and tools/reproduce.sh --reduced: the main case's phi = 0.5 at
# h = 1.8 mm in a 20 mm x 20 mm cell (N = 255), 0 -> 300 G in 0.5 s, held 0.5 s.
# Buckled chains already form; the views are rendered from snapshots/final.xyz.
cell: {lx: 20 mm, ly: 20 mm, h: 1.8 mm}
init: {n: 255}
field: {ramp: {rate: 600 G/s, to: 300 G}}
run: {duration: 1 s}
output: {snapshot_interval: 0, observables_interval: 5 ms}
analysis: {structure: true, window: 0.3 s, interval: 0.05 s}
