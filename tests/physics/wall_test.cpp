// Gravity, the vibrated cell and its walls: free fall (exact for KDK), a bounce to e^2 of the
// drop height, a bead resting on a floor vibrated below Gamma = 1, the cell motion z_cell(t),
// wall forces against Eq. 4 at rest, oblique impacts that never inject energy, and the
// sandpaper tilts of Eq. 6 (distribution on the cap, one draw per contact).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/physics/forces.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

using test::Bead;
using test::isolated_params;
using test::make_state;
using test::make_world;
using test::mid_z;
using test::same_bits;

constexpr double kG = 9.81;

TEST(FreeFall, FollowsParabolaExactly) {
  // KDK is exact for a constant force: z_n = z0 + v0 t_n - g t_n^2 / 2, v_n = v0 - g t_n.
  Params p = isolated_params();
  p.run.gravity = kG;
  p.cell.h = 0.2;
  const double z0 = 0.15, vx = 0.02, vz0 = 0.3;
  World w = make_world(p, {Bead{20e-3, 20e-3, z0, vx, 0.0, vz0}});
  double worst_z = 0.0, worst_v = 0.0;
  for (int k = 1; k <= 10000; ++k) {  // 0.1 s; the bead rises 4.6 mm and falls 15 mm
    ASSERT_TRUE(w.step().ok());
    const State& s = w.state();
    const double t = s.t;
    ASSERT_FALSE(s.floor_contact[0]);
    worst_z = std::max(worst_z, std::abs(s.z[0] - (z0 + vz0 * t - 0.5 * kG * t * t)));
    worst_v = std::max(worst_v, std::abs(s.vz[0] - (vz0 - kG * t)));
    EXPECT_EQ(s.vx[0], vx);
    EXPECT_EQ(s.fz[0], -p.bead.mass() * kG);
  }
  // Rounding only: 1e4 steps of O(1e-17) m each.
  EXPECT_LT(worst_z, 1e-12);
  EXPECT_LT(worst_v, 1e-12);
  // x += v_x dt, 1e4 times at x ~ 0.02 m: at most half an ulp (1.7e-18 m) lost per step.
  EXPECT_NEAR(w.state().x[0], 20e-3 + vx * 0.1, 1e4 * 1.8e-18);
  EXPECT_DOUBLE_EQ(w.state().t, 0.1);
}

TEST(FreeFall, BounceOnFixedFloorReturnsToESquaredHeight) {
  // Dropped from H above the contact plane, the bead comes back to e^2 H (e_floor = 0.7).
  // Gravity during the 0.45 ms contact shifts this by O(g t_c / v) ~ 1 %.
  Params p = isolated_params();
  p.run.gravity = kG;
  p.cell.h = 20e-3;
  p.contact.e_floor = 0.7;
  p.contact.floor_tilt_max = 0.0;
  const double R = p.bead.radius(), plane = p.cell.sandpaper_thickness + R, H = 5e-3;
  World w = make_world(p, {Bead{20e-3, 20e-3, plane + H}});
  bool bounced = false;
  double apex = 0.0;
  for (int k = 0; k < 100000; ++k) {
    ASSERT_TRUE(w.step().ok());
    const State& s = w.state();
    if (s.floor_contact[0]) bounced = true;
    if (bounced && !s.floor_contact[0]) {
      apex = std::max(apex, s.z[0] - plane);
      if (s.vz[0] < 0.0) break;
    }
  }
  ASSERT_TRUE(bounced);
  std::printf("bounce: apex / H = %.5f (e^2 = 0.49)\n", apex / H);
  EXPECT_NEAR(apex / H, 0.49, 0.03 * 0.49);
  EXPECT_EQ(w.state().vx[0], 0.0);
}

TEST(CellMotion, SinusoidWithAmplitudeFromGamma) {
  const Params p;  // Gamma = 2.23, f = 300 Hz
  const Derived d = derive(p);
  const double w = 2.0 * constants::pi * 300.0;
  const double A = 2.23 * 9.81 / (w * w);
  EXPECT_NEAR(A, 6.157e-6, 0.0005e-6);
  EXPECT_NEAR(d.amplitude, A, 1e-18);
  EXPECT_NEAR(d.omega, w, 1e-12);
  for (double t : {0.0, 1e-4, 1.0 / 1200, 2.5e-3, 0.123456}) {
    const CellMotion c = cell_motion(p.cell, d, t);
    EXPECT_NEAR(c.z, A * std::sin(w * t), 1e-18) << t;
    EXPECT_NEAR(c.v, A * w * std::cos(w * t), 1e-15) << t;
  }
  // Peak acceleration A omega^2 = Gamma g.
  EXPECT_NEAR(d.amplitude * d.omega * d.omega, 2.23 * 9.81, 1e-12);
  // Phase phi0.
  Params q = p;
  q.cell.phase = 0.5 * constants::pi;
  EXPECT_NEAR(cell_motion(q.cell, derive(q), 0.0).z, A, 1e-18);
}

TEST(Walls, FloorForceAtRestMatchesEq4WithMovingCell) {
  // A bead overlapping the floor by delta at time t: F_z = k_n delta + gamma_floor v_cell(t) - m g
  // (the overlap rate is v_z - v_cell), with the contact plane at z_cell(t) + xi.
  Params p;
  p.contact.floor_tilt_max = 0.0;
  p.field.points = {{0.0, 0.0}};
  p.run.threads = 1;
  const Derived d = derive(p);
  const double t = 3.3e-4, delta = 4e-6, R = p.bead.radius();
  const CellMotion c = cell_motion(p.cell, d, t);
  State s = make_state(p, {Bead{30e-3, 30e-3, c.z + p.cell.sandpaper_thickness + R - delta}}, t);
  const World w(p, s);
  EXPECT_TRUE(w.state().floor_contact[0]);
  const double want = p.contact.k_n * delta + d.gamma_floor * c.v - d.mass * p.run.gravity;
  EXPECT_NEAR(w.state().fz[0], want, 1e-12);
  EXPECT_EQ(w.state().fx[0], 0.0);
  EXPECT_NEAR(w.stats().spring_energy, 0.5 * p.contact.k_n * delta * delta, 1e-20);
  EXPECT_EQ(w.stats().wall_contacts, 1);
  // The lid moves with the cell: contact plane at z_cell(t) + h, normal -e_z.
  State l = make_state(p, {Bead{30e-3, 30e-3, c.z + p.cell.h - R + delta}}, t);
  const World wl(p, l);
  const double want_lid = -p.contact.k_n * delta + d.gamma_lid * c.v - d.mass * p.run.gravity;
  EXPECT_NEAR(wl.state().fz[0], want_lid, 1e-12);
  EXPECT_FALSE(wl.state().floor_contact[0]);
}

// Where no bead can touch floor and lid at once (h - xi >= a) the wall pass evaluates one
// contact law per bead, for the nearer plate: the same forces, torques and tallies, to the
// bit, as both laws for every bead (both_plates), for beads on the tilted sandpaper, under the
// lid and in flight, moving and spinning.  In a gap narrower than a bead, both contacts act.
TEST(Walls, OnePlateAtATimeGivesTheBitsOfBothPlates) {
  Params p;
  p.run.threads = 1;
  const Derived d = derive(p);
  const double t = 2.1e-3, R = p.bead.radius();
  const CellMotion c = cell_motion(p.cell, d, t);
  const double zf = c.z + p.cell.sandpaper_thickness, zl = c.z + p.cell.h;
  std::vector<Bead> beads;
  for (int k = 0; k < 64; ++k) {
    const double u = (k % 8) / 7.0;  // from 6 um into the sandpaper to 6 um into the lid
    const double z = zf + R - 6e-6 + u * ((zl - R + 6e-6) - (zf + R - 6e-6));
    beads.push_back(Bead{(3 + (k % 8) * 6) * 1e-3, (3 + (k / 8) * 6) * 1e-3, z, 0.01 * std::sin(k), 0.02 * std::cos(k),
                         0.03 * std::sin(2.0 * k), 40.0 * std::cos(3.0 * k), 30.0 * std::sin(k), 20.0});
  }
  State s = make_state(p, beads, t);
  for (int k = 0; k < 64; ++k) {  // tilted sandpaper normals
    const double a = 0.03 * std::sin(5.0 * k), b = 0.03 * std::cos(7.0 * k);
    s.floor_nx[k] = a;
    s.floor_ny[k] = b;
    s.floor_nz[k] = std::sqrt(1.0 - a * a - b * b);
  }
  const ForceContext ctx{&p, &d, Box{p.cell.lx, p.cell.ly, p.cell.periodic}, 1};
  State one = s, both = s;
  Tally t1, t2;
  t1.reset(s.size());
  t2.reset(s.size());
  add_wall_forces(ctx, t, one, t1, true);
  add_wall_forces(ctx, t, both, t2, true, /*both_plates=*/true);
  int touching = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(same_bits(one.fx[i], both.fx[i]) && same_bits(one.fy[i], both.fy[i]) &&
                same_bits(one.fz[i], both.fz[i]))
        << "bead " << i;
    EXPECT_TRUE(same_bits(one.tx[i], both.tx[i]) && same_bits(one.ty[i], both.ty[i]) &&
                same_bits(one.tz[i], both.tz[i]))
        << "bead " << i;
    EXPECT_EQ(t1.contacts[i], t2.contacts[i]);
    EXPECT_EQ(t1.overlap[i], t2.overlap[i]);
    EXPECT_EQ(t1.spring[i], t2.spring[i]);
    touching += t1.contacts[i];
  }
  EXPECT_EQ(touching, 16) << "a row on the sandpaper and a row under the lid";
  // A gap narrower than a bead: one bead presses on both plates, and both push it.
  Params q = p;
  q.cell.h = p.cell.sandpaper_thickness + 0.99 * p.bead.diameter;
  const Derived dq = derive(q);
  const CellMotion cq = cell_motion(q.cell, dq, t);
  State sq = make_state(
      q, {Bead{30e-3, 30e-3, cq.z + q.cell.sandpaper_thickness + 0.5 * (q.cell.h - q.cell.sandpaper_thickness)}}, t);
  sq.floor_contact[0] = 1;
  Tally tq;
  tq.reset(1);
  add_wall_forces(ForceContext{&q, &dq, Box{q.cell.lx, q.cell.ly, q.cell.periodic}, 1}, t, sq, tq, true);
  EXPECT_EQ(tq.contacts[0], 2);
}

TEST(Walls, SideWallsPushInwardOnlyWhenClosed) {
  Params p = isolated_params();
  p.cell.periodic = false;
  p.cell.lx = 10e-3;
  p.cell.ly = 8e-3;
  const double R = p.bead.radius(), z = mid_z(p), dl = 3e-6;
  const World w = make_world(p, {Bead{R - dl, 4e-3, z}, Bead{p.cell.lx - R + dl, 4e-3, z}, Bead{5e-3, R - dl, z},
                                 Bead{5e-3, p.cell.ly - R + dl, z}});
  const State& s = w.state();
  const double k = p.contact.k_n;
  EXPECT_NEAR(s.fx[0], k * dl, 1e-12);
  EXPECT_NEAR(s.fx[1], -k * dl, 1e-12);
  EXPECT_NEAR(s.fy[2], k * dl, 1e-12);
  EXPECT_NEAR(s.fy[3], -k * dl, 1e-12);
  EXPECT_EQ(w.stats().wall_contacts, 4);
  p.cell.periodic = true;
  const World wp = make_world(p, {Bead{R - dl, 4e-3, z}});
  EXPECT_EQ(wp.state().fx[0], 0.0);
  EXPECT_EQ(wp.stats().wall_contacts, 0);
}

TEST(Walls, RestingBeadNeverLeavesFloorVibratedBelowOneG) {
  // Gamma = 0.8 < 1: the floor never accelerates down faster than g, so a resting bead stays
  // on it.  With k_n = 200 N/m (omega_0 = 7000 1/s vs 1885 1/s) the overlap oscillates by
  // about 0.86 of its static value m g / k_n, so contact holds with a 14 % margin.
  Params p;
  p.cell.gamma = 0.8;
  p.field.points = {{0.0, 0.0}};
  p.run.threads = 1;
  const Derived d = derive(p);
  const double R = p.bead.radius();
  const CellMotion c0 = cell_motion(p.cell, d, 0.0);
  State s =
      make_state(p, {Bead{30e-3, 30e-3, c0.z + p.cell.sandpaper_thickness + R - d.mass * p.run.gravity / p.contact.k_n,
                          0.0, 0.0, c0.v}});
  World w(p, s);
  ASSERT_TRUE(w.advance(10000).ok());  // 0.1 s to settle
  double worst = -1.0;                 // largest (z - z_floor - R): must stay negative
  for (int k = 0; k < 20000; ++k) {    // 0.2 s = 60 periods
    ASSERT_TRUE(w.step().ok());
    const State& st = w.state();
    ASSERT_TRUE(st.floor_contact[0]) << "left the floor at t = " << st.t;
    const double gap = st.z[0] - (w.cell(st.t).z + p.cell.sandpaper_thickness) - R;
    worst = std::max(worst, gap);
  }
  std::printf("resting at Gamma = 0.8: largest z - z_floor - R = %.3e m (static overlap %.3e m)\n", worst,
              d.mass * p.run.gravity / p.contact.k_n);
  EXPECT_LT(worst, 0.0);
  EXPECT_LT(worst, -0.05 * d.mass * p.run.gravity / p.contact.k_n);
  // And at Gamma = 2.23 the same bead takes off.
  p.cell.gamma = 2.23;
  World wd(p, make_state(p, {Bead{30e-3, 30e-3, p.cell.sandpaper_thickness + R}}));
  bool left = false;
  for (int k = 0; k < 5000 && !left; ++k) {
    ASSERT_TRUE(wd.step().ok());
    left = !wd.state().floor_contact[0];
  }
  EXPECT_TRUE(left);
}

TEST(Walls, ObliqueImpactsNeverInjectEnergy) {
  // STYLE.md pitfall (LAMMPS PR #5007): check energy at grazing wall impacts.  Fixed walls,
  // no gravity, impacts from 5 to 85 degrees off the normal.
  //  * Elastic and frictionless: the tangential velocity is untouched (bit for bit) and the
  //    normal speed comes back to within the leapfrog error of a linear spring hit at an
  //    arbitrary phase, (omega_0 dt)^2 / 8 = 6.1e-4 at k_n = 200 N/m, dt = 1e-5 s; the kinetic
  //    energy ratio is then within twice that times cos^2 of the angle.
  //  * With friction (mu = 0.5) and e < 1: translational + rotational energy never grows.
  for (const double angle : {5.0, 30.0, 60.0, 85.0}) {  // from the wall normal, degrees
    for (const bool friction : {false, true}) {
      for (const int wall : {0, 1, 2}) {  // lid, untilted floor, side wall x = 0
        Params p = isolated_params();
        p.cell.periodic = false;
        p.contact.floor_tilt_max = 0.0;
        if (!friction) {
          p.contact.mu = 0.0;
          p.contact.e_lid = p.contact.e_floor = p.contact.e_side = 1.0;
        }
        const double v = 0.2, th = angle * constants::pi / 180.0, R = p.bead.radius();
        const double vn = v * std::cos(th), vt = v * std::sin(th);
        Bead b{25e-3, 25e-3, mid_z(p)};
        if (wall == 0) {
          b.z = p.cell.h - R - 2.3 * vn * p.run.dt;
          b.vz = vn;
          b.vx = vt;
        }
        if (wall == 1) {
          b.z = p.cell.sandpaper_thickness + R + 2.3 * vn * p.run.dt;
          b.vz = -vn;
          b.vx = vt;
        }
        if (wall == 2) {
          b.x = R + 2.3 * vn * p.run.dt;
          b.vx = -vn;
          b.vy = vt;
        }
        World w = make_world(p, {b});
        const double e0 = w.energies().translational + w.energies().rotational;
        ASSERT_TRUE(w.advance(300).ok());
        ASSERT_EQ(w.stats().wall_contacts, 0);
        const State& s = w.state();
        const Energies e = w.energies();
        const double e1 = e.translational + e.rotational;
        if (friction) {
          EXPECT_LE(e1, e0) << angle << " wall " << wall;
        } else {
          const double w0dt = std::sqrt(p.contact.k_n / p.bead.mass()) * p.run.dt;
          const double vn_out = wall == 0 ? -s.vz[0] : wall == 1 ? s.vz[0] : s.vx[0];
          const double vt_out = wall == 2 ? s.vy[0] : s.vx[0];
          EXPECT_EQ(vt_out, vt) << angle << " wall " << wall;
          EXPECT_NEAR(vn_out / vn, 1.0, w0dt * w0dt / 8) << angle << " wall " << wall;
          EXPECT_NEAR(e1 / e0, 1.0, 2 * w0dt * w0dt / 8 * std::cos(th) * std::cos(th)) << angle << " wall " << wall;
          EXPECT_EQ(e.rotational, 0.0);
        }
      }
    }
  }
}

// ---- Sandpaper tilts, Eq. 6 ----------------------------------------------------------

// Kolmogorov-Smirnov statistic sqrt(n) D_n of samples against U[0, 1].
double ks_uniform(std::vector<double> u) {
  std::sort(u.begin(), u.end());
  const double n = static_cast<double>(u.size());
  double d = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) d = std::max({d, (i + 1) / n - u[i], u[i] - i / n});
  return std::sqrt(n) * d;
}
// P(sqrt(n) D > 1.949) = 0.001 for large n.
constexpr double kKs999 = 1.949;

TEST(Sandpaper, SampleCapIsUniformOnTheCap) {
  for (const double alpha : {0.044, 0.5, 1.2}) {
    Rng rng(2024);
    const int n = 100000;
    std::vector<double> uc, uphi;
    const double ca = std::cos(alpha);
    for (int k = 0; k < n; ++k) {
      double nx, ny, nz;
      sample_cap(rng, alpha, nx, ny, nz);
      ASSERT_NEAR(nx * nx + ny * ny + nz * nz, 1.0, 1e-15);  // a few ulps of rounding
      ASSERT_GE(nz, ca - 1e-15) << alpha;
      // Uniform on the cap <=> cos(theta) ~ U[cos alpha, 1] and azimuth ~ U[0, 2 pi).
      uc.push_back((1.0 - nz) / (1.0 - ca));
      uphi.push_back((std::atan2(ny, nx) + constants::pi) / (2.0 * constants::pi));
    }
    EXPECT_LT(ks_uniform(uc), kKs999) << "cos(theta) alpha = " << alpha;
    EXPECT_LT(ks_uniform(uphi), kKs999) << "azimuth alpha = " << alpha;
    // Mean tilt angle on a uniform cap (small alpha): <theta> = 2 alpha / 3; uniform theta would give alpha/2.
    if (alpha < 0.1) {
      double mean = 0.0;
      for (double u : uc) mean += std::acos(1.0 - u * (1.0 - ca));
      EXPECT_NEAR(mean / n / alpha, 2.0 / 3.0, 0.005);
    }
  }
}

TEST(Sandpaper, KsStatisticRejectsUniformTheta) {
  // The test above can fail: a sampler with theta ~ U[0, alpha] (not area-uniform) is rejected.
  Rng rng(2024);
  const double alpha = 0.044, ca = std::cos(alpha);
  std::vector<double> uc;
  for (int k = 0; k < 100000; ++k) uc.push_back((1.0 - std::cos(alpha * rng.uniform())) / (1.0 - ca));
  EXPECT_GT(ks_uniform(uc), 10 * kKs999);
}

TEST(Sandpaper, ZeroTiltGivesVerticalNormal) {
  Rng rng(3);
  double nx, ny, nz;
  sample_cap(rng, 0.0, nx, ny, nz);
  EXPECT_EQ(nz, 1.0);
  EXPECT_EQ(nx * nx + ny * ny, 0.0);
}

TEST(Sandpaper, OneNormalPerFloorContactKeptUntilTheBeadLeaves) {
  // A bead bouncing on the vibrated sandpaper (Gamma = 2.23, gravity): record the normal every step.
  Params p;
  p.field.points = {{0.0, 0.0}};
  p.run.threads = 1;
  p.cell.periodic = true;
  const double R = p.bead.radius(), alpha = p.contact.floor_tilt_max;
  World w = make_world(p, {Bead{30e-3, 30e-3, p.cell.sandpaper_thickness + R + 0.2e-3, 0.0, 0.0, -0.1}});
  int contacts = 0, contact_steps = 0;
  bool in = false;
  double nx = 0, ny = 0, nz = 1;
  std::vector<double> first_nx;
  for (int k = 0; k < 50000; ++k) {  // 0.5 s
    ASSERT_TRUE(w.step().ok());
    const State& s = w.state();
    const bool touching = s.z[0] - (w.cell(s.t).z + p.cell.sandpaper_thickness) - R < 0.0;
    ASSERT_EQ(static_cast<bool>(s.floor_contact[0]), touching) << s.t;
    if (touching) {
      ++contact_steps;
      if (!in) {
        ++contacts;
        // A new contact draws a new normal (distinct from the last one).
        EXPECT_FALSE(same_bits(s.floor_nx[0], nx) && same_bits(s.floor_ny[0], ny));
        nx = s.floor_nx[0];
        ny = s.floor_ny[0];
        nz = s.floor_nz[0];
        first_nx.push_back(nx);
        EXPECT_NEAR(nx * nx + ny * ny + nz * nz, 1.0, 1e-15);
        EXPECT_GE(nz, std::cos(alpha) - 1e-15);
      } else {
        // The same contact keeps its normal, bit for bit.
        EXPECT_TRUE(same_bits(s.floor_nx[0], nx) && same_bits(s.floor_ny[0], ny) && same_bits(s.floor_nz[0], nz))
            << "normal changed during a contact at t = " << s.t;
      }
    }
    in = touching;
  }
  EXPECT_GT(contacts, 20);
  EXPECT_GT(contact_steps, 2 * contacts);  // contacts last several steps
  // The tilts redirect vertical speed sideways: the bead must have moved horizontally.
  EXPECT_GT(std::hypot(w.state().vx[0], w.state().vy[0]), 0.0);
}

}  // namespace
}  // namespace magbeads::sim
