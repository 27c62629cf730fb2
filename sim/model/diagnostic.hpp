// One problem in the input, with where it is: the scene loader, the validator and the
// stability margins all report in this form, so that every error points at a file, line and key.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace magbeads::sim {

/// One problem in a scene: where (file, 1-based line and column; 0 = unknown) and which key.
struct Diagnostic {
  std::string file;     ///< scene file name, "--set" for an override, empty if unknown
  int line = 0;         ///< 1-based line, 0 if unknown
  int col = 0;          ///< 1-based column, 0 if unknown
  std::string key;      ///< dotted key ("cell.h", "output.views[0].width"), empty if none
  std::string message;  ///< what is wrong, and how to fix it where we know

  /// "file:line:col: dotted.key: message"; parts that are unknown are left out
  /// ("file: key: message" without a line, "key: message" without a file).
  std::string str() const;
};

/// Orders diagnostics for a reader: those of `file` first, in line and column order (those
/// without a line after them), then those of --set, then the rest, each group in the order found.
void sort_diagnostics(std::vector<Diagnostic>& diags, const std::string& file);

/// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two
/// neighbours ("nmae" -> "name") each count one.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to word, when it is close enough to be what was meant (a tolerance
/// that grows with the length of the word): the "did you mean" of a misspelt key or option.
std::optional<std::string> did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace magbeads::sim
