// Design note: stability margins of a scene, computed once, used by `check`, `run`,
// the scene validator and the tests.
//
// The step is an explicit leapfrog (world.hpp) except the tangential dashpot, which is
// integrated implicitly (laws.hpp).  Each explicit force law has a time scale tau that
// dt must resolve with at least `need` steps; a margin is tau / dt against need:
//   contact (bead-bead, bead-wall)  t_c = pi / sqrt(k_n/m_eff - (gamma_n/2 m_eff)^2)    (Eq. 3-4), need 10
//   dashpot                         m_eff / gamma_n, the e-folding time of the explicit dashpot, need 1
//   tangential                      m_t / k_t (Eq. 5); implicit, reported, never refused
//   vibration                       1/f, need 20
//   magnetic                        pi sqrt(m_eff / k_mag) with k_mag = |dF/dr| = 8 K / a^5, the
//                                   'stiffness' of Eq. 2 for a stacked touching pair at the
//                                   largest field (m_eff = m/2): the fastest magnetic time, need 10
//   far_block (far_every = k > 1)   k dt against 2 t_c / 3, a third of the bead-bead contact
//                                   period (r-RESPA resonance), need 1; key magnetic.far_every
// and one margin that is not about dt but about the contacts:
//   overlap                         the predicted largest overlap / a, the largest of
//                                   a stacked pair pressed by the field and gravity, (2K/a^4 + m g) / k_n;
//                                   a pair falling from afar into the most attractive contact the gap
//                                   allows (cos theta = (h - xi - a)/a), sqrt(2 |U(a, theta)| / k_n) (Eq. 2);
//                                   a wall impact at twice the peak cell speed plus a fall across the gap,
//                                   (2 A omega + sqrt(2 g (h - xi - a))) sqrt(m / k_n);
//                                   against half of max(output.max_overlap, 0.1) (World::check stops a run
//                                   at output.max_overlap; a suddenly loaded spring overshoots 2x; a
//                                   tighter output.max_overlap stops the run, it does not refuse it).  An
//                                   estimate, not a bound: side-wall pressure of many repelling beads is
//                                   not in it (docs/stability.md).  The paper's target |delta| <= a/100
//                                   (Sec. II C) is reported beside it: the paper's own k_n = 200 N/m at
//                                   300 G and h = 1.8 mm predicts 0.027 a and gives ~0.04 a in transients.
// A scene whose margins are short is refused (exit 2) with a dt or k_n that passes, unless
// `--allow-unstable`.  During a run the kinetic energy of every bead is held under
// kinetic_energy_bound() (World::check, StepError::energy).
#pragma once

#include <string>
#include <vector>

#include "sim/model/params.hpp"

namespace magbeads::sim {

struct Diagnostic;

/// One stability margin: a time scale of the model against the time step.
struct Margin {
  std::string name;       ///< "contact", "contact_wall", "dashpot", "tangential", "vibration", "magnetic", "overlap"
  std::string what;       ///< the time scale in words ("bead-bead contact", ...)
  double tau = 0.0;       ///< the time scale [s]; for "overlap", the predicted overlap / a [1]
  double steps = 0.0;     ///< tau / dt [1]; for "overlap", output.max_overlap / tau [1] (need 2)
  double need = 0.0;      ///< steps required; 0 = reported only (implicit)
  bool implicit = false;  ///< integrated implicitly: stable at any dt
  std::string key;        ///< the scene key to change ("run.dt", "contact.k_n")
  double suggest = 0.0;   ///< a value of key that passes (dt [s] or k_n [N/m]); 0 = none needed
  /// True when the margin is met (or does not apply).
  bool ok() const { return implicit || need <= 0.0 || !(steps < need); }
};

/// Every margin of a scene, and the largest dt they all allow.
struct Margins {
  double dt = 0.0;             ///< the scene's run.dt [s]
  std::vector<Margin> items;   ///< in the order of the design note; magnetic only when B != 0
  double max_stable_dt = 0.0;  ///< the largest dt that meets every dt margin, two significant digits [s]
  /// True when every margin is met.
  bool stable() const;
  /// The margin named name, or nullptr.
  const Margin* find(const std::string& name) const;
};

/// Computes the margins of p.  Inputs that validate() rejects (non-finite, non-positive)
/// leave the margins they feed out.
Margins stability_margins(const Model& p);

/// One Diagnostic (key run.dt or contact.k_n, no file or line) per margin that is not met,
/// each saying what to change; empty when p is stable.
std::vector<Diagnostic> stability_diagnostics(const Model& p);

/// Largest plausible kinetic energy of one bead [J] (translation plus rotation):
///   E_ref = (m/2) [(4 A omega)^2 + 3 speed^2] + m g h + 12 |U_stack(B_max)|,
/// the bead launched at twice the cell's peak speed A omega by a wall, falling the cell
/// height, and the dipolar energy |U_stack| = 2K/(3 a^3) (Eq. 2 integrated) of twelve
/// stacked touching neighbours released into it; speed is the initial states' rms speed per
/// component [m/s] (init.speed; 0 for a World, which sees the state's own speeds instead).
double plausible_kinetic_energy(const Model& p, double init_speed = 0.0);

/// Kinetic energy per bead beyond which a run is stopped as a numerical blow-up [J]:
/// 100 E_ref (plausible_kinetic_energy).  Physics cannot give a bead that much.  World takes
/// it without the initial speeds and raises it to 100 times the largest kinetic energy of a bead
/// of the state it starts from, which holds them.
double kinetic_energy_bound(const Model& p, double init_speed = 0.0);

/// The margins as the indented table `check` prints.
std::string format_margins(const Margins& m);
/// The margins on one line, as `run` prints them.
std::string summarize_margins(const Margins& m);

}  // namespace magbeads::sim
