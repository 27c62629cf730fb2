// Kernel benchmarks (Google Benchmark) on the paper's main case: N = 2291 beads in
// 60 mm x 60 mm (phi = 0.5), h = 1.8 mm, B = 300 G, dt = 1e-5 s, and the default numerics: the pair
// sum to r_c = magnetic.cutoff (6 mm) with the mean-field tail beyond it, skin 0.5 mm.
//
//   kernel_bench [--settle=STEPS] [benchmark flags, e.g. --benchmark_repetitions=5]
//
// The state is make_initial_state()'s random one, advanced STEPS steps (default 2000,
// 0.02 s at 300 G) so that contacts and chains have formed; every kernel then runs on
// that one state, with 1 and 2 OpenMP threads (the argument).  Counters:
//   pairs/s  pair evaluations per second (the dipole kernels: every (i, j) lane the
//            kernel computes, masked ones included for the cluster layout; the
//            Verlet and contact passes: every directed pair of their full list)
//   beads/s  beads per second (wall pass, list builds)
// Benchmarks measure; they assert nothing and are not part of ctest.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/near.hpp"
#include "sim/physics/neighbour.hpp"
#include "sim/physics/parallel.hpp"
#include "sim/physics/reference.hpp"
#include "sim/physics/world.hpp"

using namespace magbeads::sim;

namespace {

long g_settle = 2000;  // steps of the main case before the kernels are timed

/// The main case after the settle, with every list the kernels need, built once.
struct MainCase {
  Params p;
  Derived d;
  State s;
  NeighbourList contact;       // full, a + skin (contacts)
  ContactPairs contact_pairs;  // its index for the one-sided pass (the run's)
  NeighbourList near;          // full, r_s + skin (the run's near dipole part)
  NeighbourList verlet;        // full, r_c + skin (reference dipole sum)
  ClusterList clusters;        // r_c + skin (the run's dipole sum)
  NearLayout near_layout;      // `near` in the clusters' Morton order, as the run lays it out
  DipoleLaw law;
  DipoleSplit split;

  MainCase() {
    p = load_scene_text("field: {b: 300 G}\n", "kernel_bench");  // the paper's defaults, B = 300 G throughout
    p.run.threads = 1;
    d = derive(p);
    {
      World w(p, make_initial_state(p));
      const StepStatus st = w.advance(g_settle);
      if (!st.ok()) {
        std::fprintf(stderr, "settle failed: %s\n", st.message.c_str());
        std::exit(3);
      }
      s = w.state();
    }
    const Box box{p.cell.lx, p.cell.ly, p.cell.periodic};
    set_reference(s, box);
    contact.half = verlet.half = near.half = false;
    contact.cutoff = p.bead.diameter + p.neighbour.skin;
    verlet.cutoff = p.magnetic.cutoff + p.neighbour.skin;
    clusters.cutoff = p.magnetic.cutoff + p.neighbour.skin;
    build_list(s, box, contact, 1);
    index_contact_pairs(contact, contact_pairs);
    build_list(s, box, verlet, 1);
    build_clusters(s, box, clusters, 1);
    law = DipoleLaw::make(p.field.at(s.t), d.moment_per_tesla, p.magnetic.cutoff);
    split = DipoleSplit::make(p.magnetic.near_cutoff, p.magnetic.switch_width);
    near.cutoff = split.r_out + p.neighbour.skin;
    build_list(s, box, near, 1);
    build_near_layout(near, clusters.order, near_layout);
  }
  ForceContext ctx(int threads) const { return {&p, &d, Box{p.cell.lx, p.cell.ly, p.cell.periodic}, threads}; }
};

MainCase& main_case() {
  static MainCase m;
  return m;
}

benchmark::Counter rate(double per_iteration) {
  return benchmark::Counter(per_iteration, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DipoleClustered(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  for (auto _ : st) {
    add_dipole_forces_clustered(ctx, m.law, m.clusters, s);
    benchmark::DoNotOptimize(s.fx.data());
    benchmark::ClobberMemory();
  }
  st.counters["pairs/s"] = rate(static_cast<double>(m.clusters.evaluated_pairs()));
  st.counters["pairs"] = static_cast<double>(m.clusters.evaluated_pairs());
}

void BM_DipoleFarClustered(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  for (auto _ : st) {
    add_far_dipole_forces_clustered(ctx, m.law, m.split, m.clusters, s);
    benchmark::DoNotOptimize(s.ffx.data());
    benchmark::ClobberMemory();
  }
  st.counters["pairs/s"] = rate(static_cast<double>(m.clusters.evaluated_pairs()));
  st.counters["pairs"] = static_cast<double>(m.clusters.evaluated_pairs());
}

void BM_DipoleNearListed(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  for (auto _ : st) {
    add_near_dipole_forces_listed(ctx, m.law, m.split, m.near_layout, s);  // the run's overload
    benchmark::DoNotOptimize(s.fx.data());
    benchmark::ClobberMemory();
  }
  st.counters["pairs/s"] = rate(static_cast<double>(m.near.pairs()));
  st.counters["pairs"] = static_cast<double>(m.near.pairs());
}

void BM_DipoleVerlet(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  for (auto _ : st) {
    reference::add_dipole_forces(ctx, m.law, m.verlet, s);
    benchmark::DoNotOptimize(s.fx.data());
    benchmark::ClobberMemory();
  }
  st.counters["pairs/s"] = rate(static_cast<double>(m.verlet.pairs()));
  st.counters["pairs"] = static_cast<double>(m.verlet.pairs());
}

void BM_Contacts(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  Tally tally;
  for (auto _ : st) {
    tally.reset(s.size());  // as World does before each pass
    reference::add_contact_forces(ctx, m.contact, s, tally);
    benchmark::DoNotOptimize(s.fx.data());
    benchmark::ClobberMemory();
  }
  st.counters["pairs/s"] = rate(static_cast<double>(m.contact.pairs()));
  st.counters["pairs"] = static_cast<double>(m.contact.pairs());
}

void BM_ContactsOneSided(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  Tally tally;
  tally.reset(s.size());
  for (auto _ : st) {
    add_contact_forces(ctx, m.contact, m.contact_pairs, s, tally);
    benchmark::DoNotOptimize(s.fx.data());
    benchmark::ClobberMemory();
  }
  st.counters["pairs/s"] = rate(static_cast<double>(m.contact.pairs()));
  st.counters["pairs"] = static_cast<double>(m.contact.pairs());
}

void BM_Walls(benchmark::State& st) {
  MainCase& m = main_case();
  const ForceContext ctx = m.ctx(static_cast<int>(st.range(0)));
  State s = m.s;
  Tally walls;
  for (auto _ : st) {
    walls.reset(s.size());
    add_wall_forces(ctx, s.t, s, walls);
    benchmark::DoNotOptimize(s.fz.data());
    benchmark::ClobberMemory();
  }
  st.counters["beads/s"] = rate(static_cast<double>(s.size()));
}

void BM_BuildContactList(benchmark::State& st) {
  MainCase& m = main_case();
  const Box box{m.p.cell.lx, m.p.cell.ly, m.p.cell.periodic};
  NeighbourList list;
  list.half = false;
  list.cutoff = m.contact.cutoff;
  for (auto _ : st) {
    build_list(m.s, box, list, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(list.index.data());
  }
  st.counters["beads/s"] = rate(static_cast<double>(m.s.size()));
  st.counters["pairs"] = static_cast<double>(list.pairs());
}

void BM_BuildVerletList(benchmark::State& st) {
  MainCase& m = main_case();
  const Box box{m.p.cell.lx, m.p.cell.ly, m.p.cell.periodic};
  NeighbourList list;
  list.half = false;
  list.cutoff = m.verlet.cutoff;
  for (auto _ : st) {
    build_list(m.s, box, list, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(list.index.data());
  }
  st.counters["beads/s"] = rate(static_cast<double>(m.s.size()));
  st.counters["pairs"] = static_cast<double>(list.pairs());
}

// The rebuild's two short lists: the near dipole list (r_s + skin) and the contact list
// (a + skin) from it.  range(1) = 0: a grid search, then filter_list; 1: both in the one grid
// search (build_list's inner list, what World runs).
void BM_BuildNearAndContact(benchmark::State& st) {
  MainCase& m = main_case();
  const Box box{m.p.cell.lx, m.p.cell.ly, m.p.cell.periodic};
  const int threads = static_cast<int>(st.range(0));
  NeighbourList near, contact;
  near.half = contact.half = false;
  near.cutoff = m.near.cutoff;
  contact.cutoff = m.contact.cutoff;
  for (auto _ : st) {
    if (st.range(1) == 0) {
      build_list(m.s, box, near, threads);
      filter_list(m.s, box, near, contact, threads);
    } else {
      build_list(m.s, box, near, threads, &contact);
    }
    benchmark::DoNotOptimize(contact.index.data());
  }
  st.counters["beads/s"] = rate(static_cast<double>(m.s.size()));
  st.counters["pairs"] = static_cast<double>(near.pairs() + contact.pairs());
}

void BM_BuildClusters(benchmark::State& st) {
  MainCase& m = main_case();
  const Box box{m.p.cell.lx, m.p.cell.ly, m.p.cell.periodic};
  ClusterList list;
  list.cutoff = m.clusters.cutoff;
  for (auto _ : st) {
    build_clusters(m.s, box, list, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(list.jslot.data());
  }
  st.counters["beads/s"] = rate(static_cast<double>(m.s.size()));
  st.counters["pairs"] = static_cast<double>(list.evaluated_pairs());
}

// What a parallel region costs (sim/physics/parallel.hpp's design note): 1000 half kicks over the main
// case's beads per iteration, each its own `parallel for` (a region per loop, as the step had),
// or all orphaned `omp for` loops inside one region (a barrier per loop, as the step's phases
// have now), or serial.  The time per iteration divided by 1000 is the time per loop.
constexpr int kLoops = 1000;
void BM_KickRegionPerLoop(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  std::vector<double> v(main_case().s.size(), 1.0), f(v.size(), 2.0);
  double* vp = v.data();
  const double* fp = f.data();
  const int n = static_cast<int>(v.size());
  for (auto _ : st) {
    for (int k = 0; k < kLoops; ++k) {
#pragma omp parallel for simd schedule(static) num_threads(threads)
      for (int i = 0; i < n; ++i) vp[i] += 1e-9 * fp[i];
    }
    benchmark::ClobberMemory();
  }
  (void)threads;
}
void BM_KickBarrierPerLoop(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  std::vector<double> v(main_case().s.size(), 1.0), f(v.size(), 2.0);
  double* vp = v.data();
  const double* fp = f.data();
  const int n = static_cast<int>(v.size());
  for (auto _ : st) {
#pragma omp parallel num_threads(threads)
    for (int k = 0; k < kLoops; ++k) {
#pragma omp for simd schedule(static)
      for (int i = 0; i < n; ++i) vp[i] += 1e-9 * fp[i];
    }
    benchmark::ClobberMemory();
  }
  (void)threads;
}
// The same loop ending with the kernels' spinning barrier (team_sync, sim/physics/parallel.hpp)
// instead of libgomp's, inside a team().
void BM_KickTeamSyncPerLoop(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  std::vector<double> v(main_case().s.size(), 1.0), f(v.size(), 2.0);
  double* vp = v.data();
  const double* fp = f.data();
  const int n = static_cast<int>(v.size());
  for (auto _ : st) {
    team(threads, [&] {
      for (int k = 0; k < kLoops; ++k) {
#pragma omp for simd schedule(static) nowait
        for (int i = 0; i < n; ++i) vp[i] += 1e-9 * fp[i];
        team_sync();
      }
    });
    benchmark::ClobberMemory();
  }
}
void BM_KickSerial(benchmark::State& st) {
  std::vector<double> v(main_case().s.size(), 1.0), f(v.size(), 2.0);
  double* vp = v.data();
  const double* fp = f.data();
  const int n = static_cast<int>(v.size());
  for (auto _ : st) {
    for (int k = 0; k < kLoops; ++k) {
      for (int i = 0; i < n; ++i) vp[i] += 1e-9 * fp[i];
      benchmark::ClobberMemory();  // one loop after the other, as in the parallel versions
    }
  }
}

// Real time: the OpenMP threads' work is invisible to the main thread's CPU clock.
#define MAGBEADS_KERNEL(fn) \
  BENCHMARK(fn)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond)
MAGBEADS_KERNEL(BM_DipoleClustered);
MAGBEADS_KERNEL(BM_DipoleFarClustered);
MAGBEADS_KERNEL(BM_DipoleNearListed);
MAGBEADS_KERNEL(BM_DipoleVerlet);
MAGBEADS_KERNEL(BM_Contacts);
MAGBEADS_KERNEL(BM_ContactsOneSided);
MAGBEADS_KERNEL(BM_Walls);
MAGBEADS_KERNEL(BM_BuildContactList);
MAGBEADS_KERNEL(BM_BuildVerletList);
BENCHMARK(BM_BuildNearAndContact)->ArgsProduct({{1, 2}, {0, 1}})->UseRealTime()->Unit(benchmark::kMicrosecond);
MAGBEADS_KERNEL(BM_BuildClusters);
MAGBEADS_KERNEL(BM_KickRegionPerLoop);
MAGBEADS_KERNEL(BM_KickBarrierPerLoop);
MAGBEADS_KERNEL(BM_KickTeamSyncPerLoop);
BENCHMARK(BM_KickSerial)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  // Our own flag first; Google Benchmark rejects flags it does not know.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--settle=", 9) == 0) {
      char* end = nullptr;
      g_settle = std::strtol(argv[i] + 9, &end, 10);
      if (*end != '\0' || g_settle < 0) {
        std::fprintf(stderr, "kernel_bench: --settle needs a step count >= 0, got '%s'\n", argv[i] + 9);
        return 2;
      }
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  {
    // The case's numbers as MainCase loads them, so that the context says what is timed.
    const Params p = load_scene_text("field: {b: 300 G}\n", "kernel_bench");
    char text[160];
    std::snprintf(text, sizeof text, "main case: N = %d, %g x %g mm, h = %g mm, B = 300 G, r_c = %g mm, skin %g mm",
                  static_cast<int>(p.init.n), p.cell.lx * 1e3, p.cell.ly * 1e3, p.cell.h * 1e3, p.magnetic.cutoff * 1e3,
                  p.neighbour.skin * 1e3);
    benchmark::AddCustomContext("case", text);
  }
  benchmark::AddCustomContext("settle_steps", std::to_string(g_settle));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
