// The closing half kick of a step (World's step 5, sim/world.hpp), as one kernel over a range
// of beads, so that the last force pass of a step can run it on each block of beads it has
// just finished (while their forces and velocities are in cache) instead of a pass of its own.
//
// Why: at 10^5 beads a step's arrays no longer fit in the caches, and the closing kick's own
// pass streamed x, v, omega, F and T from memory again: 7.8 of ~80 ns per bead-step on one
// thread, against 1.6 ns at 2,000 beads (perf of scaling_bench, seventh session).  Run on a
// block of 64 beads right after the contact sums (or the near part's hand-over) it reads what
// the pass has just written.  Every bead gets the same operations in the same order as in the
// pass of its own, so the trajectory has the same bits (tests/kick_test.cpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "sim/neighbour.hpp"
#include "sim/parallel.hpp"
#include "sim/state.hpp"

namespace magbeads::sim {

/// The coefficients of a closing kick: v += hm F, omega += hi T, and the impulses that close the
/// near and far blocks of the time-step split (0 away from a block's end; sim/world.hpp).
struct ClosingKick {
  double hm = 0.0;       ///< dt / 2m [s/kg]
  double hi = 0.0;       ///< dt / 2I [s/(kg m^2)]
  double cn = 0.0;       ///< near block's closing impulse, m_near dt / 2m [s/kg] (0 unless it closes)
  double cf = 0.0;       ///< far block's closing impulse, k dt / 2m [s/kg] (0 unless it closes)
  bool impulses = false; ///< a block closes: add cn G_near and cf G_far too
  double mass = 0.0;     ///< bead mass m [kg]
  double inertia = 0.0;  ///< bead moment of inertia I [kg m^2]
};

/// What the kick's checks found, per thread (one cache line each: threads write their own).
struct alignas(64) KickCheck {
  double poison = 0.0;  ///< sum of (x + y + z + v + omega) * 0 over the beads: 0 exactly while all is finite
  double ke2 = 0.0;     ///< the largest m v^2 + I omega^2 of a bead [J] (twice its kinetic energy)
  int moved = 0;        ///< the next step's drift, where it ran here: bit 1 a bead left its skin, bit 2 its far skin
};

/// The opening of a step (World's steps 0-3, sim/world.hpp): the blocks' opening impulses,
/// the half kick with the last forces, the drift with the mid-step velocity, and the skin
/// checks.  Run by the step itself, or, fused, by the previous step's closing kick on each of
/// its blocks (the forces it reads are the ones that kick has just used: nothing in between
/// changes them).
struct Drift {
  double dt = 0.0;       ///< time step [s]
  double hm = 0.0;       ///< dt / 2m [s/kg]
  double hi = 0.0;       ///< dt / 2I [s/(kg m^2)]
  double cf = 0.0;       ///< far block's opening impulse, k dt / 2m [s/kg] (0 unless it opens)
  double cn = 0.0;       ///< near block's opening impulse, m_near dt / 2m [s/kg] (0 unless it opens)
  bool open = false;     ///< a block opens: add cf G_far and cn G_near first
  bool far_check = false;///< check the far list's skin too (before a far evaluation)
  double lim2 = 0.0;     ///< (skin / 2)^2 [m^2]
  double lim2_far = 0.0; ///< (far_skin / 2)^2 [m^2]
  Box box;               ///< the cell's sides (minimum image for the far skin)
};

/// The drift of beads [begin, end): returns bit 1 if one left its skin (the Verlet lists stay
/// valid while every bead is within skin/2, horizontally, of its position at the last build),
/// bit 2 if one left its far skin.  The impulse arrays are read only at a block's opening (3
/// steps in 4 with the defaults go without), the far skin only before a far evaluation.
template <bool Open, bool Far>
inline int drift(State& s, const Drift& d, int begin, int end) {
  double* __restrict x = s.x.data(); double* __restrict y = s.y.data(); double* __restrict z = s.z.data();
  double* __restrict vx = s.vx.data(); double* __restrict vy = s.vy.data(); double* __restrict vz = s.vz.data();
  double* __restrict wx = s.wx.data(); double* __restrict wy = s.wy.data(); double* __restrict wz = s.wz.data();
  const double* __restrict fx = s.fx.data(); const double* __restrict fy = s.fy.data(); const double* __restrict fz = s.fz.data();
  const double* __restrict tx = s.tx.data(); const double* __restrict ty = s.ty.data(); const double* __restrict tz = s.tz.data();
  const double* __restrict gfx = s.ffx.data(); const double* __restrict gfy = s.ffy.data(); const double* __restrict gfz = s.ffz.data();
  const double* __restrict gnx = s.nfx.data(); const double* __restrict gny = s.nfy.data(); const double* __restrict gnz = s.nfz.data();
  const double* __restrict rx = s.ref_x.data(); const double* __restrict ry = s.ref_y.data();
  const double* __restrict frx = s.far_ref_x.data(); const double* __restrict fry = s.far_ref_y.data();
  const double dt = d.dt, hm = d.hm, hi = d.hi, cf = d.cf, cn = d.cn, lim2 = d.lim2, lim2_far = d.lim2_far;
  const double lx = d.box.lx, ly = d.box.ly;
  const bool periodic = d.box.periodic;
  int m = 0;
#pragma omp simd reduction(| : m)
  for (int i = begin; i < end; ++i) {
    if constexpr (Open) {
      vx[i] += cf * gfx[i]; vy[i] += cf * gfy[i]; vz[i] += cf * gfz[i];
      vx[i] += cn * gnx[i]; vy[i] += cn * gny[i]; vz[i] += cn * gnz[i];
    }
    vx[i] += hm * fx[i]; vy[i] += hm * fy[i]; vz[i] += hm * fz[i];
    wx[i] += hi * tx[i]; wy[i] += hi * ty[i]; wz[i] += hi * tz[i];
    x[i] += dt * vx[i]; y[i] += dt * vy[i]; z[i] += dt * vz[i];
    const double dx = x[i] - rx[i], dy = y[i] - ry[i];
    m |= dx * dx + dy * dy > lim2;
    if constexpr (Far) {
      // (minimum image: the near lists' rebuilds wrap positions into the box)
      double ex = x[i] - frx[i], ey = y[i] - fry[i];
      if (periodic) {
        ex -= lx * std::nearbyint(ex * (1.0 / lx));
        ey -= ly * std::nearbyint(ey * (1.0 / ly));
      }
      m |= (ex * ex + ey * ey > lim2_far) << 1;
    }
  }
  return m;
}

inline int drift(State& s, const Drift& d, int begin, int end) {
  if (d.open && d.far_check) return drift<true, true>(s, d, begin, end);
  if (d.open) return drift<true, false>(s, d, begin, end);
  if (d.far_check) return drift<false, true>(s, d, begin, end);
  return drift<false, false>(s, d, begin, end);
}

/// Takes back the drift of beads [begin, end) (the operations of drift() in reverse), for a
/// step found bad after its closing kick had already run the next step's drift: the state is
/// then the bad step's again for the error report and failed.xyz, to within rounding (a
/// floating-point drift has no exact inverse); nothing continues from it.
inline void undo_drift(State& s, const Drift& d, int begin, int end) {
  for (int i = begin; i < end; ++i) {
    s.x[i] -= d.dt * s.vx[i]; s.y[i] -= d.dt * s.vy[i]; s.z[i] -= d.dt * s.vz[i];
    s.wx[i] -= d.hi * s.tx[i]; s.wy[i] -= d.hi * s.ty[i]; s.wz[i] -= d.hi * s.tz[i];
    s.vx[i] -= d.hm * s.fx[i]; s.vy[i] -= d.hm * s.fy[i]; s.vz[i] -= d.hm * s.fz[i];
    if (d.open) {
      s.vx[i] -= d.cn * s.nfx[i]; s.vy[i] -= d.cn * s.nfy[i]; s.vz[i] -= d.cn * s.nfz[i];
      s.vx[i] -= d.cf * s.ffx[i]; s.vy[i] -= d.cf * s.ffy[i]; s.vz[i] -= d.cf * s.ffz[i];
    }
  }
}

/// A closing kick to run inside a force pass: its coefficients, where each thread puts its
/// checks (checks[team_rank()], which the pass overwrites), and, where the next step follows
/// in the same run of steps, that step's drift, run on each block right after its kick.
struct FusedKick {
  ClosingKick kick;
  KickCheck* checks = nullptr;
  const Drift* next = nullptr;  ///< the next step's drift (nullptr: the step's own drift runs it)
};

/// The closing kick of beads [begin, end) of s, vectorised; adds to c (poison summed, ke2 the
/// maximum).  Non-finite values are caught on the way: x * 0 is 0 for finite x and NaN for NaN
/// or Inf.
template <bool Impulses>
inline void closing_kick(State& s, const ClosingKick& k, int begin, int end, KickCheck& c) {
  const double hm = k.hm, hi = k.hi, cn = k.cn, cf = k.cf, m = k.mass, inertia = k.inertia;
  const double* __restrict x = s.x.data(); const double* __restrict y = s.y.data(); const double* __restrict z = s.z.data();
  double* __restrict vx = s.vx.data(); double* __restrict vy = s.vy.data(); double* __restrict vz = s.vz.data();
  double* __restrict wx = s.wx.data(); double* __restrict wy = s.wy.data(); double* __restrict wz = s.wz.data();
  const double* __restrict fx = s.fx.data(); const double* __restrict fy = s.fy.data(); const double* __restrict fz = s.fz.data();
  const double* __restrict tx = s.tx.data(); const double* __restrict ty = s.ty.data(); const double* __restrict tz = s.tz.data();
  const double* __restrict gfx = s.ffx.data(); const double* __restrict gfy = s.ffy.data(); const double* __restrict gfz = s.ffz.data();
  const double* __restrict gnx = s.nfx.data(); const double* __restrict gny = s.nfy.data(); const double* __restrict gnz = s.nfz.data();
  double p = 0.0, e = 0.0;
#pragma omp simd reduction(+ : p) reduction(max : e)
  for (int i = begin; i < end; ++i) {
    vx[i] += hm * fx[i]; vy[i] += hm * fy[i]; vz[i] += hm * fz[i];
    wx[i] += hi * tx[i]; wy[i] += hi * ty[i]; wz[i] += hi * tz[i];
    if constexpr (Impulses) {
      vx[i] += cn * gnx[i]; vy[i] += cn * gny[i]; vz[i] += cn * gnz[i];
      vx[i] += cf * gfx[i]; vy[i] += cf * gfy[i]; vz[i] += cf * gfz[i];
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

/// The closing kick of beads [b0, b1) and, with kick.next, the next step's drift after it.
inline void kick_block(State& s, const FusedKick& kick, int b0, int b1, KickCheck& check) {
  closing_kick(s, kick.kick, b0, b1, check);
  if (kick.next) check.moved |= drift(s, *kick.next, b0, b1);
}

/// The last loop of a force pass over this thread's beads: forces(b0, b1) finishes the forces
/// of beads [b0, b1); with a fused kick, on blocks of kKickBlock beads, each followed by its
/// closing kick (and the next step's drift), the thread's checks then in
/// kick->checks[team_rank()]; without, one call for the whole share.
/// The pass must not read the positions or velocities of a bead after its block: the next
/// drift has moved it.
template <class Forces>
inline void forces_then_kick(State& s, const FusedKick* kick, Share beads, Forces&& forces) {
  const int block = kick ? kKickBlock : beads.end - beads.begin;
  KickCheck check;
  for (int b0 = beads.begin; b0 < beads.end; b0 += block) {
    const int b1 = std::min(b0 + block, beads.end);
    forces(b0, b1);
    if (kick) kick_block(s, *kick, b0, b1, check);
  }
  if (kick) kick->checks[team_rank()] = check;
}

}  // namespace magbeads::sim
