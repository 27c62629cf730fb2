#include "sim/model/params.hpp"

#include <algorithm>
#include <cmath>

namespace magbeads::sim {

std::vector<FieldPoint> FieldParams::paper_ramp() {
  std::vector<FieldPoint> v(2);
  v[1].t = 10.0;  // [s]
  v[1].b = 0.03;  // [T] = 300 G, reached at 30 G/s (Sec. III)
  return v;
}

double FieldParams::at(double t) const {
  if (points.empty()) return 0.0;
  if (t <= points.front().t) return points.front().b;
  if (t >= points.back().t) return points.back().b;
  // Piecewise-linear interpolation between the bracketing points.
  auto hi = std::upper_bound(points.begin(), points.end(), t, [](double tt, const FieldPoint& p) { return tt < p.t; });
  auto lo = hi - 1;
  const double s = (t - lo->t) / (hi->t - lo->t);
  return lo->b + s * (hi->b - lo->b);
}

double FieldParams::rate(double t) const {
  if (points.size() < 2 || t < points.front().t || t >= points.back().t) return 0.0;
  auto hi = std::upper_bound(points.begin(), points.end(), t, [](double tt, const FieldPoint& p) { return tt < p.t; });
  auto lo = hi - 1;
  return (hi->b - lo->b) / (hi->t - lo->t);
}

double FieldParams::max_abs() const {
  double m = 0.0;
  for (const auto& p : points) m = std::max(m, std::abs(p.b));
  return m;
}

// Eq. 4 with a linear spring k and dashpot gamma on an effective mass m_eff:
// the overlap is a damped oscillator with zeta = gamma / (2 sqrt(k m_eff)),
// and the ratio of outgoing to incoming normal speed over half a period is
// e = exp(-pi zeta / sqrt(1 - zeta^2)); inverting, zeta = -ln e / sqrt(pi^2 + ln^2 e).
double damping_for_restitution(double k, double m_eff, double e) {
  if (e >= 1.0) return 0.0;
  const double le = std::log(e);
  const double zeta = -le / std::sqrt(constants::pi * constants::pi + le * le);
  return 2.0 * zeta * std::sqrt(k * m_eff);
}

double contact_duration(double k, double m_eff, double gamma) {
  const double w0sq = k / m_eff;
  const double beta = gamma / (2.0 * m_eff);
  const double wd2 = w0sq - beta * beta;
  return wd2 > 0 ? constants::pi / std::sqrt(wd2) : INFINITY;
}

Derived derive(const Model& p) {
  Derived d;
  d.mass = p.bead.mass();
  d.inertia = p.bead.inertia();
  d.radius = p.bead.radius();
  d.amplitude = p.cell.amplitude(p.run.gravity);
  d.omega = 2.0 * constants::pi * p.cell.frequency;
  const double kn = p.contact.k_n;
  // Effective masses: m/2 for two equal beads, m against an infinitely heavy wall (Sec. II B).
  // contact.wall_mass: pair computes the wall contacts' gamma_n with m/2 as well (a reading;
  // the wall contacts then restitute more than stated).  contact.gamma_n > 0 replaces the
  // bead-bead, lid and side values by that number (the paper's literal 4.19e-6).
  const double m_wall = p.contact.wall_mass == ContactParams::WallMass::pair ? 0.5 * d.mass : d.mass;
  const double g_n = p.contact.gamma_n;
  d.gamma_bead = g_n > 0 ? g_n : damping_for_restitution(kn, 0.5 * d.mass, p.contact.e_bead);
  d.gamma_floor = damping_for_restitution(kn, m_wall, p.contact.e_floor);
  d.gamma_lid = g_n > 0 ? g_n : damping_for_restitution(kn, m_wall, p.contact.e_lid);
  d.gamma_side = g_n > 0 ? g_n : damping_for_restitution(kn, m_wall, p.contact.e_side);
  d.contact_time_bead = contact_duration(kn, 0.5 * d.mass, d.gamma_bead);
  d.contact_time_wall = contact_duration(kn, d.mass, d.gamma_lid);
  // Effective mass of the contact-point slip velocity for a unit tangential
  // impulse on solid spheres (I = m a^2/10, lever a/2): 1/m + (a/2)^2/I = 7/(2m)
  // per bead, so m/7 for two beads and 2m/7 against a wall.
  d.mt_bead = d.mass / 7.0;
  d.mt_wall = 2.0 * d.mass / 7.0;
  // Eq. 1: m = (pi a^3 / 6) (chi / mu0) B.
  const double a = p.bead.diameter;
  d.moment_per_tesla = constants::pi * a * a * a / 6.0 * p.magnetic.chi / constants::mu0;
  d.b_max = p.field.max_abs();
  d.magnetic_on = d.b_max > 0.0;
  // magnetic.far_every = 0 (auto): the largest k <= 20 with k dt <= 2 t_c / 3, a third of the
  // bead-bead contact period (the r-RESPA resonance margin of sim/physics/stability.hpp).
  if (!d.magnetic_on) {
    d.far_every = 1;
  } else if (p.magnetic.far_every > 0) {
    d.far_every = p.magnetic.far_every;
  } else {
    const double kmax = 2.0 * d.contact_time_bead / 3.0 / p.run.dt;
    d.far_every = std::isfinite(kmax) ? static_cast<int>(std::clamp(std::floor(kmax), 1.0, 20.0)) : 1;
  }
  // magnetic.near_every = 0 (auto): 4, or the largest divisor of far_every below it (a
  // near block inside a far block); 1 without the split.  An explicit value is taken as it is
  // (the scene check refuses one that does not divide far_every).
  if (d.far_every <= 1) {
    d.near_every = 1;
  } else if (p.magnetic.near_every > 0) {
    d.near_every = p.magnetic.near_every;
  } else {
    d.near_every = 1;
    for (int m = std::min(4, d.far_every); m > 1; --m)
      if (d.far_every % m == 0) {
        d.near_every = m;
        break;
      }
  }
  d.far_skin = p.neighbour.skin;
  if (d.far_every > 1) {
    d.far_skin = p.neighbour.far_skin;
    if (p.cell.periodic) {
      const double fit = 0.98 * 0.5 * std::min(p.cell.lx, p.cell.ly) - std::max(p.magnetic.cutoff, a);
      d.far_skin = std::max(std::min(d.far_skin, fit), p.neighbour.skin);
    }
  }
  return d;
}

}  // namespace magbeads::sim
