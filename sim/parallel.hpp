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
//
// The kernels' loops end with `nowait` and a team_sync() instead of OpenMP's implicit barrier:
// libgomp's barrier makes a futex call every time (`strace -c`: one per barrier, even in a team
// of one thread).  On this project's VMs 1000 half kicks over the main case, each ending with a
// barrier, take 1.72 ms on two threads with libgomp's and 0.67 ms with team_sync (1.75 and 0.24
// on one thread, 0.23 serially): `kernel_bench --benchmark_filter=Kick`, BM_KickBarrierPerLoop
// against BM_KickTeamSyncPerLoop and BM_KickSerial.
#pragma once

#include <atomic>
#include <thread>

#ifdef MAGBEADS_HAVE_OPENMP
#include <omp.h>
#endif

namespace magbeads::sim {

namespace detail {
/// A sense-counting barrier that spins (then yields, so that an oversubscribed machine still
/// makes progress): arrivals count up, the last resets the count and bumps the generation
/// that the others wait on.  acq_rel on the count and release/acquire on the generation make
/// every write before the barrier visible after it.
struct SpinBarrier {
  alignas(64) std::atomic<int> arrived{0};
  alignas(64) std::atomic<unsigned> generation{0};
  std::atomic<int> threads{1};
  void wait() {
    const unsigned g = generation.load(std::memory_order_acquire);
    if (arrived.fetch_add(1, std::memory_order_acq_rel) == threads.load(std::memory_order_relaxed) - 1) {
      arrived.store(0, std::memory_order_relaxed);
      generation.store(g + 1, std::memory_order_release);
      return;
    }
    for (int spin = 0; generation.load(std::memory_order_acquire) == g; ++spin) {
      if (spin < 20000) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
  }
};
/// The barrier of the team this thread runs in (set by team()); null outside one.
inline thread_local SpinBarrier* current_barrier = nullptr;
}  // namespace detail

/// A barrier for the team running a team() body: every thread of the team must call it, the
/// same number of times.  Outside a team (one thread) it does nothing.
inline void team_sync() {
#ifdef MAGBEADS_HAVE_OPENMP
  if (detail::current_barrier) {
    detail::current_barrier->wait();
  } else if (omp_in_parallel()) {
#pragma omp barrier
  }
#endif
}

/// This thread's number in its team, and the team's size (0 and 1 outside a region).
inline int team_rank() {
#ifdef MAGBEADS_HAVE_OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int team_size() {
#ifdef MAGBEADS_HAVE_OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

/// A thread's own contiguous share [begin, end) of n items: the team's threads take equal
/// consecutive shares in rank order (the whole range outside a team).  Loops that must give
/// each thread the same items (so that no barrier is needed between them) use it instead of
/// `omp for`, whose split with `simd` is the compiler's to choose.
struct Share {
  int begin, end;
};
inline Share team_share(int n) {
  const long long r = team_rank(), t = team_size();
  return {static_cast<int>(n * r / t), static_cast<int>(n * (r + 1) / t)};
}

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
  detail::SpinBarrier bar;
#pragma omp parallel num_threads(threads)
  {
    bar.threads.store(omp_get_num_threads(), std::memory_order_relaxed);  // the team's own size
    detail::SpinBarrier* const outer = detail::current_barrier;
    detail::current_barrier = &bar;
    body();
    detail::current_barrier = outer;
  }
#else
  (void)threads;
  body();
#endif
}

}  // namespace magbeads::sim
