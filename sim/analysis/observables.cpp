#include "sim/analysis/observables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/analysis/reference.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim {

namespace {

// Squared horizontal distance between beads i and j, minimum image on periodic sides: the one
// expression both nearest-neighbour searches minimise, so that their minima agree to the bit.
inline double rho2_of(const State& s, const Box& box, int i, int j) {
  double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
  displacement(box, dx, dy);
  return dx * dx + dy * dy;
}

}  // namespace

std::vector<double> reference::nearest_rho2(const State& s, const Box& box, const std::vector<int>& beads) {
  const int n = static_cast<int>(s.size());
  std::vector<double> out(beads.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < beads.size(); ++k)
    for (int j = 0; j < n; ++j)
      if (j != beads[k]) out[k] = std::min(out[k], rho2_of(s, box, beads[k], j));
  return out;
}

std::vector<double> nearest_rho2(const State& s, const Box& box, const std::vector<int>& beads) {
  const int n = static_cast<int>(s.size());
  std::vector<double> out(beads.size(), std::numeric_limits<double>::infinity());
  if (n < 2 || beads.empty()) return out;
  // A grid of about two beads per bin over [0, Lx) x [0, Ly), beads sorted into bins (counting
  // sort).  Beads outside the box (between rebuilds on periodic sides, or pressed into a side
  // wall) go to the wrapped or the nearest edge bin: a bin index is then off by at most one.
  const double side = std::sqrt(2.0 * box.lx * box.ly / n);
  const int nx = std::clamp(static_cast<int>(box.lx / side), 1, 4096);
  const int ny = std::clamp(static_cast<int>(box.ly / side), 1, 4096);
  const double cx = box.lx / nx, cy = box.ly / ny;
  auto axis_bin = [&](double v, double c, int nb) {
    const double f = std::floor(v / c);
    if (box.periodic) {
      const long q = static_cast<long>(std::clamp(f, -1e9, 1e9));
      return static_cast<int>(((q % nb) + nb) % nb);
    }
    return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(nb - 1)));
  };
  std::vector<int> bx(n), by(n), start(static_cast<std::size_t>(nx) * ny + 1, 0), order(n);
  for (int i = 0; i < n; ++i) {
    bx[i] = axis_bin(s.x[i], cx, nx);
    by[i] = axis_bin(s.y[i], cy, ny);
    ++start[by[i] * nx + bx[i] + 1];
  }
  for (std::size_t b = 0; b + 1 < start.size(); ++b) start[b + 1] += start[b];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < n; ++i) order[fill[by[i] * nx + bx[i]]++] = i;

  // Ring search around each bead's bin.  After rings 0..r every bead closer than (r - 1) min(cx, cy)
  // has been seen (its bin offset is at most |dx|/cx + 1), so once the best distance is below
  // that, no farther ring can improve it.  Beyond r = max(nx, ny) every bin has been seen.
  const double cmin = std::min(cx, cy) * (1.0 - 1e-9);
  const int rmax = std::max(nx, ny);
  for (std::size_t k = 0; k < beads.size(); ++k) {
    const int i = beads[k];
    double best = std::numeric_limits<double>::infinity();
    auto scan = [&](int jx, int jy) {
      if (box.periodic) {
        jx = ((jx % nx) + nx) % nx;
        jy = ((jy % ny) + ny) % ny;
      } else if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) {
        return;
      }
      const int b = jy * nx + jx;
      for (int q = start[b]; q < start[b + 1]; ++q)
        if (order[q] != i) best = std::min(best, rho2_of(s, box, i, order[q]));
    };
    for (int r = 0;; ++r) {
      for (int oy = -r; oy <= r; ++oy) {
        const bool edge = oy == -r || oy == r;
        for (int ox = -r; ox <= r; ox += (edge || r == 0) ? 1 : 2 * r) scan(bx[i] + ox, by[i] + oy);
      }
      if (r >= rmax) break;
      const double reach = (r - 1) * cmin;
      if (r >= 1 && best < reach * reach) break;
    }
    out[k] = best;
  }
  return out;
}

Observables measure(const World& w, double central_fraction) {
  const Model& p = w.model();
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
  const double f = central_fraction;
  const double x0 = 0.5 * (1 - f) * p.cell.lx, x1 = 0.5 * (1 + f) * p.cell.lx;
  const double y0 = 0.5 * (1 - f) * p.cell.ly, y1 = 0.5 * (1 + f) * p.cell.ly;
  const std::size_t n = s.size();
  std::vector<int> central;
  for (std::size_t i = 0; i < n; ++i)
    if (!(s.x[i] < x0 || s.x[i] > x1 || s.y[i] < y0 || s.y[i] > y1)) central.push_back(static_cast<int>(i));
  const std::vector<double> rho2 = nearest_rho2(s, w.box(), central);
  double v2 = 0.0, inv_rho3 = 0.0;
  const int nc = static_cast<int>(central.size());
  for (int k = 0; k < nc; ++k) {
    const int i = central[k];
    v2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
    const double best = rho2[k];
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
  std::snprintf(buf, sizeof buf, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%d,%d,%.6g", o.t, o.b,
                o.z_cell, o.e_k, o.e_m, o.epsilon, o.ke_trans, o.ke_rot, o.u_magnetic, o.central, o.contacts,
                o.wall_contacts, o.max_overlap);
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
