// Whole-run benchmark of the paper's main case (N = 2291, 60 mm x 60 mm,
// h = 1.8 mm, B = 300 G, dt = 1e-5 s) with the default numerics (the pair sum to
// r_c = magnetic.cutoff, 6 mm, and the mean-field tail beyond it): steps per second.
//
//   main_case_bench [threads] [settle_steps] [timed_steps] [start.xyz|-] [skin_m] [key=value]...
//
// key=value arguments override scene keys as `magbeads run --set` does (for example
// magnetic.far_every=10), so every accuracy knob can be timed on the same case.
//
// Starts from start.xyz (for example LAMMPS's start.data converted by
// bench/lammps_to_xyz.py, so both codes time the same patterned state), or
// from a random state settled under the field for settle_steps, then times
// timed_steps steps.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <vector>

#include "bench/proc.hpp"
#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/world.hpp"

int main(int argc, char** argv) {
  using namespace magbeads::sim;
  std::vector<std::string> pos, sets;
  for (int i = 1; i < argc; ++i) (std::string(argv[i]).find('=') != std::string::npos ? sets : pos).push_back(argv[i]);
  const int threads = pos.size() > 0 ? std::atoi(pos[0].c_str()) : 0;
  const long settle = pos.size() > 1 ? std::atol(pos[1].c_str()) : 5000;
  const long timed = pos.size() > 2 ? std::atol(pos[2].c_str()) : 3000;
  Params p;  // the defaults: N = 2291, 60 x 60 mm, h = 1.8 mm, r_c = 6 mm with the tail, dt = 1e-5 s
  try {
    LoadOptions opt;
    opt.allow_unstable = true;  // a benchmark times settings the margins refuse too (far_every = 50)
    p = load_scene_text("field: {b: 300 G}\n", "main_case_bench", sets, opt);  // B = 300 G throughout
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  p.run.threads = threads;
  if (pos.size() > 4) p.neighbour.skin = std::atof(pos[4].c_str());
  if (pos.size() > 3 && pos[3] != "-") {
    p.init.kind = InitParams::Kind::file;
    p.init.file = pos[3];
  }
  World w(p, make_initial_state(p));
  StepStatus st = w.advance(settle);
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    return 3;
  }
  const auto r0 = w.rebuilds(), f0 = w.far_rebuilds();
  // CPU time of the process as well: with one thread on a shared machine, steps per CPU
  // second is the cost that other jobs do not change much (wall time they do).
  const double c0 = magbeads::bench::cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  st = w.advance(timed);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = magbeads::bench::cpu_seconds() - c0;
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    return 3;
  }
  std::printf(
      "threads %d  steps %ld  wall %.3f s  steps/s %.1f  cluster-pair evaluations %zu (near list pairs %zu)  "
      "rebuilds %lld  contacts %d  cpu %.3f s  steps/cpu-s %.1f  far-list rebuilds %lld  first thread's share %.3f\n",
      w.threads(), timed, sec, timed / sec, w.magnetic_clusters().evaluated_pairs(), w.near_list().pairs(),
      static_cast<long long>(w.rebuilds() - r0), w.stats().contacts, cpu, timed / cpu,
      static_cast<long long>(w.far_rebuilds() - f0), w.team_balance().bound(1));
  return 0;
}
