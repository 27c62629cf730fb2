// One problem in the input, with where it is: the scene loader, the validator and the
// stability margins all report in this form, so that every error points at a file, line and key.
#pragma once

#include <string>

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

}  // namespace magbeads::sim
