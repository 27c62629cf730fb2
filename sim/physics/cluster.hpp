// Design note: the cluster-pair layout of the far-field dipole sum.
//
// The dipole sum over ~200 neighbours per bead is the whole cost of a run.
// Streaming a Verlet list gathers each neighbour's coordinates from scattered
// addresses, and gathers dominate.  Here, as in GROMACS's cluster-pair
// kernels, beads are ordered along a Morton (Z-order) curve of bead-sized
// bins and grouped in clusters of eight spatially close beads; each i-cluster
// lists the j-clusters whose bounding boxes come within cutoff + skin.  The
// kernel holds eight i-beads in one vector register and broadcasts each
// j-bead of a listed cluster: no gathers, eight pairs per instruction.  It
// evaluates some pairs beyond the cutoff (masked to exactly zero) in exchange.
//
// The State keeps its own bead order; the layout copies positions into
// cluster order each step and adds the forces back, so nothing outside this
// file sees the permutation.  The layout is rebuilt with the Verlet lists, from
// the same reference positions, so it is a pure function of the state.  Each
// bead's force is summed over its cluster list in a fixed order, on whichever
// thread owns its cluster: bit-identical for every thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/model/state.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim {

/// Beads in clusters of `width`, and the j-clusters each i-cluster interacts with.
struct ClusterList {
  static constexpr int width = 8;    ///< beads per cluster (one AVX-512 register of doubles)
  double cutoff = 0.0;               ///< list range [m]: interaction cutoff plus skin
  std::vector<std::int32_t> order;   ///< slot -> bead index; -1 pads the last cluster
  std::vector<std::int32_t> offset;  ///< i-cluster -> start in jslot (size clusters + 1)
  std::vector<std::int32_t> jslot;   ///< slots of the j-beads within reach of the i-cluster's box, increasing
  std::vector<double> xs, ys, zs;    ///< per-step scratch: positions in slot order [m]
  std::vector<std::int32_t> slot;    ///< bead index -> slot
  /// Per-step scratch: the i-clusters' forces in slot order [N], handed to the beads in bead
  /// order (each thread then writes only its own beads' cache lines).
  std::vector<double> fxs, fys, fzs;

  /// Number of clusters.
  int clusters() const { return static_cast<int>(order.size()) / width; }
  /// Pairs the kernel evaluates per step (width per listed j-bead).
  std::size_t evaluated_pairs() const { return jslot.size() * width; }
};

/// The beads of s along a Morton (Z-order) curve of 1 mm bins in x, y (bins clamped to the box),
/// as a list of indices; beads in one bin in increasing `tie` (their ids; their indices when
/// null).  A pure function of the positions and ties: build_clusters orders its clusters so,
/// and World stores its beads in this order (neighbour.sort).
std::vector<std::int32_t> morton_order(const State& s, const Box& box, const std::vector<std::int32_t>* tie = nullptr);
/// Builds the cluster layout of s for list.cutoff (horizontal distance, as build_list), on
/// `threads` threads; the result does not depend on the thread count.
void build_clusters(const State& s, const Box& box, ClusterList& list, int threads = 1);

/// Adds the dipole forces (Eq. 2) of every pair within law's cutoff to s.f*, using the
/// cluster layout; on ctx.threads threads, bit-identical for every thread count.
void add_dipole_forces_clustered(const ForceContext& ctx, const DipoleLaw& law, ClusterList& list, State& s);

/// Adds the far part (DipoleSplit) of the dipole forces of every pair within law's cutoff to
/// s.ffx, s.ffy, s.ffz; as add_dipole_forces_clustered otherwise.  single: separations in
/// double, forces evaluated and summed in float, sixteen pairs per instruction
/// (magnetic.far_precision: single; the portable build ignores it).
void add_far_dipole_forces_clustered(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                     ClusterList& list, State& s, bool single = false);

/// Dipolar pair energy [J] of every pair within law's cutoff (each pair once), serial.
double dipole_energy_clustered(const ForceContext& ctx, const DipoleLaw& law, const ClusterList& list, const State& s);

}  // namespace magbeads::sim
