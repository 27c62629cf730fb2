// Whole-run benchmark of the paper's main case (N = 2291, 60 mm x 60 mm,
// h = 1.8 mm, B = 300 G, r_c = 10 mm, dt = 1e-5 s): steps per second.
//
//   main_case_bench [threads] [settle_steps] [timed_steps] [start.xyz|-] [skin_m]
//
// Starts from start.xyz (for example LAMMPS's start.data converted by
// bench/lammps_to_xyz.py, so both codes time the same patterned state), or
// from a random state settled under the field for settle_steps, then times
// timed_steps steps.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/init.hpp"
#include "sim/world.hpp"

int main(int argc, char** argv) {
  using namespace magbeads::sim;
  const int threads = argc > 1 ? std::atoi(argv[1]) : 0;
  const long settle = argc > 2 ? std::atol(argv[2]) : 5000;
  const long timed = argc > 3 ? std::atol(argv[3]) : 3000;
  Params p;  // the paper's defaults: N = 2291, 60 x 60 mm, h = 1.8 mm, r_c = 10 mm, dt = 1e-5 s
  p.field.points = {{0.0, 0.03}};  // B = 300 G throughout
  p.run.threads = threads;
  if (argc > 5) p.neighbour.skin = std::atof(argv[5]);
  if (argc > 4 && std::string(argv[4]) != "-") {
    p.init.kind = InitParams::Kind::file;
    p.init.file = argv[4];
  }
  World w(p, make_initial_state(p));
  StepStatus st = w.advance(settle);
  if (!st.ok()) { std::fprintf(stderr, "%s\n", st.message.c_str()); return 3; }
  const auto r0 = w.rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  st = w.advance(timed);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!st.ok()) { std::fprintf(stderr, "%s\n", st.message.c_str()); return 3; }
  std::printf("threads %d  steps %ld  wall %.3f s  steps/s %.1f  cluster-pair evaluations %zu  "
              "rebuilds %lld  contacts %d\n",
              w.threads(), timed, sec, timed / sec, w.magnetic_clusters().evaluated_pairs(),
              static_cast<long long>(w.rebuilds() - r0), w.stats().contacts);
  return 0;
}
