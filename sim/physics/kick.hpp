// The closing half kick of a step (World's step 5, sim/physics/world.hpp), as one kernel over a range
// of beads, so that the last force pass of a step can run it on each block of beads it has
// just finished (while their forces and velocities are in cache) instead of a pass of its own.
//
// Why: at 10^5 beads a step's arrays no longer fit in the caches, and the closing kick's own
// pass streamed x, v, omega, F and T from memory again: 7.8 of ~80 ns per bead-step on one
// thread, against 1.6 ns at 2,000 beads (perf of scaling_bench; docs/benchmarks.md).  Run on a
// block of 64 beads right after the contact sums (or the near part's hand-over) it reads what
// the pass has just written.  Every bead gets the same operations in the same order as in the
// pass of its own, so the trajectory has the same bits (tests/physics/kick_test.cpp).
#pragma once

#include <algorithm>

#include "sim/model/state.hpp"
#include "sim/physics/parallel.hpp"

namespace magbeads::sim {

/// The coefficients of a closing kick: v += hm F, omega += hi T, and the impulses that close the
/// near and far blocks of the time-step split (0 away from a block's end; sim/physics/world.hpp).
struct ClosingKick {
  double hm = 0.0;        ///< dt / 2m [s/kg]
  double hi = 0.0;        ///< dt / 2I [s/(kg m^2)]
  double cn = 0.0;        ///< near block's closing impulse, m_near dt / 2m [s/kg] (0 unless it closes)
  double cf = 0.0;        ///< far block's closing impulse, k dt / 2m [s/kg] (0 unless it closes)
  bool impulses = false;  ///< a block closes: add cn G_near and cf G_far too
  double mass = 0.0;      ///< bead mass m [kg]
  double inertia = 0.0;   ///< bead moment of inertia I [kg m^2]
};

/// What the kick's checks found, per thread (one cache line each: threads write their own).
struct alignas(64) KickCheck {
  double poison = 0.0;  ///< sum of (x + y + z + v + omega) * 0 over the beads: 0 exactly while all is finite
  double ke2 = 0.0;     ///< the largest m v^2 + I omega^2 of a bead [J] (twice its kinetic energy)
};

/// A closing kick to run inside a force pass: its coefficients, and where each thread puts its
/// checks (checks[team_rank()], which the pass overwrites).
struct FusedKick {
  ClosingKick kick;
  KickCheck* checks = nullptr;
};

/// The closing kick of beads [begin, end) of s, vectorised; adds to c (poison summed, ke2 the
/// maximum).  Non-finite values are caught on the way: x * 0 is 0 for finite x and NaN for NaN
/// or Inf.
template <bool Impulses>
inline void closing_kick(State& s, const ClosingKick& k, int begin, int end, KickCheck& c) {
  const double hm = k.hm, hi = k.hi, cn = k.cn, cf = k.cf, m = k.mass, inertia = k.inertia;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict z = s.z.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  double* __restrict vz = s.vz.data();
  double* __restrict wx = s.wx.data();
  double* __restrict wy = s.wy.data();
  double* __restrict wz = s.wz.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  const double* __restrict fz = s.fz.data();
  const double* __restrict tx = s.tx.data();
  const double* __restrict ty = s.ty.data();
  const double* __restrict tz = s.tz.data();
  const double* __restrict gfx = s.ffx.data();
  const double* __restrict gfy = s.ffy.data();
  const double* __restrict gfz = s.ffz.data();
  const double* __restrict gnx = s.nfx.data();
  const double* __restrict gny = s.nfy.data();
  const double* __restrict gnz = s.nfz.data();
  double p = 0.0, e = 0.0;
#pragma omp simd reduction(+ : p) reduction(max : e)
  for (int i = begin; i < end; ++i) {
    vx[i] += hm * fx[i];
    vy[i] += hm * fy[i];
    vz[i] += hm * fz[i];
    wx[i] += hi * tx[i];
    wy[i] += hi * ty[i];
    wz[i] += hi * tz[i];
    if constexpr (Impulses) {
      vx[i] += cn * gnx[i];
      vy[i] += cn * gny[i];
      vz[i] += cn * gnz[i];
      vx[i] += cf * gfx[i];
      vy[i] += cf * gfy[i];
      vz[i] += cf * gfz[i];
    }
    p += (x[i] + y[i] + z[i] + vx[i] + vy[i] + vz[i] + wx[i] + wy[i] + wz[i]) * 0.0;
    e = std::max(e, m * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]) +
                        inertia * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]));
  }
  c.poison += p;
  c.ke2 = std::max(c.ke2, e);
}

inline void closing_kick(State& s, const ClosingKick& k, int begin, int end, KickCheck& c) {
  if (k.impulses)
    closing_kick<true>(s, k, begin, end, c);
  else
    closing_kick<false>(s, k, begin, end, c);
}

/// The block of beads a fused kick runs on at once: small enough that the block's arrays are
/// still in L1 after the pass's work on it (15 arrays x 64 x 8 B = 7.5 kB).
inline constexpr int kKickBlock = 64;

/// The last loop of a force pass over this thread's beads: forces(b0, b1) finishes the forces
/// of beads [b0, b1); with a fused kick, on blocks of kKickBlock beads, each followed by its
/// closing kick, the thread's checks then in kick->checks[team_rank()]; without, one call for
/// the whole share.
template <class Forces>
inline void forces_then_kick(State& s, const FusedKick* kick, Share beads, Forces&& forces) {
  const int block = kick ? kKickBlock : beads.end - beads.begin;
  KickCheck check;
  for (int b0 = beads.begin; b0 < beads.end; b0 += block) {
    const int b1 = std::min(b0 + block, beads.end);
    forces(b0, b1);
    if (kick) closing_kick(s, kick->kick, b0, b1, check);
  }
  if (kick) kick->checks[team_rank()] = check;
}

}  // namespace magbeads::sim
