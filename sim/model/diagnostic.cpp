#include "sim/model/diagnostic.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

namespace magbeads::sim {

std::string Diagnostic::str() const {
  std::string s;
  if (!file.empty()) {
    s += file;
    if (line > 0) {
      // (appended piece by piece: GCC 12 warns, wrongly, on ":" + std::to_string(...) here)
      s += ':';
      s += std::to_string(line);
      if (col > 0) {
        s += ':';
        s += std::to_string(col);
      }
    }
    s += ": ";
  }
  if (!key.empty()) s += key + ": ";
  s += message;
  return s;
}

// Orders diagnostics for the reader: the file name's first, in line order (those without a
// line after them); then --set; then the rest, each group in the order found.
void sort_diagnostics(std::vector<Diagnostic>& diags, const std::string& file) {
  auto rank = [&](const Diagnostic& d) { return d.file == file ? 0 : d.file == "--set" ? 1 : 2; };
  std::stable_sort(diags.begin(), diags.end(), [&](const Diagnostic& a, const Diagnostic& b) {
    const int ra = rank(a), rb = rank(b);
    if (ra != rb) return ra < rb;
    if (ra != 0) return false;
    const int la = a.line > 0 ? a.line : std::numeric_limits<int>::max();
    const int lb = b.line > 0 ? b.line : std::numeric_limits<int>::max();
    return std::tie(la, a.col) < std::tie(lb, b.col);
  });
}

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
// two neighbours ("nmae" -> "name") each count one.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// Best candidate within a tolerance that grows with the length of the word.
std::optional<std::string> did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t tol = std::max<std::size_t>(2, word.size() / 4);
  if (best && best_d <= tol && best_d < word.size()) return best;
  return std::nullopt;
}

}  // namespace magbeads::sim
