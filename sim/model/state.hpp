// Design note: the mutable state of a run, one array per quantity.
//
// Everything a run needs to continue exactly lives here and nowhere else: bead
// kinematics, forces of the last evaluation (the integrator's first half kick
// uses them), per-contact state (the sandpaper normal of each floor contact),
// the random-number generator, the step counter, and the neighbour-list
// reference positions (a rebuild happens when a bead has moved more than
// skin/2 from them, and the moment of a rebuild changes summation order).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace magbeads::sim {

/// xoshiro256** 1.0 (Blackman & Vigna), a small generator whose whole state is
/// four words, so a checkpoint stores it exactly.
struct Rng {
  std::array<std::uint64_t, 4> s{};  ///< generator state

  /// Seeds the state from one 64-bit seed through splitmix64.
  explicit Rng(std::uint64_t seed = 1);
  /// Next 64 random bits.
  std::uint64_t next();
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Standard normal deviate (Box-Muller, one of the pair; no cached state).
  double normal();
};

/// Mutable simulation state.  Arrays are indexed by bead; bead i has id i.
struct State {
  std::vector<double> x, y, z;     ///< position [m], lab frame (the cell moves by z_cell(t))
  std::vector<double> vx, vy, vz;  ///< velocity [m/s]
  std::vector<double> wx, wy, wz;  ///< angular velocity [rad/s]
  std::vector<double> fx, fy, fz;  ///< total force of the last evaluation [N]
  std::vector<double> tx, ty, tz;  ///< total torque of the last evaluation [N m]
  /// Far-field dipole force of the last far evaluation [N] (Eq. 2 beyond the near split), used
  /// only with multiple time stepping (magnetic.far_every > 1); then f* above excludes it.
  std::vector<double> ffx, ffy, ffz;
  /// Near-field dipole force of the last near evaluation [N] (Eq. 2 within the near split), used
  /// only with magnetic.near_every > 1; then f* above excludes it too.
  std::vector<double> nfx, nfy, nfz;

  /// Per-contact state of the sandpaper floor (Eq. 6): nonzero while bead i touches it (2 from
  /// the step its contact starts until the next step's wall pass, 1 after).
  std::vector<std::uint8_t> floor_contact;
  /// Tilted contact normal of bead i's current floor contact, drawn when it starts.
  std::vector<double> floor_nx, floor_ny, floor_nz;

  /// Neighbour-list reference positions [m] (horizontal positions at the last rebuild).
  std::vector<double> ref_x, ref_y;
  /// The far dipole part's cluster-list reference positions [m] (horizontal positions at its
  /// last build; neighbour.far_skin).  Empty: the list is built from ref_x, ref_y.
  std::vector<double> far_ref_x, far_ref_y;
  /// True once ref_x/ref_y hold a list build's positions: a World made from this
  /// state rebuilds its lists from them, so a restart continues bit for bit.
  bool has_reference = false;

  double t = 0.0;         ///< simulated time [s]
  std::int64_t step = 0;  ///< steps taken
  Rng rng;                ///< every random draw of the run comes from here

  /// Number of beads.
  std::size_t size() const { return x.size(); }
  /// Resizes every per-bead array to n, zero-filled (floor normals point up).
  void resize(std::size_t n);
};

/// `out` becomes `in` with its beads renumbered: out's per-bead arrays hold in's beads in
/// `order` (out.q[k] = in.q[order[k]]; order a permutation of 0..n-1), its other members are
/// in's.  An optional array that is empty in `in` (far_ref_x, ...) stays empty.
void permute_state(const State& in, const std::vector<std::int32_t>& order, State& out);
/// The same renumbering of s in place, through one scratch array of n doubles (`buf`, kept
/// between calls: no allocation once it has grown).
void permute_state_in_place(State& s, const std::vector<std::int32_t>& order, std::vector<double>& buf);
/// The inverse renumbering: out.q[order[k]] = in.q[k].
void unpermute_state(const State& in, const std::vector<std::int32_t>& order, State& out);

/// FNV-1a hash of every bit of the state's kinematics, contacts, RNG and clock:
/// equal hashes mean bit-identical runs.
std::uint64_t state_hash(const State& s);

}  // namespace magbeads::sim
