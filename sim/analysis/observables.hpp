// Per-row observables of a run (observables.csv) and the paper's energy ratio.
#pragma once

#include <string>
#include <vector>

#include "sim/physics/world.hpp"

namespace magbeads::sim {

/// One row of observables.csv.
struct Observables {
  double t = 0.0;       ///< time [s]
  double b = 0.0;       ///< B(t) [T] (Eq. 1)
  double z_cell = 0.0;  ///< z_cell(t) [m]
  /// E_k [J], Eq. 8 before the time average: (m/2) <v_x^2 + v_y^2> over the beads of the central region.
  double e_k = 0.0;
  /// E_m [J], Eq. 7 before the time average: (pi a^6 / 16 mu0) B^2 <rho^-3>, where for each bead
  /// of the central region rho is the horizontal distance (r_x^2 + r_y^2)^(1/2) to its nearest
  /// neighbour (our reading of the pair vector r in Eq. 7), averaged over those beads.
  double e_m = 0.0;
  double epsilon = 0.0;      ///< E_m / E_k [1] of this row (the run's epsilon uses 2-s averages, Eq. 7-8)
  double ke_trans = 0.0;     ///< total translational kinetic energy [J]
  double ke_rot = 0.0;       ///< total rotational kinetic energy [J]
  double u_magnetic = 0.0;   ///< dipolar pair energy within r_c [J]
  int central = 0;           ///< beads in the central region
  int contacts = 0;          ///< bead-bead contacts
  int wall_contacts = 0;     ///< bead-wall contacts
  double max_overlap = 0.0;  ///< largest overlap / a [1]
};

/// Measures the observables of the world's current state, those of Eq. 7-8 over the central
/// region, a centred square of side central_fraction (Lx, Ly) (output.central_fraction).  O(N):
/// nearest neighbours come from nearest_rho2(), a grid search.
Observables measure(const World& w, double central_fraction);

/// Squared horizontal distance rho^2 = r_x^2 + r_y^2 [m^2] from bead beads[k] to its nearest other
/// bead (minimum image on periodic sides), for each k; infinity when the state has no other bead.
/// A ring search on a 2-D grid of about two beads per bin, O(N) for a layer of uniform density,
/// and bit-identical to reference::nearest_rho2() (reference.hpp): both take the minimum of the same expression.
std::vector<double> nearest_rho2(const State& s, const Box& box, const std::vector<int>& beads);

/// CSV header of observables.csv, matching csv_row().
std::string csv_header();
/// One CSV row, full precision.
std::string csv_row(const Observables& o);

/// Running averages over a trailing window (Eq. 7-8: the last 2 s).
struct TimeAverage {
  double e_k = 0.0, e_m = 0.0;  ///< mean E_k, E_m [J] over the window
  int samples = 0;
  /// epsilon = overline(E_m) / overline(E_k) [1] (Eq. 7-8)
  double epsilon() const { return e_k > 0 ? e_m / e_k : 0.0; }
};
/// Average of the rows with t >= t_end - window.
TimeAverage average_tail(const std::vector<Observables>& rows, double window);

}  // namespace magbeads::sim
