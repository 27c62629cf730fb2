// The plain reference implementations the tests compare the analysis's pair searches with:
// the O(N^2) loops over every pair (every pair of triangles, every bead).  The analysis never
// calls them; they apply the same test in the same arithmetic as the grid searches of
// analysis.hpp and observables.hpp, which give their results bit for bit.  The physics layer
// keeps its own references beside its kernels (sim/physics/reference.hpp).
#pragma once

#include <vector>

#include "sim/analysis/analysis.hpp"
#include "sim/analysis/observables.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/state.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim::reference {

/// first_neighbours over every pair i < j, O(N^2): the same Neighbours, bit for bit.
Neighbours first_neighbours(const Snapshot& s, double tol = default_contact_tol);

/// pair_correlation over every pair of subset beads, O(M^2), every annulus area computed
/// (no table for the beads far from the walls): the same PairCorrelation, bit for bit.
PairCorrelation pair_correlation(const Snapshot& s, const PairCorrelationOptions& opt = {},
                                 const std::vector<int>& subset = {});

/// wedges over every pair of triangles, O(M^2): the same wedges in the same order, bit for bit.
std::vector<Wedge> wedges(const Snapshot& s, const std::vector<Triangle>& tris, const WedgeOptions& opt = {});

/// nearest_rho2 by brute force over every bead, O(N^2): the same distances, bit for bit.
std::vector<double> nearest_rho2(const State& s, const Box& box, const std::vector<int>& beads);

}  // namespace magbeads::sim::reference
