// Round trip of a cache line between two cores: one thread writes a counter, the other
// answers, 200,000 times; prints the mean round trip [ns].  The step's barriers and every
// cache line one thread writes and the other reads cost about this much, so two-thread
// timings on a virtual machine (whose host places the vCPUs near each other or not, and moves
// them) are read against it: this project's 2-core VM measured 150-175 ns in some minutes and
// 550-650 ns in others (docs/benchmarks.md).
//
//   core_latency [cpu_a cpu_b]     # default 0 1
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

alignas(64) std::atomic<int> ping{0};
alignas(64) std::atomic<int> pong{0};

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int a = argc > 2 ? std::atoi(argv[1]) : 0, b = argc > 2 ? std::atoi(argv[2]) : 1;
  constexpr int rounds = 200000;
  bool pinned = true;
  std::thread answer([&] {
    pinned &= pin(b);
    for (int i = 1; i <= rounds; ++i) {
      while (ping.load(std::memory_order_acquire) != i) {}
      pong.store(i, std::memory_order_release);
    }
  });
  pinned &= pin(a);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 1; i <= rounds; ++i) {
    ping.store(i, std::memory_order_release);
    while (pong.load(std::memory_order_acquire) != i) {}
  }
  const auto t1 = std::chrono::steady_clock::now();
  answer.join();
  if (!pinned) std::fprintf(stderr, "core_latency: could not pin to cpus %d and %d; timed unpinned\n", a, b);
  std::printf("core-to-core round trip (cpus %d, %d): %.1f ns\n", a, b,
              std::chrono::duration<double, std::nano>(t1 - t0).count() / rounds);
  return 0;
}
