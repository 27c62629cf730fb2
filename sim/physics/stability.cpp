#include "sim/physics/stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/model/diagnostic.hpp"
#include "sim/physics/forces.hpp"

namespace magbeads::sim {

namespace {

bool pos_finite(double v) { return std::isfinite(v) && v > 0.0; }

// Short form with sig significant digits.
std::string num(double v, int sig = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", sig, v);
  return buf;
}

// Rounds v > 0 down to two significant digits (a suggestion that satisfies "<= v").
double floor2(double v) {
  if (!pos_finite(v)) return v;
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 1.0);
  double r = std::floor(v / scale) * scale;
  if (r > v) r -= scale;
  return r;
}

// Rounds v > 0 up to two significant digits (a suggestion that satisfies ">= v").
double ceil2(double v) {
  if (!pos_finite(v)) return v;
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 1.0);
  double r = std::ceil(v / scale) * scale;
  if (r < v) r += scale;
  return r;
}

// A dt margin: tau resolved by at least need steps.
Margin dt_margin(const char* name, const std::string& what, double tau, double dt, double need) {
  Margin m;
  m.name = name;
  m.what = what;
  m.tau = tau;
  m.steps = tau / dt;
  m.need = need;
  m.key = "run.dt";
  if (!m.ok()) m.suggest = floor2(tau / need);
  return m;
}

// K = 3 mu0 m^2 / (4 pi) at the largest field (Eq. 1-2).
double dipole_k(const Model& p, const Derived& d) {
  return DipoleLaw::make(d.b_max, d.moment_per_tesla, p.magnetic.cutoff).k;
}

bool restitution_ok(double e) { return e > 0.0 && e <= 1.0; }

// Contacts (Eq. 3-4), bead-bead with m/2.
void add_bead_contact_margins(const Derived& d, double dt, std::vector<Margin>& items) {
  items.push_back(dt_margin("contact", "bead-bead contact", d.contact_time_bead, dt, 10.0));
  const double g = d.gamma_bead;
  if (g > 0) items.push_back(dt_margin("dashpot", "bead-bead dashpot m_eff/gamma_n", 0.5 * d.mass / g, dt, 1.0));
}

// Bead-wall contacts with m: the shortest wall contact and the strongest wall dashpot.
void add_wall_contact_margins(const Model& p, const Derived& d, double dt, std::vector<Margin>& items) {
  const double m = d.mass;
  const double kn = p.contact.k_n;
  struct Wall {
    const char* name;
    double e, gamma;
  };
  const Wall walls[] = {{"floor", p.contact.e_floor, d.gamma_floor},
                        {"lid", p.contact.e_lid, d.gamma_lid},
                        {"side", p.contact.e_side, d.gamma_side}};
  double tc = std::numeric_limits<double>::infinity(), gmax = 0.0;
  std::string which;
  for (const auto& w : walls) {
    if (!restitution_ok(w.e)) continue;
    const double t = contact_duration(kn, m, w.gamma);
    if (t < tc) {
      tc = t;
      which = w.name;
    }
    gmax = std::max(gmax, w.gamma);
  }
  if (std::isfinite(tc)) items.push_back(dt_margin("contact_wall", "bead-" + which + " contact", tc, dt, 10.0));
  if (gmax > 0) items.push_back(dt_margin("dashpot_wall", "bead-wall dashpot m/gamma_n", m / gmax, dt, 1.0));
}

// Multiple time stepping (magnetic.far_every = k > 1): the far impulse every k dt is safe only
// while the block is well below the period of the fastest motion it kicks, the bead-bead
// contact (period 2 t_c): r-RESPA's nonlinear resonances set in near a third of a period
// (Ma, Izaguirre & Skeel, SIAM J. Sci. Comput. 24, 1951 (2003)).  Measured (bench/accuracy.sh,
// docs/accuracy.md): k = 20 at dt = 1e-5 s (0.2 ms blocks) conserves energy as well as k = 1;
// k = 50 (0.5 ms) heats a conservative system by half its kinetic energy in 0.1 s.  The near
// part's impulse blocks (magnetic.near_every = m) divide the far block, so this bounds them too.
Margin far_block_margin(const Derived& d, double dt) {
  Margin b;
  b.name = "far_block";
  b.what = "multiple-time-stepping block k dt against a third of the contact period 2 t_c";
  b.tau = 2.0 * d.contact_time_bead / 3.0;
  b.steps = b.tau / (d.far_every * dt);
  b.need = 1.0;
  b.key = "magnetic.far_every";
  if (!b.ok()) b.suggest = std::max(1.0, std::floor(b.tau / dt));
  return b;
}

// Overlap: the largest of a stacked pair pressed by the field and gravity, F / k_n; a pair
// falling together from afar into the most attractive contact the gap allows, whose
// dipolar energy dU goes into the spring, sqrt(2 dU / k_n); and a wall impact at twice
// the peak cell speed plus a fall across the gap, v sqrt(m / k_n).  Refused beyond half
// of output.max_overlap (the run would stop there, and a suddenly loaded spring
// overshoots its static overlap by up to 2x); the paper's a/100 (Sec. II C) is reported.
// k is the dipole constant at B_max (0 without a field).
void add_overlap_margin(const Model& p, const Derived& d, double k, std::vector<Margin>& items) {
  const double a = p.bead.diameter;
  const double m = d.mass;
  const double kn = p.contact.k_n;
  const double g = std::isfinite(p.run.gravity) ? p.run.gravity : 0.0;
  const double kk = std::isfinite(k) ? k : 0.0;
  const double gap = p.cell.h - p.cell.sandpaper_thickness;
  const double c = std::isfinite(gap) ? std::clamp((gap - a) / a, 0.0, 1.0) : 1.0;  // cos theta at contact
  const double du = std::max(0.0, kk / (3.0 * a * a * a) * (3.0 * c * c - 1.0));    // -U(a, theta), Eq. 2
  const double f_press = 2.0 * kk / std::pow(a, 4) + m * g;
  const double fall = std::isfinite(gap) && gap > a ? std::sqrt(2.0 * g * (gap - a)) : 0.0;
  const double v_imp = 2.0 * d.amplitude * d.omega + fall;
  const double d_static = f_press / kn;
  const double d_fall = std::sqrt(2.0 * du / kn);
  const double d_impact = std::isfinite(v_imp) ? v_imp * std::sqrt(m / kn) : 0.0;
  const double pred = std::max({d_static, d_fall, d_impact}) / a;
  // A tighter output.max_overlap than the default is a request to stop the run there,
  // not to refuse it: the margin uses the looser of the two.
  const double bound = std::max(p.max_overlap, Model{}.max_overlap);
  if (!(std::isfinite(pred) && pred > 0 && pos_finite(bound))) return;
  Margin o;
  o.name = "overlap";
  o.what = pred * a == d_static ? "a stacked pair pressed by the field"
           : pred * a == d_fall ? "a pair falling into contact under the field"
                                : "a wall impact at 2 A omega + sqrt(2 g (h - xi - a))";
  o.tau = pred;
  o.steps = bound / pred;
  o.need = 2.0;
  o.key = "contact.k_n";
  if (!o.ok()) {
    const double lim = 0.5 * bound * a;
    o.suggest = ceil2(std::max({f_press / lim, 2.0 * du / (lim * lim), m * v_imp * v_imp / (lim * lim)}));
  }
  items.push_back(o);
}

// The largest dt every dt margin allows (0: none bounds it).
double max_stable_dt(const std::vector<Margin>& items) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& mg : items)
    if (mg.key == "run.dt" && !mg.implicit && mg.need > 0) best = std::min(best, mg.tau / mg.need);
  return std::isfinite(best) ? floor2(best) : 0.0;
}

}  // namespace

bool Margins::stable() const {
  return std::all_of(items.begin(), items.end(), [](const Margin& m) { return m.ok(); });
}

const Margin* Margins::find(const std::string& name) const {
  for (const auto& m : items)
    if (m.name == name) return &m;
  return nullptr;
}

Margins stability_margins(const Model& p) {
  Margins out;
  const double dt = p.run.dt;
  out.dt = dt;
  const double a = p.bead.diameter;
  if (!pos_finite(dt) || !pos_finite(a) || !pos_finite(p.bead.density)) return out;
  const Derived d = derive(p);
  const double m = d.mass;
  const bool kn_ok = pos_finite(p.contact.k_n);

  if (kn_ok && restitution_ok(p.contact.e_bead)) add_bead_contact_margins(d, dt, out.items);
  if (kn_ok) add_wall_contact_margins(p, d, dt, out.items);

  // Tangential (Eq. 5): k_t dt / m_t, integrated implicitly, so only reported.
  if (std::isfinite(p.contact.k_t) && p.contact.k_t > 0) {
    Margin t = dt_margin("tangential", "tangential slip m_t/k_t (implicit)", d.mt_bead / p.contact.k_t, dt, 0.0);
    t.implicit = true;
    out.items.push_back(t);
  }

  // Vibration.
  if (pos_finite(p.cell.frequency))
    out.items.push_back(dt_margin("vibration", "vibration period", 1.0 / p.cell.frequency, dt, 20.0));

  // Magnetic: the stacked touching pair at B_max attracts with F = 2K/a^4 (Eq. 2 with
  // n = e_z); its stiffness |dF/dr| = 8K/a^5 on m_eff = m/2 gives the fastest magnetic
  // time, written like a contact time: pi sqrt(m_eff / k_mag).
  const double k = d.magnetic_on && std::isfinite(d.b_max) && std::isfinite(p.magnetic.chi) ? dipole_k(p, d) : 0.0;
  const double k_mag = 8.0 * k / std::pow(a, 5);
  if (k_mag > 0 && std::isfinite(k_mag))
    out.items.push_back(dt_margin("magnetic", "fastest magnetic time pi sqrt(m/2 / (8K/a^5))",
                                  constants::pi * std::sqrt(0.5 * m / k_mag), dt, 10.0));

  if (d.far_every > 1 && d.magnetic_on && std::isfinite(d.contact_time_bead) && dt > 0)
    out.items.push_back(far_block_margin(d, dt));
  if (kn_ok) add_overlap_margin(p, d, k, out.items);

  out.max_stable_dt = max_stable_dt(out.items);
  return out;
}

std::vector<Diagnostic> stability_diagnostics(const Model& p) {
  std::vector<Diagnostic> out;
  const Margins ms = stability_margins(p);
  const std::string dt = num(ms.dt);
  const std::string escape = " (or pass --allow-unstable to run anyway)";
  for (const auto& m : ms.items) {
    if (m.ok()) continue;
    std::string msg;
    if (m.name == "overlap") {
      msg = "contact.k_n = " + num(p.contact.k_n) + " N/m gives a predicted overlap of " + num(m.tau, 2) + " a (" +
            m.what + "), beyond half of " + num(std::max(p.max_overlap, Model{}.max_overlap)) +
            " a, where the run would stop (output.max_overlap); use contact.k_n >= " + num(m.suggest, 2) +
            " N/m (and a run.dt its contact time allows), or a lower field or drive" + escape;
    } else if (m.name == "contact") {
      // Keep the historical wording: tests and users search for it.
      msg = dt + " s gives only " + num(m.steps, 2) + " steps per bead-bead contact (t_c = " + num(m.tau, 2) +
            " s); use run.dt <= " + num(m.suggest, 2) + " s, or a softer contact.k_n" + escape;
    } else if (m.name == "far_block") {
      msg = "magnetic.far_every = " + std::to_string(p.magnetic.far_every) + " gives far-field blocks of " +
            num(derive(p).far_every * ms.dt, 2) + " s, beyond a third of the bead-bead contact period (" +
            num(m.tau, 2) + " s), where the impulse scheme resonates; use magnetic.far_every <= " + num(m.suggest, 3) +
            escape;
    } else if (m.name == "vibration") {
      msg = dt + " s gives only " + num(m.steps, 2) + " steps per vibration period (1/f = " + num(m.tau, 2) +
            " s); use run.dt <= " + num(m.suggest, 2) + " s" + escape;
    } else {
      msg = dt + " s gives only " + num(m.steps, 2) + " steps per " + m.what + " (" + num(m.tau, 2) + " s, need " +
            num(m.need, 2) + "); use run.dt <= " + num(m.suggest, 2) + " s" + escape;
    }
    out.push_back(Diagnostic{"", 0, 0, m.key, msg});
  }
  return out;
}

double plausible_kinetic_energy(const Model& p, double init_speed) {
  const Derived d = derive(p);
  const double m = d.mass;
  const double v_drive = 4.0 * d.amplitude * d.omega;
  const double speed = std::isfinite(init_speed) ? init_speed : 0.0;
  const double g = std::isfinite(p.run.gravity) ? p.run.gravity : 0.0;
  const double a = p.bead.diameter;
  double u_stack = 0.0;
  if (d.magnetic_on) u_stack = 2.0 * dipole_k(p, d) / (3.0 * a * a * a);
  const double e = 0.5 * m * (v_drive * v_drive + 3.0 * speed * speed) + m * g * p.cell.h + 12.0 * u_stack;
  return e;
}

double kinetic_energy_bound(const Model& p, double init_speed) {
  return 100.0 * plausible_kinetic_energy(p, init_speed);
}

std::string format_margins(const Margins& ms) {
  std::string out;
  char line[256];
  for (const auto& m : ms.items) {
    const char* verdict = m.implicit ? "implicit: stable at any dt" : m.ok() ? "ok" : "TOO SHORT";
    if (m.name == "overlap") {
      std::snprintf(
          line, sizeof line,
          "  %-13s predicted %.3g a (%s), need <= max(output.max_overlap, 0.1) / 2 = %g a: %s; %s the paper's a/100\n",
          m.name.c_str(), m.tau, m.what.c_str(), 0.5 * m.tau * m.steps, m.ok() ? "ok" : "TOO LARGE",
          m.tau <= 0.01 ? "within" : "beyond");
    } else if (m.implicit) {
      std::snprintf(line, sizeof line, "  %-13s k_t dt / m_t = %.3g (%s, tau = %.3g s): %s\n", m.name.c_str(),
                    1.0 / m.steps, m.what.c_str(), m.tau, verdict);
    } else {
      std::snprintf(line, sizeof line, "  %-13s %.3g steps per %s (tau = %.3g s), need >= %g: %s\n", m.name.c_str(),
                    m.steps, m.what.c_str(), m.tau, m.need, verdict);
    }
    out += line;
  }
  if (ms.max_stable_dt > 0) {
    std::snprintf(line, sizeof line, "  largest stable run.dt = %.2g s (now %.3g s)\n", ms.max_stable_dt, ms.dt);
    out += line;
  }
  return out;
}

std::string summarize_margins(const Margins& ms) {
  std::string out;
  char buf[160];
  for (const auto& m : ms.items) {
    if (!out.empty()) out += ", ";
    if (m.name == "overlap")
      std::snprintf(buf, sizeof buf, "overlap %.2g a", m.tau);
    else if (m.implicit)
      std::snprintf(buf, sizeof buf, "%s k_t dt/m_t = %.2g (implicit)", m.name.c_str(), 1.0 / m.steps);
    else
      std::snprintf(buf, sizeof buf, "%s %.3g steps", m.name.c_str(), m.steps);
    out += buf;
    if (!m.ok()) out += " (TOO SHORT)";
  }
  if (ms.max_stable_dt > 0) {
    std::snprintf(buf, sizeof buf, "; dt <= %.2g s", ms.max_stable_dt);
    out += buf;
  }
  return out;
}

}  // namespace magbeads::sim
