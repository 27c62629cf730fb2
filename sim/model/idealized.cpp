#include "sim/model/idealized.hpp"

#include <cmath>

#include "sim/model/params.hpp"

namespace magbeads::sim {
namespace {
constexpr double pi = constants::pi;
}  // namespace

double eq10_mesh_over_a(double phi) { return std::sqrt(std::sqrt(3.0) * pi / (2.0 * phi)); }

int eq11_bead_count(int n_x, int n_y, double phi) {
  const double s = eq10_mesh_over_a(phi);
  return 3 * static_cast<int>(std::lround(4.0 * phi * n_x * n_y * std::sqrt(3.0) / (3.0 * pi) * s * s));
}

IdealizedCell idealized_cell(int n_x, int n_y, double phi, double a) {
  IdealizedCell c;
  c.s = eq10_mesh_over_a(phi) * a;
  c.lx = n_x * c.s;
  c.ly = n_y * std::sqrt(3.0) * c.s;
  c.n = eq11_bead_count(n_x, n_y, phi);
  return c;
}

}  // namespace magbeads::sim
