// What a large system pays for its size alone: C independent copies of a small cell, stepped
// in rounds, so that their beads' data together is as large as one big cell's while each
// copy's work per bead-step is the small cell's.
//
//   cells_bench THREADS CELLS N_PER_CELL SETTLE_STEPS TIMED_STEPS BLOCK [key=value]...
//   cells_bench --header
//
// Each of the CELLS cells is the scaling benchmark's cell for N_PER_CELL beads (bench/scaling.cpp:
// the main case at phi = 0.5, B = 300 G throughout, a square cell of side
// L = (N pi a^2 / (4 phi))^(1/2)), with its own seed (run.seed = 1 + cell), settled for
// SETTLE_STEPS.  Then TIMED_STEPS steps of every cell are timed, in rounds: each round takes
// every cell in turn BLOCK steps on (World::advance(BLOCK)).
//
// - BLOCK = 1: every step of the rounds runs over the data of all CELLS cells, as one step of a
//   cell of CELLS x N_PER_CELL beads does, but each cell's beads lie in memory as a small cell's
//   (no Morton-curve jumps across a large cell, no long lists).  Measured against the large cell
//   (scaling_bench with N = CELLS x N_PER_CELL), it tells whether the large cell's extra cost per
//   bead-step is its data's size (then equal) or the large cell's own layout (then less).
// - BLOCK = TIMED_STEPS: one cell at a time, its data in the caches throughout (the small
//   cell's cost); BLOCK between the two: what stepping a cache-sized tile of beads several
//   steps at a time (blocking in time) would gain at best.
//
// (With THREADS > 1 every advance() opens one parallel region, a few microseconds, so small
// BLOCKs also measure that; THREADS = 1 has none.)  Prints one row:
//   threads cells n_cell N block ns/bstep cpu_ns rebuilds HWM_MiB
// rebuilds: the list rebuilds of all cells during the timed steps.  Benchmarks measure; not
// part of ctest.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/cell.hpp"
#include "bench/proc.hpp"
#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/world.hpp"

int main(int argc, char** argv) {
  using namespace magbeads::sim;
  using magbeads::bench::cpu_seconds;
  using magbeads::bench::proc_status_bytes;
  std::vector<std::string> pos, sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--header") {
      std::printf("%7s %6s %7s %7s %6s %8s %8s %8s %8s\n", "threads", "cells", "n_cell", "N", "block", "ns/bstep",
                  "cpu_ns", "rebuilds", "HWM_MiB");
      return 0;
    }
    (a.find('=') != std::string::npos ? sets : pos).push_back(a);
  }
  if (pos.size() != 6) {
    std::fprintf(stderr, "usage: cells_bench THREADS CELLS N_PER_CELL SETTLE_STEPS TIMED_STEPS BLOCK [key=value]...\n");
    return 2;
  }
  const int threads = std::atoi(pos[0].c_str());
  const int cells = std::atoi(pos[1].c_str());
  const long n = std::atol(pos[2].c_str());
  const long settle = std::atol(pos[3].c_str());
  const long timed = std::atol(pos[4].c_str());
  const long block = std::atol(pos[5].c_str());
  if (threads < 1 || cells < 1 || n < 1 || settle < 0 || timed < 1 || block < 1 || timed % block != 0) {
    std::fprintf(stderr,
                 "cells_bench: THREADS, CELLS, N_PER_CELL >= 1, SETTLE_STEPS >= 0, BLOCK >= 1 dividing TIMED_STEPS\n");
    return 2;
  }

  // The scaling benchmark's cell (phi = 0.5) for n beads, seed 1 + c.
  const double phi = 0.5;
  std::vector<std::unique_ptr<World>> worlds;
  std::vector<Params> params(static_cast<std::size_t>(cells));
  try {
    for (int c = 0; c < cells; ++c) {
      std::vector<std::string> own = {"run.seed=" + std::to_string(1 + c)};
      own.insert(own.end(), sets.begin(), sets.end());
      params[static_cast<std::size_t>(c)] = magbeads::bench::scaling_cell(n, phi, own, "cells_bench");
      params[static_cast<std::size_t>(c)].run.threads = threads;
    }
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  for (int c = 0; c < cells; ++c) {
    const Params& p = params[static_cast<std::size_t>(c)];
    try {
      worlds.push_back(std::make_unique<World>(p, make_initial_state(p)));
    } catch (const InitError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    const StepStatus st = worlds.back()->advance(settle);
    if (!st.ok()) {
      std::fprintf(stderr, "cell %d: %s\n", c, st.message.c_str());
      return 3;
    }
  }
  long long r0 = 0;
  for (const auto& w : worlds) r0 += w->rebuilds();

  const double c1 = cpu_seconds();
  const auto t1 = std::chrono::steady_clock::now();
  for (long done = 0; done < timed; done += block)
    for (int c = 0; c < cells; ++c) {
      const StepStatus st = worlds[static_cast<std::size_t>(c)]->advance(block);
      if (!st.ok()) {
        std::fprintf(stderr, "cell %d: %s\n", c, st.message.c_str());
        return 3;
      }
    }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const double cpu = cpu_seconds() - c1;
  long long r1 = 0;
  for (const auto& w : worlds) r1 += w->rebuilds();
  const double bead_steps = static_cast<double>(timed) * static_cast<double>(n) * cells;
  std::printf("%7d %6d %7ld %7ld %6ld %8.1f %8.1f %8lld %8.1f\n", threads, cells, n, n * cells, block,
              sec / bead_steps * 1e9, cpu / bead_steps * 1e9, r1 - r0, proc_status_bytes("VmHWM") / 1048576.0);
  return 0;
}
