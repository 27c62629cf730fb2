# Benchmark of the main case at full field (the LAMMPS peer's in.bench_rc10_B300):
# N = 2291, 60 mm x 60 mm, h = 1.8 mm, B = 300 G throughout, r_c = 10 mm, dt = 1e-5 s.
field: {b: 300 G}
run: {duration: 0.05 s}
output: {snapshot_interval: 0}
