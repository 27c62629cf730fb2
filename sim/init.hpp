// Initial states: random non-overlapping, lattice, or read from extended XYZ.
#pragma once

#include <stdexcept>

#include "sim/params.hpp"
#include "sim/state.hpp"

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

}  // namespace magbeads::sim
