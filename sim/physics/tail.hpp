// Design note: the mean-field tail of the dipole sum beyond the cutoff (docs/accuracy.md).
//
// The paper cuts Eq. 2 at r_c = 10 a.  Against the uncut sum that leaves an RMS force error of
// 4.3e-3 on the patterned main case, and most of it is not random: it is the beads within a
// few r_c of the side walls (89% of the squared error at 10 a), which miss the repulsion of
// the beads beyond r_c on the cell's side with nothing beyond the wall to balance it, and the
// beads away from the layer's mean height, which miss a vertical push of the same origin.
// Both follow from treating the beads beyond r_c as a uniform layer of areal density
// n = N / (Lx Ly) over the cell at height z_mean (the mean bead height), with dz << rho there
// (dz <= h - a, rho >= r_c):
//
//   pair force on i from j (Eq. 2, rho = r_j - r_i horizontal):
//       F_i ~ -K rho / rho^5 - 3 K (z_j - z_i) / rho^5 e_z
//   summed over the cell outside the disk of radius r_c around i:
//       F_tail,i = K n A(x_i, y_i) + 3 K n M(x_i, y_i) (z_i - z_mean) e_z
//       A = integral over directions theta of e(theta) / (2 rho_0(theta)^2)      [1/m^2]
//       M = 2 pi / (3 r_c^3) - integral of 1 / (3 rho_0(theta)^3)                [1/m^3]
//   with rho_0(theta) = max(r_c, distance from i to the cell's edge along theta): A is the
//   repulsion of the whole plane beyond r_c (zero) minus that of the plane outside the cell.
//   On periodic sides the cell repeats, so A = 0 and M = 2 pi / (3 r_c^3) everywhere.
//
// The matching energy (for World::energies): with U_pair ~ (K/3) / rho^3 - (3/2) K dz^2 / rho^5,
//       U_tail = sum_i n K [ Phi_i / 6 - (3/4) M_i ((z_i - z_mean)^2 + var z) ],
//       Phi = 2 pi / r_c - integral of 1 / rho_0(theta)                           [1/m]
// whose z-derivative is the vertical force above (exactly for uniform M).  Its lateral
// gradient differs from K n A by the pairs crossing r_c, as the truncated sum's does.
//
// A, M and Phi depend only on where a bead is in the cell: they are integrated once per
// scene on a grid of nodes (16 per r_c, at most 513 per side; Gauss-Legendre between the
// directions where rho_0 has a kink) and read bilinearly.  Measured on the quenched main case
// (docs/accuracy.md): the RMS error against the uncut sum falls from 4.27e-3 to 5.2e-4 at
// 10 a and is 2.6e-3 at 6 a, below the paper's 10 a without it.  A uniform density over the
// region the bead centres can reach ([a/2, L - a/2], n = N / ((Lx - a)(Ly - a))) was also
// tried: 3.1e-3 at 6 a, so the whole cell it is.
#pragma once

#include <cstddef>
#include <vector>

#include "sim/model/state.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim {

/// The geometric integrals of the tail at one point of the cell (see the note above).
struct TailIntegrals {
  double ax = 0.0, ay = 0.0;  ///< A [1/m^2]: direction-weighted 1/(2 rho_0^2)
  double m = 0.0;             ///< M [1/m^3]: integral of rho^-5 over the cell beyond r_c
  double phi = 0.0;           ///< Phi [1/m]: integral of rho^-3 over the cell beyond r_c
};

/// A, M and Phi at (x, y) in a closed Lx x Ly cell for cutoff rc, by quadrature over directions.
TailIntegrals tail_integrals(double lx, double ly, double rc, double x, double y);

/// The tail's integrals tabulated over the cell, and the bead density it assumes.
struct DipoleTail {
  bool on = false;            ///< tail added (magnetic.tail: mean_field, with a field)
  double rc = 0.0;            ///< r_c [m] the tail starts at
  double density = 0.0;       ///< n = N / (Lx Ly) [1/m^2]
  bool periodic = false;      ///< periodic sides: A = 0, M and Phi constant
  int nx = 0, ny = 0;         ///< nodes along x and y (closed sides)
  double hx = 0.0, hy = 0.0;  ///< node spacing [m]
  struct Node {
    float ax, ay, m, phi;  // as TailIntegrals; float: the tail is ~1e-2 of the force
  };
  std::vector<Node> node;  ///< nx * ny nodes, x fastest

  /// The table for a box, cutoff rc [m] and bead count.
  static DipoleTail make(const Box& box, double rc, std::size_t beads);
  /// The integrals at (x, y) [m], bilinear between nodes (clamped to the cell).
  TailIntegrals at(double x, double y) const;
};

/// Adds the tail force to gx, gy, gz [N] (sized as s): K n A, and 3 K n M (z - z_mean) along z.
/// For a team (sim/physics/parallel.hpp); the mean height is summed in bead order by one thread, so the
/// result is the same for every thread count.
void add_dipole_tail(const ForceContext& ctx, const DipoleLaw& law, const DipoleTail& tail, const State& s, double* gx,
                     double* gy, double* gz);

/// The tail's energy [J] (see the note above), serial.
double dipole_tail_energy(const DipoleLaw& law, const DipoleTail& tail, const State& s);

}  // namespace magbeads::sim
