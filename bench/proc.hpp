// What the benchmarks read of their own process: CPU time and /proc/self/status sizes.
#pragma once

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

namespace magbeads::bench {

/// A "Vm...:   1234 kB" line of /proc/self/status, in bytes (0 when unreadable).
inline double proc_status_bytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::atof(line.c_str() + key.size() + 1);
  return 0.0;
}

/// CPU time of the whole process (every thread) [s].
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace magbeads::bench
