// Cost per bead-step against N at fixed area fraction: the main case (h = 1.8 mm, B = 300 G
// throughout, r_c = 10 mm, skin 0.5 mm, dt = 1e-5 s) in square cells grown with N.
//
//   scaling_bench THREADS N [SETTLE_STEPS] [TIMED_STEPS] [key=value]...
//   scaling_bench --header
//
// The cell side is L = (N pi a^2 / (4 phi))^(1/2) with phi = 0.5, the paper's area fraction
// (N = 2291 in 60 mm x 60 mm: phi = N pi a^2 / (4 Lx Ly) = 0.49985, a the bead diameter).
// A random state (make_initial_state) is settled for SETTLE_STEPS (default 2000) under the
// field, then TIMED_STEPS (default 1000) are timed.  key=value overrides any scene key, as
// `magbeads run --set` does (phi=VALUE changes the area fraction).  Prints one row:
//   threads N L_mm init_s steps/s ns/bstep cpu_ns pairs/b k rebuilds meas_us RSS_MiB HWM_MiB B/bead
// where ns/bstep is wall-clock ns per bead-step, cpu_ns the process's CPU time per bead-step
// (every thread's; on a shared machine the steadier measure of the 1-thread cost), pairs/b
// the pair evaluations per bead of one call of the dipole kernel over r_c + skin at the end
// (the cluster layout's; fewer in small closed cells, where the walls cut the r_c disc of a
// larger share of the beads: cell.periodic=true removes that edge effect), k the steps
// between two such calls (magnetic.far_every resolved: 1 is the direct sum every step; with
// k > 1 a near part over r_s + skin runs every step besides), rebuilds
// the list rebuilds during the timed steps, meas_us the cost of one observables row
// (measure(): nearest neighbours, energies) per bead in microseconds, RSS and HWM the
// process's VmRSS and VmHWM from /proc/self/status at the end, and B/bead is VmHWM less the
// VmRSS before anything was allocated, over N.  One N per process, so that VmHWM
// is this N's peak: bench/scaling.sh runs the sweep.  Benchmarks measure; not part of ctest.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/cell.hpp"
#include "bench/proc.hpp"
#include "sim/analysis/observables.hpp"
#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/world.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace magbeads::sim;
  using magbeads::bench::cpu_seconds;
  using magbeads::bench::proc_status_bytes;
  const double rss0 = proc_status_bytes("VmRSS");
  std::vector<std::string> pos, sets;
  double phi = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--header") {
      std::printf("%7s %7s %8s %7s %9s %8s %8s %8s %3s %8s %8s %9s %9s %8s\n", "threads", "N", "L_mm", "init_s",
                  "steps/s", "ns/bstep", "cpu_ns", "pairs/b", "k", "rebuilds", "meas_us", "RSS_MiB", "HWM_MiB",
                  "B/bead");
      return 0;
    }
    if (a.rfind("phi=", 0) == 0)
      phi = std::atof(a.c_str() + 4);
    else
      (a.find('=') != std::string::npos ? sets : pos).push_back(a);
  }
  if (pos.size() < 2 || phi <= 0.0 || phi >= 0.9) {
    std::fprintf(stderr, "usage: scaling_bench THREADS N [SETTLE_STEPS] [TIMED_STEPS] [phi=0.5] [key=value]...\n");
    return 2;
  }
  const int threads = std::atoi(pos[0].c_str());
  const long n = std::atol(pos[1].c_str());
  const long settle = pos.size() > 2 ? std::atol(pos[2].c_str()) : 2000;
  const long timed = pos.size() > 3 ? std::atol(pos[3].c_str()) : 1000;
  if (n < 1 || settle < 0 || timed < 1) {
    std::fprintf(stderr, "scaling_bench: N >= 1, SETTLE_STEPS >= 0 and TIMED_STEPS >= 1 please\n");
    return 2;
  }

  // The cell for N beads at area fraction phi (a = 1 mm unless overridden: resolved first).
  Params p;
  try {
    p = magbeads::bench::scaling_cell(n, phi, sets, "scaling_bench");
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  p.run.threads = threads;

  const auto t0 = std::chrono::steady_clock::now();
  State s0;
  try {
    s0 = make_initial_state(p);
  } catch (const InitError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  const double init_s = seconds_since(t0);
  World w(p, std::move(s0));
  StepStatus st = w.advance(settle);
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    return 3;
  }
  const auto r0 = w.rebuilds();
  const double c1 = cpu_seconds();
  const auto t1 = std::chrono::steady_clock::now();
  st = w.advance(timed);
  const double sec = seconds_since(t1), cpu = cpu_seconds() - c1;
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    return 3;
  }
  const auto rebuilds = w.rebuilds() - r0;
  // One observables row, as a run writes every output.observables_interval.
  const int rows = 3;
  const auto t2 = std::chrono::steady_clock::now();
  for (int k = 0; k < rows; ++k) {
    const Observables o = measure(w, p.output.central_fraction);
    if (!std::isfinite(o.e_m)) return 3;
  }
  const double meas_s = seconds_since(t2) / rows;
  const double rss = proc_status_bytes("VmRSS"), hwm = proc_status_bytes("VmHWM");
  std::printf("%7d %7ld %8.2f %7.3f %9.2f %8.1f %8.1f %8.1f %3d %8lld %8.4f %9.1f %9.1f %8.0f\n", w.threads(), n,
              p.cell.lx * 1e3, init_s, timed / sec, sec / timed / static_cast<double>(n) * 1e9,
              cpu / timed / static_cast<double>(n) * 1e9,
              static_cast<double>(w.magnetic_clusters().evaluated_pairs()) / static_cast<double>(n),
              w.derived().far_every, static_cast<long long>(rebuilds), meas_s / static_cast<double>(n) * 1e6,
              rss / 1048576.0, hwm / 1048576.0, (hwm - rss0) / static_cast<double>(n));
  return 0;
}
