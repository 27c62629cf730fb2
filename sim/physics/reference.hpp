// The plain reference implementations the tests and benchmarks compare the run's kernels with:
// the two-sided pair loops over full Verlet lists (forces.cpp) and the O(N^2) pair search
// (neighbour.cpp).  The run never calls them; they evaluate the same laws (laws.hpp) in the
// simplest loop shape, bit-identical for every thread count.
#pragma once

#include <utility>
#include <vector>

#include "sim/model/state.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/laws.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim::reference {

/// Dipole forces (Eq. 2) from a full Verlet list, added to s.f*; runs on ctx.threads threads,
/// bit-identical for every thread count.  The plain reference implementation: World uses
/// the cluster-pair layout (cluster.hpp), which tests compare against this.
void add_dipole_forces(const ForceContext& ctx, const DipoleLaw& law, const NeighbourList& full, State& s);
/// Total dipolar potential energy [J] of the pairs in the full list (each pair once).
double dipole_energy(const ForceContext& ctx, const DipoleLaw& law, const NeighbourList& full, const State& s);
/// Bead-bead contact forces and torques (Eq. 3-5) from the full contact-range list;
/// adds each contact to both beads' tallies.  Evaluates each contact from both beads: the
/// plain reference of the one-sided pass (forces.hpp).
void add_contact_forces(const ForceContext& ctx, const NeighbourList& full, State& s, Tally& tally);
/// The same, plus the near part of the dipole forces (DipoleSplit) of the pairs in the same
/// list, in the same pass (the list must reach r_s + skin): the plain reference of the near
/// per-bead list kernel (add_near_dipole_forces_listed, near.hpp), which World uses.
void add_contact_and_near_dipole_forces(const ForceContext& ctx, const NeighbourList& full, const DipoleLaw& law,
                                        const DipoleSplit& split, State& s, Tally& tally);

/// The pairs within cutoff by brute force, as (i, j) with i < j, sorted: the reference of the
/// grid-built lists (neighbour.hpp).
std::vector<std::pair<int, int>> brute_force_pairs(const State& s, const Box& box, double cutoff);

}  // namespace magbeads::sim::reference
