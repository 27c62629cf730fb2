// Design note: neighbour search.
//
// The cell is quasi two-dimensional (h is a few bead diameters), so beads are
// binned on a 2-D grid in x, y; each grid cell knows its neighbour cells once
// (wrapped and de-duplicated for periodic sides, so tiny periodic boxes work).
// Verlet lists in CSR form (offset, index) hold every pair whose HORIZONTAL
// distance rho = (dx^2 + dy^2)^(1/2) is below cutoff + skin at build time.
// Since r >= rho, every pair within the interaction range r < cutoff is in the
// list, and the list stays valid until some bead has moved more than skin/2
// horizontally from its reference position (State::ref_*).  Vertical motion,
// bounded by floor and lid, never forces a rebuild: beads bounce between the
// plates hundreds of times faster than they drift sideways.  Lists are full
// (both directions): the pair loop sums the force on each bead without
// scattered writes, so each bead's force is summed in one fixed order whatever
// the thread count.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/model/state.hpp"
#include "sim/physics/lanes.hpp"

namespace magbeads::sim {

/// Lateral geometry of the cell as the pair loops see it.
struct Box {
  double lx = 0.0;        ///< Lx [m]
  double ly = 0.0;        ///< Ly [m]
  bool periodic = false;  ///< minimum image in x and y
};

/// Separation r_j - r_i [m] with the minimum-image convention on periodic sides.
inline void displacement(const Box& b, double& dx, double& dy) {
  if (b.periodic) {
    dx = lanes::min_image(dx, b.lx, 1.0 / b.lx);
    dy = lanes::min_image(dy, b.ly, 1.0 / b.ly);
  }
}

/// A Verlet list in compressed-row form: the neighbours of bead i are
/// index[offset[i] .. offset[i+1]), ordered by grid bin (the bin stencil in
/// increasing bin index), then by increasing bead index within a bin.
struct NeighbourList {
  double cutoff = 0.0;               ///< list range [m], interaction cutoff plus skin
  bool half = true;                  ///< half list (j > i) or full list (j != i)
  std::vector<std::int32_t> offset;  ///< N + 1 row starts
  std::vector<std::int32_t> index;   ///< neighbour bead indices
  /// build_list's scratch, kept between builds: the cell grid's bin stencil, which depends only
  /// on the box and the cutoff (made again when they change), kept as runs of consecutive bins
  /// (kernel_bench BM_BuildContactList measures the build).
  struct Stencil {
    int nx = 0, ny = 0;
    bool periodic = false;
    std::vector<std::int32_t> start, bins;  ///< per bin, its runs of neighbour bins as [lo, hi) pairs
  } stencil;

  /// Number of stored pairs (directed pairs for a full list).
  std::size_t pairs() const { return index.size(); }
};

/// Builds list with every pair whose horizontal distance is below list.cutoff,
/// using a 2-D cell grid in x, y, on `threads` threads.  Deterministic: the
/// result does not depend on the thread count.
/// inner: a second, shorter-ranged list filled in the same grid search with the pairs of
/// `list` within inner->cutoff, in list's order (what filter_list would make of it; the
/// contact list from the near dipole list at every rebuild).  inner->half must equal
/// list.half and inner->cutoff must not exceed list.cutoff (std::invalid_argument).
void build_list(const State& s, const Box& box, NeighbourList& list, int threads = 1, NeighbourList* inner = nullptr);

/// Fills list with the pairs of `from` whose horizontal distance (at s) is below list.cutoff,
/// in from's order: a shorter-ranged list from a longer one built from the same positions,
/// without a second grid search.  (World gets its contact list from build_list's inner list in
/// the near list's own search; this is the reference that list is tested against.)  list.half
/// must equal from.half and list.cutoff must not exceed from.cutoff (std::invalid_argument).
void filter_list(const State& s, const Box& box, const NeighbourList& from, NeighbourList& list, int threads = 1);

/// True when some bead moved more than skin/2 horizontally from its reference position.
bool needs_rebuild(const State& s, double skin);

/// Wraps positions into [0, L) on periodic sides and stores reference positions.
void set_reference(State& s, const Box& box);

}  // namespace magbeads::sim
