// The idealized system of Sec. V: the geometry of its cell (Eq. 10-11), a pure function of
// n_x, n_y and phi.  The scene validator checks a cell against it, init places the beads on
// it (init.hpp idealized_triangles()) and the analysis compares the top layer's g(rho) with
// its mesh.
#pragma once

namespace magbeads::sim {

/// Eq. 10: mesh of the top-bead hexagonal lattice, s/a = sqrt(sqrt(3) pi / (2 phi))
/// (2.33 at phi = 0.5), from phi/3 of the surface covered in the top layer.
double eq10_mesh_over_a(double phi);

/// Eq. 11: N = 3 round(4 phi n_x n_y sqrt(3) / (3 pi) (s/a)^2) with s/a from Eq. 10
/// (672 for n_x = 14, n_y = 8, phi = 0.5).
int eq11_bead_count(int n_x, int n_y, double phi);

/// Cell of the idealized system: L_x = n_x s, L_y = n_y sqrt(3) s (Sec. V).
struct IdealizedCell {
  double s = 0.0;   ///< mesh [m] (Eq. 10)
  double lx = 0.0;  ///< L_x [m] (32.6 mm for n_x = 14, phi = 0.5, a = 1 mm)
  double ly = 0.0;  ///< L_y [m] (32.3 mm for n_y = 8)
  int n = 0;        ///< N (Eq. 11)
};
IdealizedCell idealized_cell(int n_x, int n_y, double phi, double a = 1.0e-3);

}  // namespace magbeads::sim
