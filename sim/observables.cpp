#include "sim/observables.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace magbeads::sim {

Observables measure(const World& w) {
  const Params& p = w.params();
  const Derived& d = w.derived();
  const State& s = w.state();
  Observables o;
  o.t = s.t;
  o.b = w.field(s.t);
  o.z_cell = w.cell(s.t).z;
  const Energies en = w.energies();
  o.ke_trans = en.translational;
  o.ke_rot = en.rotational;
  o.u_magnetic = en.magnetic;
  o.contacts = w.stats().contacts;
  o.wall_contacts = w.stats().wall_contacts;
  o.max_overlap = w.stats().max_overlap / p.bead.diameter;

  // Central region: a centred square window of side central_fraction * (Lx, Ly).
  const double f = p.output.central_fraction;
  const double x0 = 0.5 * (1 - f) * p.cell.lx, x1 = 0.5 * (1 + f) * p.cell.lx;
  const double y0 = 0.5 * (1 - f) * p.cell.ly, y1 = 0.5 * (1 + f) * p.cell.ly;
  const std::size_t n = s.size();
  double v2 = 0.0, inv_rho3 = 0.0;
  int nc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.x[i] < x0 || s.x[i] > x1 || s.y[i] < y0 || s.y[i] > y1) continue;
    ++nc;
    v2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
      displacement(w.box(), dx, dy);
      best = std::min(best, dx * dx + dy * dy);
    }
    if (std::isfinite(best) && best > 0) inv_rho3 += 1.0 / (best * std::sqrt(best));
  }
  o.central = nc;
  if (nc > 0) {
    // Eq. 8: E_k = (1/2) m <v_x^2 + v_y^2>.
    o.e_k = 0.5 * d.mass * v2 / nc;
    // Eq. 7: E_m = (pi a^6 / (16 mu0)) B^2 <(r_x^2 + r_y^2)^(-3/2)>.
    const double a = p.bead.diameter;
    o.e_m = constants::pi * std::pow(a, 6) / (16.0 * constants::mu0) * o.b * o.b * inv_rho3 / nc;
    o.epsilon = o.e_k > 0 ? o.e_m / o.e_k : 0.0;
  }
  return o;
}

std::string csv_header() {
  return "t_s,B_T,z_cell_m,E_k_J,E_m_J,epsilon,ke_trans_J,ke_rot_J,u_magnetic_J,central_beads,"
         "contacts,wall_contacts,max_overlap_over_a";
}

std::string csv_row(const Observables& o) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%d,%d,%.6g",
                o.t, o.b, o.z_cell, o.e_k, o.e_m, o.epsilon, o.ke_trans, o.ke_rot, o.u_magnetic,
                o.central, o.contacts, o.wall_contacts, o.max_overlap);
  return buf;
}

TimeAverage average_tail(const std::vector<Observables>& rows, double window) {
  TimeAverage a;
  if (rows.empty()) return a;
  const double t0 = rows.back().t - window;
  for (const auto& r : rows)
    if (r.t >= t0 - 1e-12) {
      a.e_k += r.e_k;
      a.e_m += r.e_m;
      ++a.samples;
    }
  if (a.samples) {
    a.e_k /= a.samples;
    a.e_m /= a.samples;
  }
  return a;
}

}  // namespace magbeads::sim
