#include "sim/model/diagnostic.hpp"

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

}  // namespace magbeads::sim
