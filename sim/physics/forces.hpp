// Design note: the force laws and the two pair loops.
//
// Each force law is one small evaluator (HOOMD's pattern): DipoleLaw (Eq. 2)
// and ContactLaw (Eq. 3-5).  One pair loop (pair_loop in forces.cpp) streams a
// full Verlet list bead by bead and sums the force and torque on bead i only:
// no scattered writes, so it threads without changing any bead's summation
// order, and results are bit-identical for every thread count.  It runs the
// contacts, and the reference dipole sum; the run's dipole sum uses the same
// DipoleLaw in the cluster-pair layout of cluster.hpp, which is faster.  Each pair is evaluated from both sides; the laws are written
// so that swapping i and j negates every input exactly, hence F_ji = -F_ij to
// the last bit and momentum is conserved exactly.  Walls (sandpaper floor, lid,
// sides) are a per-bead pass, vectorised and branch-free for floor and lid; the
// floor contacts are found in parallel, and the new ones draw their sandpaper
// normals from State::rng serially, in bead order.
#pragma once

#include <cmath>
#include <cstdint>

#include "sim/physics/kick.hpp"
#include "sim/physics/neighbour.hpp"
#include "sim/model/params.hpp"
#include "sim/model/state.hpp"

namespace magbeads::sim {

/// Induced-dipole pair force, Eq. 2, for moments m e_z on both beads.
struct DipoleLaw {
  double k = 0.0;    ///< K = 3 mu0 m^2 / (4 pi) [N m^4] (Eq. 2 prefactor times r^4)
  double rc2 = 0.0;  ///< squared cutoff r_c^2 [m^2]

  /// Law for field b [T] with moment per tesla mpt [A m^2/T] (Eq. 1) and cutoff rc [m].
  static DipoleLaw make(double b, double mpt, double rc) {
    const double m = mpt * b;  // Eq. 1
    return {3.0 * constants::mu0 * m * m / (4.0 * constants::pi), rc * rc};
  }

  /// Force on bead j from bead i [N], r = r_j - r_i = (dx, dy, dz), r2 = |r|^2; zero beyond r_c.
  /// Eq. 2: F = K / r^4 [n + 2 (n.e_z) e_z - 5 (n.e_z)^2 n]
  ///          = K / r^5 [(1 - 5 dz^2/r^2) r + 2 dz e_z].
  inline void force(double dx, double dy, double dz, double r2, double& fx, double& fy,
                    double& fz) const {
    const double inv_r2 = 1.0 / r2;
    const double inv_r = std::sqrt(inv_r2);
    const double s = r2 < rc2 ? k * inv_r2 * inv_r2 * inv_r : 0.0;
    const double c = s * (1.0 - 5.0 * dz * dz * inv_r2);
    fx = c * dx;
    fy = c * dy;
    fz = c * dz + 2.0 * s * dz;
  }

  /// Pair energy [J], U = (K/3) (1 - 3 (n.e_z)^2) / r^3, whose gradient is Eq. 2; zero beyond r_c.
  double energy(double dz, double r2) const {
    if (r2 >= rc2) return 0.0;
    const double r = std::sqrt(r2);
    return k / 3.0 * (1.0 - 3.0 * dz * dz / r2) / (r2 * r);
  }
};

/// Split of the dipole pair potential for multiple time stepping (not in the paper; docs/accuracy.md).
///
/// U = U S(r) + U (1 - S(r)): the near part U S is integrated every step with the
/// contacts, the far part U (1 - S) every k steps as an impulse (r-RESPA).  S = 1 below
/// r_in = r_s - w, 0 beyond r_s, and 1 - u^3 (10 - 15u + 6u^2) with u = (r - r_in)/w between
/// (C2: the split forces stay C1, so neither part has a kink that the integrators would see).
/// Splitting the potential, not the force, keeps each part a gradient, so each part
/// conserves energy on its own and the impulse scheme stays symplectic:
///   F_near(j) = S F(j) - U S'(r) r/|r|,   F_far(j) = F(j) - F_near(j) = (1 - S) F(j) + U S'(r) r/|r|.
struct DipoleSplit {
  double r_in = 0.0;   ///< r_s - w [m]: pairs closer are wholly near
  double r_out = 0.0;  ///< r_s [m]: pairs farther are wholly far
  double inv_w = 0.0;  ///< 1/w [1/m]

  static DipoleSplit make(double near_cutoff, double width) {
    return {near_cutoff - width, near_cutoff, 1.0 / width};
  }
  /// S(r) [1] and dS/dr [1/m] (clamped outside the switching region).
  inline void at(double r, double& S, double& dS) const {
    double u = (r - r_in) * inv_w;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    S = 1.0 - u * u * u * (10.0 + u * (6.0 * u - 15.0));
    dS = -30.0 * u * u * (1.0 - u) * (1.0 - u) * inv_w;
  }
};

/// Near (Far = false) or far (Far = true) part of the Eq. 2 force on bead j from bead i, for
/// r = r_j - r_i within the cutoff (the caller masks r >= r_c); see DipoleSplit.
template <bool Far>
inline void split_dipole_force(const DipoleLaw& law, const DipoleSplit& sp, double dx, double dy, double dz,
                               double r2, double& fx, double& fy, double& fz) {
  const double inv_r2 = 1.0 / r2;
  const double inv_r = std::sqrt(inv_r2);
  const double s = law.k * inv_r2 * inv_r2 * inv_r;               // K / r^5 (Eq. 2)
  const double c = s * (1.0 - 5.0 * dz * dz * inv_r2);
  const double u = law.k / 3.0 * (1.0 - 3.0 * dz * dz * inv_r2) * inv_r2 * inv_r;  // pair energy U
  double S, dS;
  sp.at(r2 * inv_r, S, dS);
  const double g = Far ? 1.0 - S : S;
  const double h = (Far ? u : -u) * dS * inv_r;
  fx = (g * c + h) * dx;
  fy = (g * c + h) * dy;
  fz = (g * c + h) * dz + 2.0 * g * s * dz;
}

/// Normal and tangential contact force of one contact (Eq. 3-5).
///
/// Normal (Eq. 4): F_n = -k_n delta - gamma_n d(delta)/dt along the contact
/// normal, delta < 0 the overlap.  The dashpot is NOT clamped: near the end of
/// a contact F_n may turn slightly tensile (at most gamma_n times the
/// separation speed), which keeps e = exp(-pi zeta/sqrt(1 - zeta^2)) exact for
/// the restitution that gamma_n was derived from (params.cpp).
///
/// Tangential (Eq. 5): F_t = -k_t u_t, |F_t| <= mu |F_n|, with u_t the slip
/// velocity of the contact points.  With the paper's k_t = 1e6 N s/m,
/// k_t dt / m_t is ~1e6 at dt = 1e-5 s, so an explicit update would reverse
/// the slip every step.  We integrate the viscous law implicitly (backward
/// Euler over one kick of the leapfrog): u' = u - F_t dt / m_t with
/// F_t = -k_t u', hence F_t = -k_t u / (1 + k_t dt / m_t), where m_t is the
/// effective mass of the slip (m/7 bead-bead, 2m/7 bead-wall for solid
/// spheres).  The slip u' = u / (1 + k_t dt/m_t) keeps its sign: the force can
/// stop a slip within one step but never reverse it.  Coulomb's bound then
/// caps the magnitude.
struct ContactLaw {
  double k_n = 0.0;    ///< k_n [N/m] (Eq. 4)
  double gamma = 0.0;  ///< gamma_n [kg/s] of this contact kind (Eq. 4)
  double mu = 0.0;     ///< mu [1] (Eq. 5)
  double kt_eff = 0.0; ///< k_t / (1 + k_t dt / m_t) [N s/m], the implicit tangential constant (Eq. 5)

  static ContactLaw make(double kn, double gamma_n, double mu, double kt, double dt, double mt) {
    return {kn, gamma_n, mu, kt / (1.0 + kt * dt / mt)};
  }

  /// Normal force magnitude [N] for overlap delta [m] (< 0) and rate d(delta)/dt [m/s] (Eq. 4).
  double normal(double delta, double ddelta) const { return -k_n * delta - gamma * ddelta; }

  /// Tangential force [N] on the body whose contact point slips at u_t = (ux, uy, uz) [m/s]
  /// relative to the other, given |F_n| (Eq. 5, implicit, Coulomb-bounded).
  void tangential(double ux, double uy, double uz, double fn_abs, double& ftx, double& fty,
                  double& ftz) const {
    const double sx = -kt_eff * ux, sy = -kt_eff * uy, sz = -kt_eff * uz;
    const double mag2 = sx * sx + sy * sy + sz * sz;
    const double cap = mu * fn_abs;
    // Branch-free (a select, not a jump), so that the loops around it vectorise; the
    // uncapped force is multiplied by exactly 1.
    const double scale = mag2 > cap * cap ? cap / std::sqrt(mag2) : 1.0;
    ftx = sx * scale;
    fty = sy * scale;
    ftz = sz * scale;
  }
};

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
  double max_overlap = 0.0;   ///< largest overlap |delta| [m] over all contacts
  int max_overlap_bead = -1;  ///< a bead of that contact
  int contacts = 0;           ///< bead-bead contacts
  int wall_contacts = 0;      ///< bead-wall contacts
  double spring_energy = 0.0; ///< sum of k_n delta^2 / 2 over contacts [J]
};

/// Everything the force evaluation needs that does not change during a step.
struct ForceContext {
  const Params* p = nullptr;
  const Derived* d = nullptr;
  Box box;
  int threads = 1;
};

/// Per-bead tallies a force pass writes (bead i only), reduced in bead order
/// afterwards so that the totals do not depend on the thread count.
struct Tally {
  std::vector<double> overlap;   ///< largest overlap |delta| of bead i [m]
  std::vector<double> spring;    ///< spring energy k delta^2/2 of bead i's contacts [J]
  std::vector<int> contacts;     ///< contacts of bead i
  std::vector<std::uint8_t> at_side;  ///< the wall pass's scratch: bead i within R of a side wall
  void reset(std::size_t n) {
    overlap.assign(n, 0.0);
    spring.assign(n, 0.0);
    contacts.assign(n, 0);
    at_side.assign(n, 0);
  }
};

/// Dipole forces (Eq. 2) from a full Verlet list, added to s.f*; runs on ctx.threads threads,
/// bit-identical for every thread count.  The plain reference implementation: World uses
/// the cluster-pair layout (cluster.hpp), which tests compare against this.
void add_dipole_forces(const ForceContext& ctx, const DipoleLaw& law, const NeighbourList& full,
                       State& s);
/// Total dipolar potential energy [J] of the pairs in the full list (each pair once).
double dipole_energy(const ForceContext& ctx, const DipoleLaw& law, const NeighbourList& full,
                     const State& s);
/// Bead-bead contact forces and torques (Eq. 3-5) from the full contact-range list;
/// adds each contact to both beads' tallies.  Evaluates each contact from both beads: the
/// plain reference of the one-sided pass below.
void add_contact_forces(const ForceContext& ctx, const NeighbourList& full, State& s, Tally& tally);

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
/// The same forces, torques and tallies as add_contact_forces, bit for bit, evaluating each
/// contact once (from its lower-numbered bead) and handing it to the other bead negated.
/// kick: when the contacts are the step's last forces, the step's closing kick (sim/physics/kick.hpp),
/// run on each block of beads as soon as its sums are in; each thread's checks go to
/// kick->checks[team_rank()].
void add_contact_forces(const ForceContext& ctx, const NeighbourList& full, ContactPairs& cp, State& s,
                        Tally& tally, const FusedKick* kick = nullptr);
/// The same, plus the near part of the dipole forces (DipoleSplit) of the pairs in the same
/// list, in the same pass (the list must reach r_s + skin): the plain reference of the near
/// per-bead list kernel (add_near_dipole_forces_listed, near.hpp), which World uses.
void add_contact_and_near_dipole_forces(const ForceContext& ctx, const NeighbourList& full, const DipoleLaw& law,
                                        const DipoleSplit& split, State& s, Tally& tally);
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
