// Design note: the force passes and the two pair loops.
//
// The laws themselves are in laws.hpp: DipoleLaw (Eq. 2) and ContactLaw (Eq. 3-5), each
// one small evaluator (HOOMD's pattern).  One pair loop (pair_loop in forces.cpp) streams a
// full Verlet list bead by bead and sums the force and torque on bead i only: no scattered
// writes, so it threads without changing any bead's summation order, and results are
// bit-identical for every thread count.  It runs the contacts, and the reference dipole sum;
// the run's dipole sum uses the same law in the cluster-pair layout of cluster.hpp, which is
// faster.  Walls (sandpaper floor, lid, sides) are a per-bead pass, vectorised and
// branch-free for floor and lid; the floor contacts are found in parallel, and the new ones
// draw their sandpaper normals from State::rng serially, in bead order.
#pragma once

#include <cmath>
#include <cstdint>

#include "sim/model/params.hpp"
#include "sim/model/state.hpp"
#include "sim/physics/laws.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim {

struct FusedKick;  // the step's closing kick, run inside the last force pass (kick.hpp)

/// Cell kinematics at time t: z_cell(t) = A sin(2 pi f t + phi0) (Sec. II).
struct CellMotion {
  double z = 0.0;  ///< z_cell [m]
  double v = 0.0;  ///< dz_cell/dt [m/s]
};
/// Evaluates the cell motion.
CellMotion cell_motion(const CellParams& c, const Derived& d, double t);

/// Sandpaper normal (Eq. 6): uniform on the spherical cap of half-angle alpha
/// around e_z, i.e. cos(theta) uniform in [cos alpha, 1], azimuth uniform.
void sample_cap(Rng& rng, double alpha, double& nx, double& ny, double& nz);
/// The same with width = 1 - cos(alpha) given (the wall pass computes it once, not per draw).
void sample_cap_width(Rng& rng, double width, double& nx, double& ny, double& nz);
/// Sandpaper normal with its polar angle uniform in [0, alpha] and a uniform azimuth
/// (contact.floor_tilt: angle, a reading of Eq. 6).
void sample_tilt_angle(Rng& rng, double alpha, double& nx, double& ny, double& nz);

/// What a force evaluation measured on the way.
struct ForceStats {
  double max_overlap = 0.0;    ///< largest overlap |delta| [m] over all contacts
  int max_overlap_bead = -1;   ///< a bead of that contact
  int contacts = 0;            ///< bead-bead contacts
  int wall_contacts = 0;       ///< bead-wall contacts
  double spring_energy = 0.0;  ///< sum of k_n delta^2 / 2 over contacts [J]
};

/// Everything the force evaluation needs that does not change during a step.
struct ForceContext {
  const Model* p = nullptr;
  const Derived* d = nullptr;
  Box box;
  int threads = 1;
};

/// Per-bead tallies a force pass writes (bead i only), reduced in bead order
/// afterwards so that the totals do not depend on the thread count.
struct Tally {
  std::vector<double> overlap;        ///< largest overlap |delta| of bead i [m]
  std::vector<double> spring;         ///< spring energy k delta^2/2 of bead i's contacts [J]
  std::vector<int> contacts;          ///< contacts of bead i
  std::vector<std::uint8_t> at_side;  ///< the wall pass's scratch: bead i within R of a side wall
  void reset(std::size_t n) {
    overlap.assign(n, 0.0);
    spring.assign(n, 0.0);
    contacts.assign(n, 0);
    at_side.assign(n, 0);
  }
};

/// What the one-sided contact pass keeps for a full contact list: its pairs (i, j), i < j, once
/// each ("half" entries, in the order of i's row), and for every entry of the full list the
/// half entry of its pair.  Indexed once per list build (index_contact_pairs).
struct ContactPairs {
  std::vector<std::int32_t> hi, hj;  ///< half entry -> its beads i < j
  std::vector<std::int32_t> half;    ///< full-list entry -> the half entry of its pair
  std::vector<std::uint8_t> touch;   ///< per half entry: the pair is in contact this step (scratch)
  std::vector<std::int32_t> slot;    ///< per half entry in contact: its contact's place below (scratch)
  /// Per-step scratch, one place per half entry (each thread fills the places of its own share
  /// of the half entries from its first, so that its contacts lie contiguous): the contacts
  /// (i, j), then their force on i [N], torque on either bead (the same on both) [N m], overlap
  /// |r| - a < 0 [m].  Kept apart from `touch` so that the sums read only the contacts.
  std::vector<std::int32_t> ci, cj;
  std::vector<double> fx, fy, fz, tx, ty, tz, delta;
};
/// Indexes a full, symmetric list for the one-sided pass (after every list build).
void index_contact_pairs(const NeighbourList& full, ContactPairs& cp, int threads = 1);
/// The same forces, torques and tallies as reference::add_contact_forces (reference.hpp), bit for bit, evaluating each
/// contact once (from its lower-numbered bead) and handing it to the other bead negated.
/// kick: when the contacts are the step's last forces, the step's closing kick (sim/physics/kick.hpp),
/// run on each block of beads as soon as its sums are in; each thread's checks go to
/// kick->checks[team_rank()].
void add_contact_forces(const ForceContext& ctx, const NeighbourList& full, ContactPairs& cp, State& s, Tally& tally,
                        const FusedKick* kick = nullptr);
/// Sandpaper floor (Eq. 6), lid and side walls at time t, and gravity.  Starts
/// and ends floor contacts first; new ones draw their tilted normals serially, in bead order.
/// Called inside a parallel region (sim/physics/parallel.hpp) it ends without a barrier: the caller
/// meets one before it reads the forces or the tallies.
/// overwrite: the beads' forces and torques are set to these instead (the first pass of an
/// evaluation, which then needs no zeroing pass before it).  Where no bead can touch floor and
/// lid at once (h - xi >= a) one contact law is evaluated per bead, for the plate it is nearer;
/// both_plates: both for every bead anyway (the reference that evaluation is tested against).
void add_wall_forces(const ForceContext& ctx, double t, State& s, Tally& walls, bool overwrite = false,
                     bool both_plates = false);
/// One block of TallyPart::beads consecutive beads' part of the ForceStats, each summed in bead
/// order (one cache line per block, so that the threads' blocks share none).
struct alignas(64) TallyPart {
  static constexpr int beads = 64;
  double max_overlap;  ///< [m]
  double pspring;      ///< the pair tallies' spring energy, each contact twice [J]
  double wspring;      ///< the wall tallies' [J]
  int max_bead;        ///< the block's first bead with max_overlap (-1: none)
  int pc, wc;          ///< pair tallies' contacts (each twice), wall contacts
};
/// The blocks' parts of the tallies, for a team (sim/physics/parallel.hpp): each thread sums the
/// blocks of its share of the beads (no barrier at its end).  parts is sized by the caller to
/// ceil(n / TallyPart::beads).  The result does not depend on the thread count.
void reduce_tally_parts(const Tally& pairs, const Tally& walls, std::vector<TallyPart>& parts);
/// The parts summed into st in block order (bead-bead contacts counted once, from `pairs`,
/// wall contacts from `walls`).
void combine_tally_parts(const std::vector<TallyPart>& parts, ForceStats& st);

}  // namespace magbeads::sim
