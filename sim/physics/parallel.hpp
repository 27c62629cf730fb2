// Design note: one parallel region for many steps.
//
// On this project's machines a half kick over the main case's 2,291 beads takes 3.6 us on 2
// threads as its own `parallel for`, 1.8 us as an `omp for` inside a region opened once, and
// 0.16 us serially (`kernel_bench --benchmark_filter=Kick`, per 1000 loops): a region costs
// about as much again as the barrier that ends a loop.  World::advance() therefore opens one
// region for as many steps as run without a list rebuild, and the kernels it calls share that
// region's team: each kernel writes its loops inside team(), which opens a region of its own
// only when called from outside one (tests, benchmarks, the rebuild).  A loop takes its
// thread's share of the items (team_share, balanced to the threads' speeds by a TeamBalance);
// every item is computed the same way whichever thread takes it, so results stay
// bit-identical for every thread count and every split.
//
// The kernels' loops end with a team_sync() where another thread reads their results, never
// with OpenMP's barrier: libgomp's barrier makes a futex call every time (`strace -c`: one per
// barrier, even in a team of one thread).  On this project's VMs 1000 half kicks over the
// main case, each ending with a barrier, take 1.72 ms on two threads with libgomp's and 0.67 ms
// with team_sync (1.75 and 0.24 on one thread, 0.23 serially): `kernel_bench
// --benchmark_filter=Kick`, BM_KickBarrierPerLoop against BM_KickTeamSyncPerLoop and
// BM_KickSerial.  One thread runs no region at all.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#ifdef MAGBEADS_HAVE_OPENMP
#include <omp.h>
#endif

namespace magbeads::sim {

/// Where a team's threads split their shares of a loop (team_share), adapted to the threads'
/// speeds.  Cores do not all run equally fast: a virtual machine's host lends its vCPUs
/// unequal time (this project's 2-core VM: one vCPU ran 25-40% slower than the other, which
/// one changing from minute to minute), a hybrid CPU has fast and slow cores.  With equal
/// shares every barrier then waits for the slowest thread.  The team's barriers time each
/// thread's waits; update() moves the boundaries so that the threads' busy times (time in
/// the team's regions less the waits) come out equal.  No result depends on the split: every
/// loop that uses team_share computes each item the same way whichever thread runs it.
class TeamBalance {
 public:
  static constexpr int kMaxThreads = 64;
  /// Equal shares for `threads` threads.
  void reset(int threads) {
    threads_ = std::clamp(threads, 1, kMaxThreads);
    fixed_ = false;
    for (int r = 0; r <= threads_; ++r) bound_[r] = static_cast<double>(r) / threads_;
    clear();
  }
  /// Moves the boundaries halfway towards shares proportional to each thread's measured speed
  /// (its share over its busy time) since the last update; call while no thread of the team
  /// is in a loop that uses team_share (between regions, or between two barriers).
  /// Each share stays at least a quarter of an equal one.
  void update() {
    if (fixed_ || threads_ < 2 || region_ <= 0) return;
    double speed[kMaxThreads], sum = 0.0;
    for (int r = 0; r < threads_; ++r) {
      const double busy = std::max(static_cast<double>(region_ - slot_[r].wait), 0.05 * static_cast<double>(region_));
      speed[r] = (bound_[r + 1] - bound_[r]) / busy;
      sum += speed[r];
    }
    double share[kMaxThreads];
    for (int r = 0; r < threads_; ++r) share[r] = 0.5 * (bound_[r + 1] - bound_[r]) + 0.5 * speed[r] / sum;
    // Shares below the floor are raised to it, the others scaled down to make room (twice:
    // the scaling may take another below the floor).
    const double floor = 0.25 / threads_;
    for (int pass = 0; pass < 2; ++pass) {
      double low = 0.0, rest = 0.0;
      for (int r = 0; r < threads_; ++r) (share[r] <= floor ? low : rest) += share[r] <= floor ? floor : share[r];
      for (int r = 0; r < threads_; ++r) share[r] = share[r] <= floor ? floor : share[r] * (1.0 - low) / rest;
    }
    for (int r = 0; r < threads_; ++r) bound_[r + 1] = bound_[r] + share[r];
    bound_[threads_] = 1.0;
    clear();
  }
  /// Fixes the boundaries (fractions bounds[1..threads-1], increasing within (0, 1); for tests
  /// and benchmarks): update() then keeps them.
  void fix(const double* bounds, int threads) {
    reset(threads);
    for (int r = 1; r < threads_; ++r) bound_[r] = bounds[r];
    fixed_ = true;
  }
  int threads() const { return threads_; }
  double bound(int r) const { return bound_[r]; }
  /// Clock ticks: the time stamp counter where there is one (a few ns to read), else steady_clock.
  static std::int64_t ticks() {
#if defined(__x86_64__) || defined(__i386__)
    return static_cast<std::int64_t>(__builtin_ia32_rdtsc());
#else
    return std::chrono::steady_clock::now().time_since_epoch().count();
#endif
  }
  void add_wait(int rank, std::int64_t t) {
    if (rank < threads_) slot_[rank].wait += t;
  }
  /// Time the team spent in its regions [ticks] (the caller measures it: World::advance).
  void add_region(std::int64_t t) { region_ += t; }

 private:
  void clear() {
    region_ = 0;
    for (int r = 0; r < threads_; ++r) slot_[r].wait = 0;
  }
  struct alignas(64) Slot {
    std::int64_t wait = 0;  // ticks this thread waited at the team's barriers since the last update
  };
  int threads_ = 1;
  bool fixed_ = false;
  double bound_[kMaxThreads + 1] = {0.0, 1.0};
  std::int64_t region_ = 0;  // ticks spent in the team's regions since the last update
  Slot slot_[kMaxThreads];
};

namespace detail {
/// The balance of the team this thread runs in (set by the caller of team(), passed on to the
/// team's threads); null: equal shares.
inline thread_local TeamBalance* current_balance = nullptr;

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
    TeamBalance* const balance = current_balance;
    const std::int64_t t0 = balance ? TeamBalance::ticks() : 0;
    spin_until_changed(g);
    if (balance) balance->add_wait(rank(), TeamBalance::ticks() - t0);
  }
  static int rank() {
#ifdef MAGBEADS_HAVE_OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
  }
  void spin_until_changed(unsigned g) const {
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
  const int r = team_rank(), t = team_size();
  const TeamBalance* const b = detail::current_balance;
  if (b && b->threads() == t && t > 1) {
    // The same expression for one thread's end and the next one's begin: the shares tile [0, n).
    auto at = [&](int q) { return q == t ? n : static_cast<int>(static_cast<double>(n) * b->bound(q)); };
    return {at(r), at(r + 1)};
  }
  return {static_cast<int>(static_cast<long long>(n) * r / t),
          static_cast<int>(static_cast<long long>(n) * (r + 1) / t)};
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
  TeamBalance* const balance = detail::current_balance;
#pragma omp parallel num_threads(threads)
  {
    bar.threads.store(omp_get_num_threads(), std::memory_order_relaxed);  // the team's own size
    detail::SpinBarrier* const outer = detail::current_barrier;
    TeamBalance* const outer_balance = detail::current_balance;
    detail::current_barrier = &bar;
    detail::current_balance = balance;
    body();
    detail::current_barrier = outer;
    detail::current_balance = outer_balance;
  }
#else
  (void)threads;
  body();
#endif
}

}  // namespace magbeads::sim
