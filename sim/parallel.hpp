// Design note: one parallel region per step phase.
//
// On this project's machines a half kick over the main case's 2,291 beads takes 3.6 us on 2
// threads as its own `parallel for`, 1.8 us as an `omp for` inside a region opened once, and
// 0.16 us serially (`kernel_bench --benchmark_filter=Kick`, per 1000 loops): a region costs
// about as much again as the barrier that ends a loop.  World::step() therefore opens a region per phase and the kernels it calls share
// that region's team: each kernel writes its loops as orphaned `#pragma omp for` inside
// team(), which opens a region of its own only when called from outside one (tests,
// benchmarks, the rebuild).  The iteration split of `omp for schedule(static)` is the same
// either way, so results stay bit-identical for every thread count.
#pragma once

#ifdef MAGBEADS_HAVE_OPENMP
#include <omp.h>
#endif

namespace magbeads::sim {

/// Runs body() on a team of `threads` threads: the enclosing parallel region's team when
/// the caller is inside an active one (every thread of that team must then call it, and not
/// from inside `omp single`), else a new region.  body's `omp for` loops share the work.
template <class F>
inline void team(int threads, F&& body) {
#ifdef MAGBEADS_HAVE_OPENMP
  // One thread: no region at all.  A region of one thread still ends each worksharing loop
  // with a barrier, and libgomp's barrier makes a futex call every time (1.05 us each on this
  // project's VMs, against 0.22 us for a whole loop over the main case outside any region).
  if (threads <= 1 || omp_in_parallel()) {
    body();
    return;
  }
#pragma omp parallel num_threads(threads)
  body();
#else
  (void)threads;
  body();
#endif
}

}  // namespace magbeads::sim
