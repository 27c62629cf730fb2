// Design note: the force laws, each written once.
//
// Eq. 2 (DipoleLaw, with its energy), the switch S(r) of the near/far split (DipoleSplit) and
// the contact law of Eq. 3-5 (ContactLaw).  The dipole law is written on a lane type
// (lanes.hpp: a double, a float, or an AVX-512 register of eight doubles or sixteen floats),
// so that the reference pair loop (forces.cpp), the near kernels (near.cpp) and the far
// kernels (cluster.cpp) run the same arithmetic in the same order and differ only in how
// they gather pairs and sum forces.  Each pair is evaluated from both sides; the laws are
// written so that swapping i and j negates every input exactly, hence F_ji = -F_ij to the
// last bit and momentum is conserved exactly.
#pragma once

#include <cmath>

#include "sim/model/params.hpp"
#include "sim/physics/lanes.hpp"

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
  inline void force(double dx, double dy, double dz, double r2, double& fx, double& fy, double& fz) const;

  /// Pair energy [J], U = (K/3) (1 - 3 (n.e_z)^2) / r^3, whose gradient is Eq. 2; zero beyond r_c.
  inline double energy(double dz, double r2) const;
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

  static DipoleSplit make(double near_cutoff, double width) { return {near_cutoff - width, near_cutoff, 1.0 / width}; }
  /// S(r) [1] and dS/dr [1/m] (clamped outside the switching region).
  inline void at(double r, double& S, double& dS) const;
};

namespace law {

/// The constants of Eq. 2 in lanes: K [N m^4] and K/3.
template <class V>
struct Dipole {
  V k, k3;
  explicit Dipole(const DipoleLaw& l) : k(lanes::splat<V>(l.k)), k3(lanes::splat<V>(l.k / 3.0)) {}
};

/// Eq. 2 for pairs r = r_j - r_i, from dz and 1/r, 1/r^2 (lanes::inverse_root of r^2):
///   F(j) = K / r^4 [n + 2 (n.e_z) e_z - 5 (n.e_z)^2 n] = s [(1 - 5 dz^2/r^2) r + 2 dz e_z],
/// s = K / r^5; c = s (1 - 5 dz^2/r^2) is the coefficient of r.
template <class V>
struct Eq2 {
  V s;      ///< K / r^5 [N/m]
  V dz2r2;  ///< dz^2 / r^2 [1]
  V c;      ///< s (1 - 5 dz^2/r^2) [N/m]
  Eq2(V k, V dz, V ir, V ir2)
      : s(k * ((ir2 * ir2) * ir)),
        dz2r2((dz * dz) * ir2),
        c(s * lanes::fnmadd(lanes::splat<V>(5.0), dz2r2, lanes::splat<V>(1.0))) {}
  /// The pair energy U = (K/3) (1 - 3 dz^2/r^2) / r^3 [J], whose gradient is Eq. 2; k3 = K/3.
  V energy(V k3, V ir, V ir2) const {
    return k3 * (lanes::fnmadd(lanes::splat<V>(3.0), dz2r2, lanes::splat<V>(1.0)) * (ir2 * ir));
  }
};

/// A pair's force on j as coefficients of r: F(j) = (xy dx, xy dy, z dz) [N].
template <class V>
struct PairCoef {
  V xy, z;
};

/// The whole of Eq. 2.
template <class V>
inline PairCoef<V> full(const Eq2<V>& e) {
  return {e.c, lanes::fmadd(lanes::splat<V>(2.0), e.s, e.c)};
}

/// The switch of DipoleSplit in lanes: with u = clamp((r - r_in)/w, 0, 1),
///   1 - S(r) = u^3 (10 - 15u + 6u^2),   S'(r) = -30 u^2 (1 - u)^2 / w.
template <class V>
struct Switch {
  V r_in, inv_w, m30_inv_w;
  explicit Switch(const DipoleSplit& sp)
      : r_in(lanes::splat<V>(sp.r_in)),
        inv_w(lanes::splat<V>(sp.inv_w)),
        m30_inv_w(lanes::splat<V>(-30.0 * sp.inv_w)) {}
  /// 1 - S [1] and S' [1/m] at distance r [m].
  void at(V r, V& one_minus_s, V& ds) const {
    V u = (r - r_in) * inv_w;
    u = lanes::vmin(lanes::vmax(u, lanes::splat<V>(0.0)), lanes::splat<V>(1.0));
    const V u2 = u * u, v = lanes::splat<V>(1.0) - u;
    one_minus_s = (u2 * u) *
                  lanes::fmadd(lanes::fmadd(lanes::splat<V>(6.0), u, lanes::splat<V>(-15.0)), u, lanes::splat<V>(10.0));
    ds = m30_inv_w * (u2 * (v * v));
  }
};

/// The near (Far = false) or far (Far = true) part of Eq. 2 under the switch (DipoleSplit):
///   near  S F - U S' r/|r|,   far  (1 - S) F + U S' r/|r|,
/// for pairs at r = r2 ir, within the cutoff (the caller masks r >= r_c).
template <bool Far, class V>
inline PairCoef<V> split(const Eq2<V>& e, const Dipole<V>& d, const Switch<V>& sw, V r2, V ir, V ir2) {
  V g, ds;
  sw.at(r2 * ir, g, ds);
  if constexpr (!Far) g = lanes::splat<V>(1.0) - g;  // S
  const V uds = e.energy(d.k3, ir, ir2) * ds;
  const V h = Far ? uds * ir : uds * (lanes::splat<V>(0.0) - ir);
  const V xy = lanes::fmadd(g, e.c, h);
  return {xy, lanes::fmadd(lanes::splat<V>(2.0) * g, e.s, xy)};
}

}  // namespace law

inline void DipoleLaw::force(double dx, double dy, double dz, double r2, double& fx, double& fy, double& fz) const {
  double ir, ir2;
  lanes::inverse_root(r2, ir, ir2);
  const law::PairCoef<double> f = law::full(law::Eq2<double>(r2 < rc2 ? k : 0.0, dz, ir, ir2));
  fx = f.xy * dx;
  fy = f.xy * dy;
  fz = f.z * dz;
}

inline double DipoleLaw::energy(double dz, double r2) const {
  if (r2 >= rc2) return 0.0;
  double ir, ir2;
  lanes::inverse_root(r2, ir, ir2);
  return law::Eq2<double>(k, dz, ir, ir2).energy(k / 3.0, ir, ir2);
}

inline void DipoleSplit::at(double r, double& S, double& dS) const {
  double g;
  law::Switch<double>(*this).at(r, g, dS);
  S = 1.0 - g;
}

/// Near (Far = false) or far (Far = true) part of the Eq. 2 force on bead j from bead i, for
/// r = r_j - r_i within the cutoff (the caller masks r >= r_c); see DipoleSplit.
template <bool Far, class V>
inline void split_dipole_force(const DipoleLaw& l, const DipoleSplit& sp, V dx, V dy, V dz, V r2, V& fx, V& fy, V& fz) {
  V ir, ir2;
  lanes::inverse_root(r2, ir, ir2);
  const law::Dipole<V> d(l);
  const law::PairCoef<V> f = law::split<Far>(law::Eq2<V>(d.k, dz, ir, ir2), d, law::Switch<V>(sp), r2, ir, ir2);
  fx = f.xy * dx;
  fy = f.xy * dy;
  fz = f.z * dz;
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
  double k_n = 0.0;     ///< k_n [N/m] (Eq. 4)
  double gamma = 0.0;   ///< gamma_n [kg/s] of this contact kind (Eq. 4)
  double mu = 0.0;      ///< mu [1] (Eq. 5)
  double kt_eff = 0.0;  ///< k_t / (1 + k_t dt / m_t) [N s/m], the implicit tangential constant (Eq. 5)

  static ContactLaw make(double kn, double gamma_n, double mu, double kt, double dt, double mt) {
    return {kn, gamma_n, mu, kt / (1.0 + kt * dt / mt)};
  }

  /// Normal force magnitude [N] for overlap delta [m] (< 0) and rate d(delta)/dt [m/s] (Eq. 4).
  double normal(double delta, double ddelta) const { return -k_n * delta - gamma * ddelta; }

  /// Tangential force [N] on the body whose contact point slips at u_t = (ux, uy, uz) [m/s]
  /// relative to the other, given |F_n| (Eq. 5, implicit, Coulomb-bounded).
  void tangential(double ux, double uy, double uz, double fn_abs, double& ftx, double& fty, double& ftz) const {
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

}  // namespace magbeads::sim
