// One core's memory bandwidth for the access pattern of the step's per-bead passes: one loop
// reads K arrays of doubles (structure of arrays, as State) and writes K/3 of them, for K = 3
// ... 32, over arrays far larger than the caches (default 4M doubles each) and, for contrast,
// small enough to stay in them.  Prints ns per element and GB/s read; the best of 7 passes,
// the caches flushed before each by a 256 MB sweep.  The step's cost per bead-step at 10^5
// beads is read against it (docs/benchmarks.md): on this project's VM one core
// read 25-28 GB/s from memory over 3 arrays and 12-18 GB/s over 24-32 (the GB/s count the
// reads only; the written third also goes back to memory).
//
//   memory_bandwidth [doubles per array]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

template <int K>
void measure(int n) {
  std::vector<std::vector<double>> a(K, std::vector<double>(static_cast<std::size_t>(n), 1.0));
  std::vector<double> sweep(std::size_t{1} << 25, 1.0);
  double best = 1e30, check = 0.0;
  for (int rep = 0; rep < 7; ++rep) {
    for (std::size_t i = 0; i < sweep.size(); i += 8) check += sweep[i];
    double* p[K];
    for (int k = 0; k < K; ++k) p[k] = a[static_cast<std::size_t>(k)].data();
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp simd
    for (int i = 0; i < n; ++i) {
      double acc = 0.0;
#pragma GCC unroll 64
      for (int k = 0; k < K; ++k) acc += p[k][i];
#pragma GCC unroll 64
      for (int k = 0; k < K / 3; ++k) p[k][i] = acc * (0.1 + k);
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    check += p[0][n / 2];
  }
  std::printf("doubles %9d  arrays %2d (written %2d)  %6.2f ns per element  %5.1f GB/s read%s\n", n, K, K / 3,
              best / n * 1e9, static_cast<double>(n) * K * 8 / best / 1e9, check == 0.0 ? " " : "");
}

}  // namespace

int main(int argc, char** argv) {
  const int big = argc > 1 ? std::atoi(argv[1]) : 1 << 22;
  for (const int n : {20000, big}) {
    measure<3>(n);
    measure<6>(n);
    measure<12>(n);
    measure<18>(n);
    measure<24>(n);
    measure<32>(n);
  }
}
