// Design note: the near part of the dipole sum on a per-bead Verlet list.
//
// With multiple time stepping (DipoleSplit) the near part, pairs within r_s = 2 mm, runs every
// step and the far part every k steps, so the near part is the largest single cost of a step.
// The cluster-pair layout that suits the far part (cluster.hpp: ~200 neighbours per bead, eight
// i-beads per register, no gathers) wastes most of its lanes at r_s: an i-cluster's list holds
// every bead within r_s + skin of the cluster's bounding box, ~52 j-beads per cluster at the
// paper's density, where each i-bead has ~12 within r_s + skin of itself and ~8 within r_s.
// Here each bead walks its own full Verlet list (neighbour.hpp, range r_s + skin) eight
// neighbours at a time, gathering their coordinates (AVX-512 gathers; a portable loop
// otherwise): ~4x fewer pair evaluations for the price of the gathers.  Each bead's force is
// summed over its own list in a fixed order on whichever thread owns it: bit-identical for
// every thread count.
#pragma once

#include "sim/model/state.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/neighbour.hpp"

#include <cstdint>
#include <vector>

namespace magbeads::sim {

/// Adds the near part (DipoleSplit: S(r) times Eq. 2 plus the switch's gradient term) of the
/// dipole forces of every pair within min(r_s, r_c) to s.fx, s.fy, s.fz, from a FULL Verlet list
/// whose range reaches r_s + skin; on ctx.threads threads, bit-identical for every thread count.
/// single: separations in double, forces evaluated and summed in single precision
/// (magnetic.precision: single).
void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   const NeighbourList& full, State& s, bool single = false);

/// A near list laid out in a spatial order of the beads (the dipole clusters' Morton order):
/// the kernel gathers each neighbour's coordinates from a copy of the positions in that order,
/// so neighbours sit close in memory whatever the State's order (at 10^5 beads in random order
/// the gathers from the State's arrays miss the caches: 1.5 times the cost per bead-step).
struct NearLayout {
  std::vector<std::int32_t> bead;  ///< slot -> bead index
  std::vector<std::int32_t> slot;  ///< bead index -> slot
  NeighbourList list;              ///< the full list in slots: row a holds the slots of bead[a]'s neighbours
  /// The list again in blocks of eight consecutive rows, for the kernel that holds eight rows
  /// in one register (no horizontal sums): block b's k-th column is entries ell[ell_off[b] +
  /// 8 k + l], l = 0..7, the k-th neighbour of row 8 b + l, or that row's own slot where its
  /// row is shorter than the block's longest (a pair at distance 0, masked out).
  std::vector<std::int32_t> ell, ell_off;
  std::vector<double> xs, ys, zs;  ///< per-step scratch: positions in slot order [m] (padded to 8)
  /// Per-step scratch: the rows' forces in slot order [N] (padded to 8), handed to the beads in
  /// bead order (each thread writes only its own beads' cache lines: no false sharing).
  std::vector<double> fx, fy, fz;
};
/// Lays out `full` (bead indices) in `order` (slot -> bead; entries < 0 and repeats skipped, as
/// ClusterList::order pads its last cluster), keeping each row's order; std::invalid_argument
/// unless order holds every bead.  On `threads` threads (the same layout for every count).
void build_near_layout(const NeighbourList& full, const std::vector<std::int32_t>& order, NearLayout& out,
                       int threads = 1);
/// The same forces as the overload above from the laid-out list (summed in the same order, the
/// same bits).
void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   NearLayout& layout, State& s, bool single = false);
/// The same, adding the forces [N] to the arrays ox, oy, oz (indexed by bead) instead of s.f*
/// (the near part's own arrays when it is applied as an impulse, magnetic.near_every > 1).
/// kick: when this part is the step's last force, the step's closing kick (sim/physics/kick.hpp), run
/// on each block of beads as soon as its forces are in; each thread's checks go to
/// kick->checks[team_rank()].
void add_near_dipole_forces_listed(const ForceContext& ctx, const DipoleLaw& law, const DipoleSplit& split,
                                   NearLayout& layout, State& s, bool single, double* ox, double* oy, double* oz,
                                   const FusedKick* kick = nullptr);

}  // namespace magbeads::sim
