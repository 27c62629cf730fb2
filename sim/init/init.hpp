// Initial states: random non-overlapping, lattice, the idealized triangles of Sec. V, or read
// from extended XYZ.
#pragma once

#include <cstdint>
#include <stdexcept>

#include "sim/io/snapshot.hpp"
#include "sim/model/idealized.hpp"
#include "sim/model/params.hpp"
#include "sim/model/state.hpp"

namespace magbeads::sim {

/// The initial state cannot be made (too dense for random placement, bad file...).
struct InitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Makes the initial State that p.init describes, at t = 0, seeded by p.run.seed.
/// Beads start at rest (or with Gaussian velocities of rms p.init.speed per
/// component), in the lab frame of a cell with z_cell(0).
State make_initial_state(const Params& p);

/// Random non-overlapping placement of n beads in the gap (random sequential
/// addition on a 3-D bin grid); throws InitError when it cannot place them all.
void place_random(const Params& p, std::size_t n, State& s);
/// Square lattice at mid-gap, spacing sqrt(Lx Ly / N), tiny seeded jitter.
void place_lattice(const Params& p, std::size_t n, State& s);

/// The idealized initial state (Sec. V): a periodic cell of idealized_cell(), top beads on
/// the hexagonal lattice (rows j of n_x sites at y = (j + 1/2) sqrt(3) s / 2, x = (i + 1/4 +
/// (j odd) / 2) s: 2 n_x n_y = N/3 sites), each above two bottom beads.  Bottom beads touch
/// the floor contact plane (z = xi + a/2) and each other (separation a along a seeded
/// uniformly random direction); the top bead rests on both (equilateral triangle of side a,
/// z = xi + a/2 + sqrt(3)/2 a), leaving a gap h - xi - (1 + sqrt(3)/2) a to the lid: a top
/// bead pushed against the lid could not touch both bottoms (the triangle would open, at
/// 1.043 a for h = 2 mm), so the closed triangle is the one that touches floor and,
/// with the field on, stays together.  Lab frame with z_cell = 0, t = 0, B = 0; bead order
/// per site: bottom, bottom, top.  Throws std::invalid_argument if the triangle does not
/// fit under the lid (h < xi + (1 + sqrt(3)/2) a) or n_x, n_y < 1, phi <= 0.
Snapshot idealized_triangles(int n_x, int n_y, double phi, double h, std::uint64_t seed, double a = 1.0e-3,
                             double xi = 85e-6);

}  // namespace magbeads::sim
