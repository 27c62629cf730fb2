// The scaling benchmarks' cell: the main case (B = 300 G throughout) grown at fixed area
// fraction, shared by scaling_bench and cells_bench so that both time the same cell.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/io/scene.hpp"

namespace magbeads::bench {

/// The scene for n beads in a square cell of side L = (n pi a^2 / (4 phi))^(1/2) (a the bead
/// diameter, resolved from `sets` first), then `sets` (key=value, as `magbeads run --set`) over
/// it.  `source` names the scene in errors.  Throws SceneError on a bad key or value.
inline sim::Params scaling_cell(long n, double phi, const std::vector<std::string>& sets, const char* source) {
  const char* const text = "field: {b: 300 G}\n";
  const sim::Params base = sim::load_scene_text(text, source, sets);
  const double a = base.bead.diameter;
  const double side = std::sqrt(static_cast<double>(n) * sim::constants::pi * a * a / (4.0 * phi));
  char buf[3][64];
  std::snprintf(buf[0], sizeof buf[0], "init.n=%ld", n);
  std::snprintf(buf[1], sizeof buf[1], "cell.lx=%.17g", side);
  std::snprintf(buf[2], sizeof buf[2], "cell.ly=%.17g", side);
  std::vector<std::string> all = {buf[0], buf[1], buf[2]};
  all.insert(all.end(), sets.begin(), sets.end());
  return sim::load_scene_text(text, source, all);
}

}  // namespace magbeads::bench
