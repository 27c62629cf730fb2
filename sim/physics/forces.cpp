#include "sim/physics/forces.hpp"
#include "sim/physics/kick.hpp"
#include "sim/physics/parallel.hpp"
#include "sim/physics/reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace magbeads::sim {

CellMotion cell_motion(const CellParams& c, const Derived& d, double t) {
  // z_cell(t) = A sin(omega t + phi0), omega = 2 pi f, A = Gamma g / omega^2 (Sec. II).
  const double ph = d.omega * t + c.phase;
  return {d.amplitude * std::sin(ph), d.amplitude * d.omega * std::cos(ph)};
}

void sample_cap(Rng& rng, double alpha, double& nx, double& ny, double& nz) {
  sample_cap_width(rng, 1.0 - std::cos(alpha), nx, ny, nz);
}

void sample_tilt_angle(Rng& rng, double alpha, double& nx, double& ny, double& nz) {
  // Eq. 6 read as a tilt angle uniform in [0, alpha] (contact.floor_tilt: angle): the polar
  // angle itself is uniform, which puts more normals near e_z than the cap's area does.
  const double theta = rng.uniform() * alpha;
  const double phi = 2.0 * constants::pi * rng.uniform();
  const double sn = std::sin(theta);
  nx = sn * std::cos(phi);
  ny = sn * std::sin(phi);
  nz = std::cos(theta);
}

void sample_cap_width(Rng& rng, double width, double& nx, double& ny, double& nz) {
  // Eq. 6: cos(alpha) <= n.e_z, |n| = 1.  Uniform on the cap means the area
  // element d(cos theta) d(phi) is uniform: cos theta ~ U[cos alpha, 1].
  const double c = 1.0 - rng.uniform() * width;
  const double phi = 2.0 * constants::pi * rng.uniform();
  const double sn = std::sqrt(std::max(0.0, 1.0 - c * c));
  nx = sn * std::cos(phi);
  ny = sn * std::sin(phi);
  nz = c;
}

namespace {

// Force and torque on bead i from one neighbour j.
struct PairForce {
  double fx = 0.0, fy = 0.0, fz = 0.0;  // [N]
  double tx = 0.0, ty = 0.0, tz = 0.0;  // [N m]
};

// The pair loop, written once.  For each bead i (in parallel), stream its
// neighbours j in list order, compute r = r_j - r_i with the minimum image,
// and let the evaluator add the force and torque on i.  Pairs beyond the
// evaluator's reach (Ev::reach2(), its squared range) are skipped here, before
// the call: most listed neighbours of a contact list are not touching.
template <class Ev, bool Periodic>
void pair_loop(const ForceContext& ctx, const NeighbourList& list, const Ev& ev, State& s) {
  const int n = static_cast<int>(s.size());
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict z = s.z.data();
  const std::int32_t* __restrict idx = list.index.data();
  const std::int32_t* __restrict off = list.offset.data();
  const lanes::Sides<double> sides(ctx.box.lx, ctx.box.ly);
  const double reach2 = ev.reach2();
#pragma omp parallel for schedule(static) num_threads(ctx.threads)
  for (int i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i];
    double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    typename Ev::Local loc{};
    const int b = off[i], e = off[i + 1];
    for (int k = b; k < e; ++k) {
      const int j = idx[k];
      double dx = x[j] - xi, dy = y[j] - yi;
      const double dz = z[j] - zi;
      if constexpr (Periodic) sides.wrap(dx, dy);
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= reach2) continue;
      const PairForce pf = ev(i, j, dx, dy, dz, r2, loc);
      fx += pf.fx;
      fy += pf.fy;
      fz += pf.fz;
      tx += pf.tx;
      ty += pf.ty;
      tz += pf.tz;
    }
    s.fx[i] += fx;
    s.fy[i] += fy;
    s.fz[i] += fz;
    s.tx[i] += tx;
    s.ty[i] += ty;
    s.tz[i] += tz;
    ev.finish(i, loc);
  }
}

template <class Ev>
void run_pair_loop(const ForceContext& ctx, const NeighbourList& list, const Ev& ev, State& s) {
  if (ctx.box.periodic)
    pair_loop<Ev, true>(ctx, list, ev, s);
  else
    pair_loop<Ev, false>(ctx, list, ev, s);
}

// Eq. 2 as a pair-loop evaluator: the force on i is minus the force on j.
struct DipoleEval {
  struct Local {};
  DipoleLaw law;
  double reach2() const { return law.rc2; }
  inline PairForce operator()(int, int, double dx, double dy, double dz, double r2, Local&) const {
    double gx, gy, gz;
    law.force(dx, dy, dz, r2, gx, gy, gz);
    return {-gx, -gy, -gz, 0.0, 0.0, 0.0};
  }
  void finish(int, const Local&) const {}
};

// The near part of Eq. 2 (DipoleSplit) as a pair-loop evaluator: pairs within r_s.
struct NearDipoleEval {
  struct Local {};
  DipoleLaw law;
  DipoleSplit split;
  double rs2;  // r_s^2 [m^2]
  double reach2() const { return std::min(rs2, law.rc2); }
  inline PairForce operator()(int, int, double dx, double dy, double dz, double r2, Local&) const {
    if (r2 >= rs2 || r2 >= law.rc2) return {};
    double gx, gy, gz;
    split_dipole_force<false>(law, split, dx, dy, dz, r2, gx, gy, gz);
    return {-gx, -gy, -gz, 0.0, 0.0, 0.0};
  }
  void finish(int, const Local&) const {}
};

// Two evaluators in one pass over the same list: the force on i is the sum.
template <class A, class B>
struct BothEval {
  struct Local {
    typename A::Local a;
    typename B::Local b;
  };
  A first;
  B second;
  double reach2() const { return std::max(first.reach2(), second.reach2()); }
  inline PairForce operator()(int i, int j, double dx, double dy, double dz, double r2, Local& loc) const {
    PairForce p = first(i, j, dx, dy, dz, r2, loc.a);
    const PairForce q = second(i, j, dx, dy, dz, r2, loc.b);
    p.fx += q.fx;
    p.fy += q.fy;
    p.fz += q.fz;
    p.tx += q.tx;
    p.ty += q.ty;
    p.tz += q.tz;
    return p;
  }
  void finish(int i, const Local& loc) const {
    first.finish(i, loc.a);
    second.finish(i, loc.b);
  }
};

// One bead-bead contact (Eq. 3-5) in plain scalars, so that the one-sided pass evaluates it
// eight contacts per instruction (its loop gathers the beads' velocities); separation
// (dx, dy, dz) = r_j - r_i with r2 = |r|^2 < a^2, relative velocity v_j - v_i, spin sum
// omega_i + omega_j.  Out: the force and torque on i, the overlap delta = |r| - a < 0.
inline void contact_pair(const ContactLaw& law, double a, double radius, double dx, double dy, double dz, double r2,
                         double vx, double vy, double vz, double sx, double sy, double sz, double& fx, double& fy,
                         double& fz, double& tx, double& ty, double& tz, double& delta) {
  // Eq. 3-4: overlap delta = |r| - a < 0, unit normal n from i to j.
  const double r = std::sqrt(r2);
  delta = r - a;
  const double nx = dx / r, ny = dy / r, nz = dz / r;
  const double fn = law.normal(delta, vx * nx + vy * ny + vz * nz);
  // Slip of j's contact point (at -R n from j) relative to i's (at +R n from i):
  // u = v_j - v_i - R (omega_i + omega_j) x n, tangential part (Eq. 5).
  double ux = vx - radius * (sy * nz - sz * ny);
  double uy = vy - radius * (sz * nx - sx * nz);
  double uz = vz - radius * (sx * ny - sy * nx);
  const double un = ux * nx + uy * ny + uz * nz;
  ux -= un * nx;
  uy -= un * ny;
  uz -= un * nz;
  double ftx, fty, ftz;
  law.tangential(ux, uy, uz, std::abs(fn), ftx, fty, ftz);
  // Force on j is fn n + F_t; on i the opposite.  Torque on i: (R n) x (-F_t).
  const double lx = radius * nx, ly = radius * ny, lz = radius * nz;
  fx = -(fn * nx + ftx);
  fy = -(fn * ny + fty);
  fz = -(fn * nz + ftz);
  tx = ly * -ftz - lz * -fty;
  ty = lz * -ftx - lx * -ftz;
  tz = lx * -fty - ly * -ftx;
}

// Eq. 3-5 as a pair-loop evaluator, from bead i's side of the contact.
struct ContactEval {
  struct Local {
    double overlap = 0.0, spring = 0.0;
    int contacts = 0;
  };
  ContactLaw law;
  double a2, a, radius;
  const State* s;
  Tally* tally;
  double reach2() const { return a2; }
  inline PairForce operator()(int i, int j, double dx, double dy, double dz, double r2, Local& loc) const {
    if (r2 >= a2) return {};
    double delta;
    const PairForce f = pair(i, j, dx, dy, dz, r2, delta);
    count(delta, loc);
    return f;
  }
  // Force and torque on i of the contact (i, j), r2 < a2; its overlap in delta.  Exactly
  // antisymmetric: pair(j, i, -dx, -dy, -dz, r2) is the force on i negated, the same torque,
  // bit for bit (every operation below is exact under the sign change of r and of v_j - v_i),
  // which the one-sided contact pass relies on.
  inline PairForce pair(int i, int j, double dx, double dy, double dz, double r2, double& delta) const {
    PairForce f;
    contact_pair(law, a, radius, dx, dy, dz, r2, s->vx[j] - s->vx[i], s->vy[j] - s->vy[i], s->vz[j] - s->vz[i],
                 s->wx[i] + s->wx[j], s->wy[i] + s->wy[j], s->wz[i] + s->wz[j], f.fx, f.fy, f.fz, f.tx, f.ty, f.tz,
                 delta);
    return f;
  }
  inline void count(double delta, Local& loc) const {
    ++loc.contacts;
    loc.spring += 0.5 * law.k_n * delta * delta;
    loc.overlap = std::max(loc.overlap, -delta);
  }
  void finish(int i, const Local& loc) const {
    tally->overlap[i] = loc.overlap;
    tally->spring[i] = loc.spring;
    tally->contacts[i] = loc.contacts;
  }
};

// A bead's velocity relative to the walls (they move with the cell) and its spin.
struct Kinematics {
  double vx, vy, vz;  // [m/s]
  double wx, wy, wz;  // [rad/s]
};

// What a bead's wall contacts add up to: force, torque and tallies.
struct WallSum {
  double fx = 0.0, fy = 0.0, fz = 0.0;  // [N]
  double tx = 0.0, ty = 0.0, tz = 0.0;  // [N m]
  double overlap = 0.0, spring = 0.0;   // largest |delta| [m], sum of k_n delta^2 / 2 [J]
  int contacts = 0;
};

// Which rate a wall contact's dashpot damps (ContactParams::FloorDamping, the sandpaper's
// reading; the lid and the side walls always damp the normal approach).
enum Damping : int { damp_normal = 0, damp_vertical = 1, damp_relative = 2 };

// One bead-wall contact (Eq. 3-5), added to w if `on`: normal n points from the wall into the
// bead, delta < 0 is the overlap.  Branch-free, so that the wall pass vectorises; a contact
// that is not on adds zeros.  D is the dashpot's reading (a template argument, so that the
// default's loop is the plain one).
template <int D = damp_normal>
inline void wall_contact(const ContactLaw& law, bool on, double nx, double ny, double nz, double delta,
                         const Kinematics& k, double radius, double kn, WallSum& w) {
  // Eq. 4 along the contact normal; d(delta)/dt is the approach rate along n, or with
  // damp_vertical the rate of the overlap as measured (from the flat plane: the vertical speed).
  const double vn = k.vx * nx + k.vy * ny + k.vz * nz;
  const double fn_on = law.normal(delta, D == damp_vertical ? k.vz : vn);
  const double fn = on ? fn_on : 0.0;
  // Slip of the contact point at -R n: u = v_rel + omega x (-R n), minus its normal part.
  const double lx = -radius * nx, ly = -radius * ny, lz = -radius * nz;
  double ux = k.vx + (k.wy * lz - k.wz * ly);
  double uy = k.vy + (k.wz * lx - k.wx * lz);
  double uz = k.vz + (k.wx * ly - k.wy * lx);
  const double un = ux * nx + uy * ny + uz * nz;
  ux -= un * nx;
  uy -= un * ny;
  uz -= un * nz;
  double ftx, fty, ftz;
  law.tangential(ux, uy, uz, std::abs(fn), ftx, fty, ftz);
  w.fx += fn * nx + ftx;
  w.fy += fn * ny + fty;
  w.fz += fn * nz + ftz;
  // damp_relative: the dashpot acts on the whole relative velocity, -gamma_n v_rel; fn above
  // already holds its normal part, this adds the rest, -gamma_n (v_rel - (v_rel . n) n).
  if constexpr (D == damp_relative) {
    w.fx += on ? -law.gamma * (k.vx - vn * nx) : 0.0;
    w.fy += on ? -law.gamma * (k.vy - vn * ny) : 0.0;
    w.fz += on ? -law.gamma * (k.vz - vn * nz) : 0.0;
  }
  // Torque (-R n) x F_t.
  w.tx += ly * ftz - lz * fty;
  w.ty += lz * ftx - lx * ftz;
  w.tz += lx * fty - ly * ftx;
  w.overlap = std::max(w.overlap, on ? -delta : 0.0);
  w.spring += on ? 0.5 * kn * delta * delta : 0.0;
  w.contacts += on ? 1 : 0;
}

// The wall pass of add_wall_forces for one bead at a time: the walls' planes and laws at
// time t, and the arrays it reads and writes.
struct WallPass {
  ContactLaw floor, lid, side;
  double z_floor, z_lid;  // contact planes of the sandpaper and the lid [m]
  double vw;              // vertical velocity of floor, lid and sides (they move with the cell) [m/s]
  double lx, ly;          // side walls at x = 0, lx and y = 0, ly [m]
  bool sides;             // side walls (not periodic)
  bool one_plate;         // no bead can touch floor and lid at once: z_lid - z_floor >= 2 R
  double radius, kn, weight;
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *nx, *ny, *nz;
  double *fx, *fy, *fz, *tx, *ty, *tz;
  double *overlap, *spring;
  int* contacts;

  Kinematics kinematics(int i) const { return {vx[i], vy[i], vz[i] - vw, wx[i], wy[i], wz[i]}; }
  // A bead's gaps to the sandpaper's and the lid's contact planes [m]; < 0 is an overlap.
  double floor_gap(int i) const { return (z[i] - z_floor) - radius; }
  double lid_gap(int i) const { return (z_lid - z[i]) - radius; }
  // Gravity along -z (Sec. II A), where a bead's wall sums start.
  WallSum gravity() const {
    WallSum w;
    w.fz = -weight;
    return w;
  }

  // Bead i's plate contacts and gravity into its forces (set, or added to) and its tallies.
  template <bool Overwrite>
  inline void put(int i, const WallSum& w) const {
    if constexpr (Overwrite) {
      fx[i] = w.fx;
      fy[i] = w.fy;
      fz[i] = w.fz;
      tx[i] = w.tx;
      ty[i] = w.ty;
      tz[i] = w.tz;
    } else {
      fx[i] += w.fx;
      fy[i] += w.fy;
      fz[i] += w.fz;
      tx[i] += w.tx;
      ty[i] += w.ty;
      tz[i] += w.tz;
    }
    overlap[i] = w.overlap;
    spring[i] = w.spring;
    contacts[i] = w.contacts;
  }

  // Gravity, the sandpaper floor and the lid, branch-free: most beads touch one of the two,
  // in no pattern a branch predictor could follow.
  template <bool Overwrite, int D>
  inline void floor_and_lid(int i) const {
    const Kinematics k = kinematics(i);
    WallSum w = gravity();
    // The overlap with the sandpaper is measured from the flat plane; the force acts along the
    // tilted normal, which redirects part of the vertical speed sideways.
    // (in contact exactly when the bead's floor_contact flag is set, which the detection loop
    // did from the same comparison; taken from z, so that the loop reads only doubles: with the byte flag GCC
    // vectorised it 64 beads wide, eight registers per double, spilled to the stack)
    const double df = floor_gap(i), dl = lid_gap(i);
    wall_contact<D>(floor, df < 0.0, nx[i], ny[i], nz[i], df, k, radius, kn, w);
    // Smooth lid: normal -e_z.
    wall_contact(lid, dl < 0.0, 0.0, 0.0, -1.0, dl, k, radius, kn, w);
    put<Overwrite>(i, w);
  }

  // The same where no bead can touch floor and lid at once (the gap h - xi at least a, a
  // property of the cell: WallPass::one_plate): the plate a bead is nearer decides which one
  // contact it may have, and one contact law per bead is evaluated, not two.  The same bits as
  // floor_and_lid: there the plate not touched adds exact zeros after (or before) the other.
  template <bool Overwrite, int D>
  inline void floor_or_lid(int i) const {
    const Kinematics k = kinematics(i);
    WallSum w = gravity();
    const double df = floor_gap(i), dl = lid_gap(i);
    const bool f = df < dl;  // nearer the sandpaper
    const ContactLaw law{f ? floor.k_n : lid.k_n, f ? floor.gamma : lid.gamma, f ? floor.mu : lid.mu,
                         f ? floor.kt_eff : lid.kt_eff};
    const double d = f ? df : dl;
    if constexpr (D == damp_normal) {
      wall_contact(law, d < 0.0, f ? nx[i] : 0.0, f ? ny[i] : 0.0, f ? nz[i] : -1.0, d, k, radius, kn, w);
    } else {
      // Another reading of the sandpaper's dashpot: the lid's contact keeps the normal one.
      if (f)
        wall_contact<D>(law, d < 0.0, nx[i], ny[i], nz[i], d, k, radius, kn, w);
      else
        wall_contact(law, d < 0.0, 0.0, 0.0, -1.0, d, k, radius, kn, w);
    }
    put<Overwrite>(i, w);
  }

  // Smooth side walls at x = 0, Lx and y = 0, Ly, moving vertically with the cell, added after
  // floor_and_lid; most beads touch none, which one comparison tells.
  inline void side_walls(int i) const {
    const double dxl = x[i] - radius, dxh = (lx - x[i]) - radius;
    const double dyl = y[i] - radius, dyh = (ly - y[i]) - radius;
    if (!(std::min(std::min(dxl, dxh), std::min(dyl, dyh)) < 0.0)) return;
    const Kinematics k = kinematics(i);
    WallSum w;
    if (dxl < 0.0) wall_contact(side, true, 1.0, 0.0, 0.0, dxl, k, radius, kn, w);
    if (dxh < 0.0) wall_contact(side, true, -1.0, 0.0, 0.0, dxh, k, radius, kn, w);
    if (dyl < 0.0) wall_contact(side, true, 0.0, 1.0, 0.0, dyl, k, radius, kn, w);
    if (dyh < 0.0) wall_contact(side, true, 0.0, -1.0, 0.0, dyh, k, radius, kn, w);
    fx[i] += w.fx;
    fy[i] += w.fy;
    fz[i] += w.fz;
    tx[i] += w.tx;
    ty[i] += w.ty;
    tz[i] += w.tz;
    overlap[i] = std::max(overlap[i], w.overlap);
    spring[i] += w.spring;
    contacts[i] += w.contacts;
  }
};

WallPass wall_pass(const ForceContext& ctx, double t, State& s, Tally& walls) {
  const Model& p = *ctx.p;
  const Derived& d = *ctx.d;
  const double dt = p.run.dt, kt = p.contact.k_t, mu = p.contact.mu, kn = p.contact.k_n;
  const CellMotion cm = cell_motion(p.cell, d, t);
  // The sandpaper's contact plane sits xi above the cell bottom (Sec. II B); the lid at h.
  return WallPass{ContactLaw::make(kn, d.gamma_floor, mu, kt, dt, d.mt_wall),
                  ContactLaw::make(kn, d.gamma_lid, mu, kt, dt, d.mt_wall),
                  ContactLaw::make(kn, d.gamma_side, mu, kt, dt, d.mt_wall),
                  cm.z + p.cell.sandpaper_thickness,
                  cm.z + p.cell.h,
                  cm.v,
                  p.cell.lx,
                  p.cell.ly,
                  !p.cell.periodic,
                  p.cell.h - p.cell.sandpaper_thickness >= 2.0 * d.radius,
                  d.radius,
                  kn,
                  d.mass * p.run.gravity,
                  s.x.data(),
                  s.y.data(),
                  s.z.data(),
                  s.vx.data(),
                  s.vy.data(),
                  s.vz.data(),
                  s.wx.data(),
                  s.wy.data(),
                  s.wz.data(),
                  s.floor_nx.data(),
                  s.floor_ny.data(),
                  s.floor_nz.data(),
                  s.fx.data(),
                  s.fy.data(),
                  s.fz.data(),
                  s.tx.data(),
                  s.ty.data(),
                  s.tz.data(),
                  walls.overlap.data(),
                  walls.spring.data(),
                  walls.contacts.data()};
}

}  // namespace

namespace reference {

void add_dipole_forces(const ForceContext& ctx, const DipoleLaw& law, const NeighbourList& full, State& s) {
  run_pair_loop(ctx, full, DipoleEval{law}, s);
}

double dipole_energy(const ForceContext& ctx, const DipoleLaw& law, const NeighbourList& full, const State& s) {
  double u = 0.0;
  const int n = static_cast<int>(s.size());
  for (int i = 0; i < n; ++i)
    for (int k = full.offset[i]; k < full.offset[i + 1]; ++k) {
      const int j = full.index[k];
      if (full.half || j > i) {
        double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
        const double dz = s.z[j] - s.z[i];
        displacement(ctx.box, dx, dy);
        u += law.energy(dz, dx * dx + dy * dy + dz * dz);
      }
    }
  return u;
}

}  // namespace reference

namespace {
ContactEval contact_eval(const ForceContext& ctx, State& s, Tally& tally) {
  const Model& p = *ctx.p;
  const Derived& d = *ctx.d;
  const double a = p.bead.diameter;
  return ContactEval{ContactLaw::make(p.contact.k_n, d.gamma_bead, p.contact.mu, p.contact.k_t, p.run.dt, d.mt_bead),
                     a * a,
                     a,
                     d.radius,
                     &s,
                     &tally};
}
}  // namespace

namespace reference {

void add_contact_forces(const ForceContext& ctx, const NeighbourList& full, State& s, Tally& tally) {
  run_pair_loop(ctx, full, contact_eval(ctx, s, tally), s);
}

}  // namespace reference

void index_contact_pairs(const NeighbourList& full, ContactPairs& cp, int threads) {
  if (full.half) throw std::invalid_argument("index_contact_pairs: needs a full list");
  const int n = static_cast<int>(full.offset.size()) - 1;
  const std::size_t m = full.index.size();
  // The half entries in row order: each row's count, their running sum (serial, one addition
  // per bead), then each row numbers its own in parallel (the serial numbering of every entry
  // took ~100 us of each rebuild).
  std::vector<std::int32_t> start(static_cast<std::size_t>(n) + 1, 0);
  const std::int32_t* __restrict idx = full.index.data();
  const std::int32_t* __restrict off = full.offset.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    int c = 0;
    for (int k = off[i]; k < off[i + 1]; ++k) c += idx[k] > i;
    start[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  cp.half.resize(m);
  cp.hi.resize(static_cast<std::size_t>(start[n]));
  cp.hj.resize(static_cast<std::size_t>(start[n]));
  int asymmetric = 0;
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      std::int32_t e = start[i];
      for (int k = off[i]; k < off[i + 1]; ++k)
        if (idx[k] > i) {
          cp.half[k] = e;
          cp.hi[e] = i;
          cp.hj[e] = idx[k];
          ++e;
        } else {
          cp.half[k] = -1;  // found below
        }
    }
    // (the loop's barrier: every row's own entries are numbered before they are looked up)
#pragma omp for schedule(static) reduction(| : asymmetric)
    for (int i = 0; i < n; ++i)
      for (int k = full.offset[i]; k < full.offset[i + 1]; ++k) {
        const int j = full.index[k];
        if (j > i) continue;
        // Entry k is (i, j) with j < i: its pair is the entry (j, i) of j's row.
        for (int q = full.offset[j]; q < full.offset[j + 1]; ++q)
          if (full.index[q] == i) {
            cp.half[k] = cp.half[q];
            break;
          }
        asymmetric |= cp.half[k] < 0;
      }
  }
  if (asymmetric) throw std::logic_error("index_contact_pairs: the list is not symmetric");
  // Scratch sized, not cleared: every place is written in a step before it is read.
  const std::size_t h = cp.hi.size();
  cp.touch.resize(h);
  cp.slot.resize(h);
  for (auto* v : {&cp.ci, &cp.cj}) v->resize(h);
  for (auto* v : {&cp.fx, &cp.fy, &cp.fz, &cp.tx, &cp.ty, &cp.tz, &cp.delta}) v->resize(h);
}

void add_contact_forces(const ForceContext& ctx, const NeighbourList& full, ContactPairs& cp, State& s, Tally& tally,
                        const FusedKick* kick) {
  const ContactEval ev0 = contact_eval(ctx, s, tally);
  team(ctx.threads, [&] {
    // Each thread's own copies of the pass's constants and pointers: locals that the byte
    // stores into `touch` cannot alias, so they stay in registers (captured references were
    // reloaded after every such store: the pass ran at half speed).
    const ContactEval ev = ev0;
    const int n = static_cast<int>(s.size());
    const double* __restrict x = s.x.data();
    const double* __restrict y = s.y.data();
    const double* __restrict z = s.z.data();
    const std::int32_t* __restrict idx = full.index.data();
    const std::int32_t* __restrict off = full.offset.data();
    const lanes::Sides<double> sides(ctx.box.lx, ctx.box.ly);
    const bool periodic = ctx.box.periodic;
    std::uint8_t* __restrict touch = cp.touch.data();
    std::int32_t* __restrict slot = cp.slot.data();
    const std::int32_t* __restrict half = cp.half.data();
    const std::int32_t* __restrict hi = cp.hi.data();
    const std::int32_t* __restrict hj = cp.hj.data();
    std::int32_t* __restrict ci = cp.ci.data();
    std::int32_t* __restrict cj = cp.cj.data();
    double* __restrict cfx = cp.fx.data();
    double* __restrict cfy = cp.fy.data();
    double* __restrict cfz = cp.fz.data();
    double* __restrict ctqx = cp.tx.data();
    double* __restrict ctqy = cp.ty.data();
    double* __restrict ctqz = cp.tz.data();
    double* __restrict cdl = cp.delta.data();
    const double* __restrict vx = s.vx.data();
    const double* __restrict vy = s.vy.data();
    const double* __restrict vz = s.vz.data();
    const double* __restrict wx = s.wx.data();
    const double* __restrict wy = s.wy.data();
    const double* __restrict wz = s.wz.data();
    double* __restrict fxs = s.fx.data();
    double* __restrict fys = s.fy.data();
    double* __restrict fzs = s.fz.data();
    double* __restrict txs = s.tx.data();
    double* __restrict tys = s.ty.data();
    double* __restrict tzs = s.tz.data();
    // 1. Each pair once (its half entry): which touch, eight pairs per instruction.  Each
    // thread takes a contiguous share of the half entries and puts its contacts at the
    // places from its share's first on (its own places).
    const int h = static_cast<int>(cp.hi.size());
    const Share pairs = team_share(h);
    const int e0 = pairs.begin, e1 = pairs.end;
#pragma omp simd
    for (int e = e0; e < e1; ++e) {
      const int i = hi[e], j = hj[e];
      double dx = x[j] - x[i], dy = y[j] - y[i];
      const double dz = z[j] - z[i];
      if (periodic) sides.wrap(dx, dy);
      touch[e] = dx * dx + dy * dy + dz * dz < ev.a2;
    }
    int count = 0;
    for (int e = e0; e < e1; ++e) {  // branch-free: every entry written, only contacts kept
      const int c = e0 + count;
      slot[e] = c;
      ci[c] = hi[e];
      cj[c] = hj[e];
      count += touch[e];
    }
    // 1b. The contact law of this thread's contacts, eight per instruction: the separation
    // again (the same operations, the same bits), the beads' velocities gathered.
    {
      const int c0 = e0, c1 = e0 + count;
#pragma omp simd
      for (int c = c0; c < c1; ++c) {
        const int i = ci[c], j = cj[c];
        double dx = x[j] - x[i], dy = y[j] - y[i];
        const double dz = z[j] - z[i];
        if (periodic) sides.wrap(dx, dy);
        const double r2 = dx * dx + dy * dy + dz * dz;
        contact_pair(ev.law, ev.a, ev.radius, dx, dy, dz, r2, vx[j] - vx[i], vy[j] - vy[i], vz[j] - vz[i],
                     wx[i] + wx[j], wy[i] + wy[j], wz[i] + wz[j], cfx[c], cfy[c], cfz[c], ctqx[c], ctqy[c], ctqz[c],
                     cdl[c]);
      }
    }
    team_sync();
    // 2. Each bead sums its contacts in its row's order: its own, and the mirrored ones of
    // its lower-numbered partners with the force negated (Newton's third law) and the same
    // torque ((-R n) x F_t on j equals (R n) x (-F_t) on i).
    // With a fused kick (the contacts are the step's last forces) every block of kKickBlock
    // beads gets its closing kick as soon as its sums are in (sim/physics/kick.hpp).
    forces_then_kick(s, kick, team_share(n), [&](int b0, int b1) {
      for (int i = b0; i < b1; ++i) {
        double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
        ContactEval::Local loc{};
        for (int k = off[i]; k < off[i + 1]; ++k) {
          const bool own = idx[k] > i;
          const int e = half[k];
          if (!touch[e]) continue;
          const int c = slot[e];
          if (own) {
            fx += cfx[c];
            fy += cfy[c];
            fz += cfz[c];
          } else {
            fx += -cfx[c];
            fy += -cfy[c];
            fz += -cfz[c];
          }
          tx += ctqx[c];
          ty += ctqy[c];
          tz += ctqz[c];
          ev.count(cdl[c], loc);
        }
        fxs[i] += fx;
        fys[i] += fy;
        fzs[i] += fz;
        txs[i] += tx;
        tys[i] += ty;
        tzs[i] += tz;
        ev.finish(i, loc);
      }
    });
    team_sync();
  });
}

namespace reference {

void add_contact_and_near_dipole_forces(const ForceContext& ctx, const NeighbourList& full, const DipoleLaw& law,
                                        const DipoleSplit& split, State& s, Tally& tally) {
  const NearDipoleEval near{law, split, split.r_out * split.r_out};
  run_pair_loop(ctx, full, BothEval<ContactEval, NearDipoleEval>{contact_eval(ctx, s, tally), near}, s);
}

}  // namespace reference

namespace {
// Gravity, floor and lid of one thread's beads, vectorised (`simd`: bead i reads and writes
// only its own entries, which the compiler cannot prove through the pass's pointers); D is the
// sandpaper dashpot's reading.
template <int D>
void plate_loop(const WallPass wp, Share mine, bool overwrite) {
  if (wp.one_plate && overwrite) {
#pragma omp simd
    for (int i = mine.begin; i < mine.end; ++i) wp.floor_or_lid<true, D>(i);
  } else if (wp.one_plate) {
#pragma omp simd
    for (int i = mine.begin; i < mine.end; ++i) wp.floor_or_lid<false, D>(i);
  } else if (overwrite) {
#pragma omp simd
    for (int i = mine.begin; i < mine.end; ++i) wp.floor_and_lid<true, D>(i);
  } else {
#pragma omp simd
    for (int i = mine.begin; i < mine.end; ++i) wp.floor_and_lid<false, D>(i);
  }
}
}  // namespace

void add_wall_forces(const ForceContext& ctx, double t, State& s, Tally& walls, bool overwrite, bool both_plates) {
  const Model& p = *ctx.p;
  WallPass pass = wall_pass(ctx, t, s, walls);
  if (both_plates) pass.one_plate = false;
  // contact.lid_friction: false makes the lid frictionless (a reading of Sec. II).
  if (!p.contact.lid_friction) pass.lid.mu = 0.0;
  const int n = static_cast<int>(s.size());
  team(ctx.threads, [&] {
    // Each thread's own copy: the compiler then knows that no store of the pass changes it.
    const WallPass wp = pass;
    const double* const z = wp.z;
    std::uint8_t* const on_floor = s.floor_contact.data();
    // Every loop below takes this thread's own share of the beads (team_share), the same
    // share in each, so that the pass needs one barrier only.
    const Share mine = team_share(n);
    // Sandpaper floor (Eq. 6): the normal of a new contact is drawn once on the cap of
    // half-angle alpha and kept until the bead leaves the floor.  Which beads touch is found
    // in parallel (a new contact is marked 2); the draws are made serially in bead order, so
    // the random stream does not depend on the thread count.
    // The same loop marks the few beads within R of a side wall.
    std::uint8_t* const at_side = walls.at_side.data();
    const double* const x = wp.x;
    const double* const y = wp.y;
#pragma omp simd
    for (int i = mine.begin; i < mine.end; ++i) {
      const bool touching = (z[i] - wp.z_floor) - wp.radius < 0.0;
      on_floor[i] = touching ? (on_floor[i] ? 1 : 2) : 0;
      const double dmin = std::min(std::min(x[i], wp.lx - x[i]), std::min(y[i], wp.ly - y[i])) - wp.radius;
      at_side[i] = wp.sides && dmin < 0.0;
    }
    // The draws: every thread runs the whole serial stream, in bead order, on its own copy of
    // the generator (taken before the barrier, after which the first thread stores the
    // advanced one), and keeps the normals of its own beads.  The draws are few (~1% of the
    // beads a step); so no thread waits for another's draws and the pass has no second and
    // third barrier.  (memchr: with plain loops over the flags kernel_bench BM_Walls/threads:1
    // took 30.9 us, 22.6 with it.)
    Rng rng = s.rng;
    const double cap = 1.0 - std::cos(p.contact.floor_tilt_max);
    const bool by_angle = p.contact.floor_tilt == ContactParams::FloorTilt::angle;
    team_sync();
    for (std::uint8_t* q = on_floor; (q = static_cast<std::uint8_t*>(std::memchr(q, 2, on_floor + n - q))); ++q) {
      const int i = static_cast<int>(q - on_floor);
      double nx, ny, nz;
      if (by_angle)
        sample_tilt_angle(rng, p.contact.floor_tilt_max, nx, ny, nz);
      else
        sample_cap_width(rng, cap, nx, ny, nz);
      if (i >= mine.begin && i < mine.end) {
        s.floor_nx[i] = nx;
        s.floor_ny[i] = ny;
        s.floor_nz[i] = nz;
      }
    }
    if (team_rank() == 0) s.rng = rng;
    // (A new contact stays marked 2 until the next pass's first loop makes it 1: another
    // thread may still be reading the marks.)
    // Gravity, floor and lid of this thread's beads, vectorised (`simd`: bead i reads and
    // writes only its own entries, which the compiler cannot prove through the pass's
    // pointers).
    switch (p.contact.floor_damping) {
      case ContactParams::FloorDamping::normal: plate_loop<damp_normal>(wp, mine, overwrite); break;
      case ContactParams::FloorDamping::vertical: plate_loop<damp_vertical>(wp, mine, overwrite); break;
      case ContactParams::FloorDamping::relative: plate_loop<damp_relative>(wp, mine, overwrite); break;
    }
    // Side walls, for the few beads within R of one (memchr finds them).  No barrier after
    // it: the caller meets one before it reads forces or tallies.
    for (std::uint8_t* q = at_side + mine.begin;
         q < at_side + mine.end && (q = static_cast<std::uint8_t*>(std::memchr(q, 1, at_side + mine.end - q))); ++q)
      wp.side_walls(static_cast<int>(q - at_side));
  });
}

void reduce_tally_parts(const Tally& pairs, const Tally& walls, std::vector<TallyPart>& parts) {
  const int n = static_cast<int>(pairs.overlap.size());
  const int nb = static_cast<int>(parts.size());
  // (Each block read by one thread; the blocks of a thread's share are mostly its own beads',
  // whose tallies it has just written: a serial sum over all beads read the other thread's
  // half of six arrays every step, 9% of a step on two threads.)
  const Share blocks = team_share(nb);
  for (int b = blocks.begin; b < blocks.end; ++b) {
    TallyPart q{0.0, 0.0, 0.0, -1, 0, 0};
    const int i1 = std::min(n, (b + 1) * TallyPart::beads);
    for (int i = b * TallyPart::beads; i < i1; ++i) {
      q.pc += pairs.contacts[i];
      q.pspring += pairs.spring[i];
      q.wc += walls.contacts[i];
      q.wspring += walls.spring[i];
      const double o = std::max(pairs.overlap[i], walls.overlap[i]);
      if (o > q.max_overlap) {
        q.max_overlap = o;
        q.max_bead = i;
      }
    }
    parts[b] = q;
  }
}

void combine_tally_parts(const std::vector<TallyPart>& parts, ForceStats& st) {
  st = ForceStats{};
  int pc = 0;
  double pspring = 0.0;
  for (const TallyPart& q : parts) {
    pc += q.pc;
    pspring += q.pspring;
    st.wall_contacts += q.wc;
    st.spring_energy += q.wspring;
    if (q.max_overlap > st.max_overlap) {
      st.max_overlap = q.max_overlap;
      st.max_overlap_bead = q.max_bead;
    }
  }
  // Every bead-bead contact was seen from both beads.
  st.contacts = pc / 2;
  st.spring_energy += 0.5 * pspring;
}

}  // namespace magbeads::sim
