// Prints the stability matrix (stability_matrix.hpp) as the Markdown table of docs/stability.md:
//   ./build/release/tests/stability_table
#include <cstdio>

#include "stability_matrix.hpp"

int main() {
  using namespace magbeads::sim::test;
  std::printf("| case | outcome | N | dt [s] | steps | max overlap / a | predicted / a | max KE / bound |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : matrix_cases()) {
    const MatrixResult r = run_case(c);
    if (r.refused) {
      std::string msg = r.message;
      for (auto& ch : msg)
        if (ch == '|') ch = '/';
      std::printf("| %s | refused: %s | | | | | | |\n", c.name.c_str(), msg.c_str());
      continue;
    }
    std::printf("| %s | %s | %d | %.3g | %lld | %.4f%s | %.4f | %.2g |\n", c.name.c_str(),
                r.failed ? ("FAILED: " + r.message).c_str() : (r.finite ? "stable" : "NON-FINITE"), r.n, r.dt,
                static_cast<long long>(r.steps), r.max_overlap, r.max_overlap > 0.01 ? " (> a/100)" : "",
                r.predicted_overlap, r.ke_bound > 0 ? r.max_ke / r.ke_bound : 0.0);
    std::fflush(stdout);
  }
  return 0;
}
