// Contacts, Eq. 3-5: restitution and duration of head-on collisions against the
// damped-oscillator closed forms, the contact law's algebra, and friction (rolling
// without slipping at 5/7 of the launch speed, with no chatter at k_t = 1e6 N s/m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/neighbour.hpp"
#include "sim/physics/reference.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

using test::Bead;
using test::isolated_params;
using test::make_world;
using test::mid_z;

// Closed forms for a linear spring k with dashpot tuned to restitution e, effective mass
// m_eff (written here independently of params.cpp): zeta = -ln e / sqrt(pi^2 + ln^2 e),
// t_c = pi / (omega_0 sqrt(1 - zeta^2)).
double zeta_of(double e) {
  const double le = std::log(e);
  return -le / std::sqrt(constants::pi * constants::pi + le * le);
}
double contact_time(double k, double m_eff, double e) {
  const double z = e >= 1.0 ? 0.0 : zeta_of(e);
  return constants::pi / (std::sqrt(k / m_eff) * std::sqrt(1.0 - z * z));
}

// Crossing time of a sampled signal through level, by linear interpolation between steps.
double crossing(double t0, double f0, double t1, double f1, double level) {
  return t0 + (level - f0) / (f1 - f0) * (t1 - t0);
}

struct Collision {
  double e = 0.0;    // measured restitution
  double t_c = 0.0;  // measured contact duration [s]
  double max_overlap = 0.0;
  double momentum_drift = 0.0;  // |sum m v_x after - before| / (m v)
  double spin = 0.0;            // largest |omega| seen
};

// Head-on bead-bead collision along x at relative speed v (each bead at +-v/2).
// `phase` in [0, 1) places the moment of first touch between two steps.
Collision bead_bead(const Params& p, double v, double phase = 0.5) {
  const double a = p.bead.diameter, z = mid_z(p), x0 = 20e-3;
  const double gap = (2.0 + phase) * v * p.run.dt;  // touch between steps 2 and 3
  World w = make_world(p, {Bead{x0, 25e-3, z, 0.5 * v}, Bead{x0 + a + gap, 25e-3, z, -0.5 * v}});
  Collision c;
  const double p0 = w.state().vx[0] + w.state().vx[1];
  auto sep = [&] { return w.state().x[1] - w.state().x[0]; };
  double r_prev = sep(), t_prev = w.state().t, t_in = -1.0, t_out = -1.0;
  for (int k = 0; k < 100000 && t_out < 0.0; ++k) {
    EXPECT_TRUE(w.step().ok());
    const double r = sep(), t = w.state().t;
    if (t_in < 0.0 && r < a) t_in = crossing(t_prev, r_prev, t, r, a);
    if (t_in >= 0.0 && r >= a && r_prev < a) t_out = crossing(t_prev, r_prev, t, r, a);
    c.max_overlap = std::max(c.max_overlap, a - r);
    for (int i = 0; i < 2; ++i)
      c.spin = std::max({c.spin, std::abs(w.state().wx[i]), std::abs(w.state().wy[i]), std::abs(w.state().wz[i])});
    r_prev = r;
    t_prev = t;
  }
  EXPECT_GT(t_out, 0.0) << "the beads never separated";
  EXPECT_TRUE(w.advance(3).ok());
  c.e = (w.state().vx[1] - w.state().vx[0]) / v;
  c.t_c = t_out - t_in;
  c.momentum_drift = std::abs(w.state().vx[0] + w.state().vx[1] - p0) / v;
  return c;
}

// Head-on bead-wall collision: towards the lid (up = true) or the floor at speed v.
Collision bead_wall(const Params& p, double v, bool up, double phase = 0.5) {
  const double R = p.bead.radius();
  const double plane = up ? p.cell.h - R : p.cell.sandpaper_thickness + R;  // contact at z = plane
  const double gap = (2.0 + phase) * v * p.run.dt;
  const double z0 = up ? plane - gap : plane + gap;
  World w = make_world(p, {Bead{20e-3, 20e-3, z0, 0, 0, up ? v : -v}});
  Collision c;
  // Signed distance into the wall: positive while in contact.
  auto depth = [&] { return up ? w.state().z[0] - plane : plane - w.state().z[0]; };
  double d_prev = depth(), t_prev = w.state().t, t_in = -1.0, t_out = -1.0;
  for (int k = 0; k < 100000 && t_out < 0.0; ++k) {
    EXPECT_TRUE(w.step().ok());
    const double d = depth(), t = w.state().t;
    if (t_in < 0.0 && d > 0.0) t_in = crossing(t_prev, d_prev, t, d, 0.0);
    if (t_in >= 0.0 && d <= 0.0 && d_prev > 0.0) t_out = crossing(t_prev, d_prev, t, d, 0.0);
    c.max_overlap = std::max(c.max_overlap, d);
    c.spin = std::max({c.spin, std::abs(w.state().wx[0]), std::abs(w.state().wy[0]), std::abs(w.state().wz[0])});
    d_prev = d;
    t_prev = t;
  }
  EXPECT_GT(t_out, 0.0) << "the bead never left the wall";
  EXPECT_TRUE(w.advance(3).ok());
  c.e = (up ? -w.state().vz[0] : w.state().vz[0]) / v;
  c.t_c = t_out - t_in;
  EXPECT_EQ(w.state().vx[0], 0.0);
  EXPECT_EQ(w.state().vy[0], 0.0);
  return c;
}

TEST(Restitution, DerivedDampingAndDurationsMatchClosedForms) {
  const Params p;
  const Derived d = derive(p);
  const double m = p.bead.mass();
  EXPECT_NEAR(m, 4.084e-6, 1e-9);
  // gamma = 2 zeta sqrt(k m_eff), m_eff = m/2 bead-bead, m bead-wall.
  EXPECT_NEAR(d.gamma_bead, 2 * zeta_of(0.9) * std::sqrt(200 * m / 2), 1e-15);
  EXPECT_NEAR(d.gamma_floor, 2 * zeta_of(p.contact.e_floor) * std::sqrt(200 * m), 1e-15);
  EXPECT_NEAR(d.gamma_lid, 2 * zeta_of(0.9) * std::sqrt(200 * m), 1e-15);
  // LAMMPS README: gamma_n / m_eff = 663.4 1/s bead-bead, 469.1 1/s bead-wall at e = 0.9.
  EXPECT_NEAR(d.gamma_bead / (m / 2), 663.4, 0.1);
  EXPECT_NEAR(d.gamma_lid / m, 469.1, 0.1);
  EXPECT_NEAR(d.contact_time_bead, contact_time(200, m / 2, 0.9), 1e-12 * d.contact_time_bead);
  EXPECT_NEAR(d.contact_time_bead, 3.17e-4, 0.01e-4);  // ../shared/anchors/lammps/README.md (the LAMMPS peer decks)
  EXPECT_NEAR(d.contact_time_wall, contact_time(200, m, 0.9), 1e-12 * d.contact_time_wall);
  EXPECT_EQ(damping_for_restitution(200, m, 1.0), 0.0);
  EXPECT_NEAR(d.mt_bead, m / 7, 1e-20);
  EXPECT_NEAR(d.mt_wall, 2 * m / 7, 1e-20);
}

// ---- Restitution over impact phases ----------------------------------------------------
//
// With a fixed step the moment of first touch falls anywhere between two steps, and the
// dashpot force, which jumps from 0 to gamma_n v at touch (and from -gamma_n e v to 0 at
// separation), is integrated from the nearest half step instead.  That misplaces up to
// gamma_n v dt / 2 of impulse at each end, so a single collision has
//   |e_measured / e - 1| <= (gamma_n / m_eff) (dt / 2) (1 + e) / e + (omega_0 dt)^2 / 8,
// the last term being the leapfrog error of the spring alone.  Averaged over uniformly
// distributed impact phases (what a gas samples) the first-order part cancels.  So each
// case below checks: the phase average within 1 % of e, every phase within that bound, and
// the contact duration (measured by interpolating the crossings) within 2 % of pi / omega_d.

struct PhaseStats {
  double e_mean = 0.0, e_worst = 0.0;    // mean and largest |e_measured / e - 1|
  double tc_mean = 0.0, tc_worst = 0.0;  // same for t_c against the closed form
};

template <class F>
PhaseStats over_phases(F collide, double e, double tc, int n = 16) {
  PhaseStats st;
  double em = 0.0, tm = 0.0;
  for (int k = 0; k < n; ++k) {
    const Collision c = collide((k + 0.5) / n);
    em += (c.e / e - 1.0) / n;
    tm += (c.t_c / tc - 1.0) / n;
    st.e_worst = std::max(st.e_worst, std::abs(c.e / e - 1.0));
    st.tc_worst = std::max(st.tc_worst, std::abs(c.t_c / tc - 1.0));
  }
  st.e_mean = std::abs(em);
  st.tc_mean = std::abs(tm);
  // Touch exactly at a step, or just after: the worst phases, where the number of steps in
  // contact changes (they count in the worst case, not in the uniform average).
  for (const double ph : {0.0, 1e-3}) {
    const Collision c = collide(ph);
    st.e_worst = std::max(st.e_worst, std::abs(c.e / e - 1.0));
    st.tc_worst = std::max(st.tc_worst, std::abs(c.t_c / tc - 1.0));
  }
  return st;
}

// The per-collision bound above, relative.
double phase_bound(double gamma, double m_eff, double k, double dt, double e) {
  const double w0dt = std::sqrt(k / m_eff) * dt;
  return gamma / m_eff * 0.5 * dt * (1.0 + e) / e + w0dt * w0dt / 8.0;
}

void expect_restitution(const PhaseStats& st, double bound, const char* what) {
  EXPECT_LT(st.e_mean, 0.01) << what << ": phase-averaged e off by " << st.e_mean;
  EXPECT_LT(st.e_worst, bound) << what << ": worst phase off by " << st.e_worst << ", bound " << bound;
  EXPECT_LT(st.tc_worst, 0.02) << what << ": contact time off by " << st.tc_worst;
  std::printf("%-28s e: mean %.3f%% worst %.3f%% (bound %.3f%%)  t_c: worst %.3f%%\n", what, 100 * st.e_mean,
              100 * st.e_worst, 100 * bound, 100 * st.tc_worst);
}

TEST(Restitution, HeadOnBeadBeadDefaults) {
  const Params p = isolated_params();
  const Derived d = derive(p);
  const double m2 = 0.5 * p.bead.mass();
  const PhaseStats st = over_phases([&](double ph) { return bead_bead(p, 0.1, ph); }, 0.9, d.contact_time_bead);
  expect_restitution(st, phase_bound(d.gamma_bead, m2, 200.0, p.run.dt, 0.9), "bead-bead e=0.9");
  // e_g = 0.9 at the paper's step is within 1 % for every phase.
  EXPECT_LT(st.e_worst, 0.01);
  const Collision c = bead_bead(p, 0.1);
  EXPECT_LT(c.momentum_drift, 1e-14);
  EXPECT_EQ(c.spin, 0.0);
  // Undamped estimate of the largest overlap: v / omega_0 with omega_0^2 = k / (m/2).
  EXPECT_LT(c.max_overlap, 0.1 / std::sqrt(200 / m2));
  EXPECT_GT(c.max_overlap, 0.5 * 0.1 / std::sqrt(200 / m2));
}

TEST(Restitution, HeadOnLid) {
  const Params p = isolated_params();
  const Derived d = derive(p);
  const PhaseStats st = over_phases([&](double ph) { return bead_wall(p, 0.1, true, ph); }, 0.9, d.contact_time_wall);
  expect_restitution(st, phase_bound(d.gamma_lid, d.mass, 200.0, p.run.dt, 0.9), "lid e=0.9");
  EXPECT_LT(st.e_worst, 0.01);
  EXPECT_EQ(bead_wall(p, 0.1, true).spin, 0.0);
}

TEST(Restitution, HeadOnFloorWithoutTilt) {
  Params p = isolated_params();
  p.contact.e_floor = 0.7;         // the paper's printed e_s
  p.contact.floor_tilt_max = 0.0;  // normal exactly e_z
  const Derived d = derive(p);
  const double tc = contact_time(p.contact.k_n, p.bead.mass(), 0.7);
  EXPECT_NEAR(contact_duration(p.contact.k_n, d.mass, d.gamma_floor), tc, 1e-12 * tc);
  const PhaseStats st = over_phases([&](double ph) { return bead_wall(p, 0.1, false, ph); }, 0.7, tc);
  expect_restitution(st, phase_bound(d.gamma_floor, d.mass, 200.0, p.run.dt, 0.7), "floor e=0.7");
  EXPECT_EQ(bead_wall(p, 0.1, false).spin, 0.0);
}

TEST(Restitution, FloorWithinOnePercentForEveryPhaseAtQuarterStep) {
  // At dt = 2.5 us the per-collision bound itself is below 1 % for e_floor = 0.7.
  Params p = isolated_params();
  p.contact.e_floor = 0.7;
  p.contact.floor_tilt_max = 0.0;
  p.run.dt = 2.5e-6;
  const Derived d = derive(p);
  const double bound = phase_bound(d.gamma_floor, d.mass, p.contact.k_n, p.run.dt, 0.7);
  ASSERT_LT(bound, 0.01);
  const double tc = contact_time(p.contact.k_n, p.bead.mass(), 0.7);
  const PhaseStats st = over_phases([&](double ph) { return bead_wall(p, 0.1, false, ph); }, 0.7, tc);
  EXPECT_LT(st.e_worst, bound);
  EXPECT_LT(st.tc_worst, 0.02);
}

TEST(Restitution, SideWallWhenNotPeriodic) {
  // A bead moving -x into the side wall at x = 0 of a closed cell (e_side = 0.9).
  Params p = isolated_params();
  p.cell.periodic = false;
  const double R = p.bead.radius(), v = 0.1;
  World w = make_world(p, {Bead{R + 2.5 * v * p.run.dt, 20e-3, mid_z(p), -v}});
  ASSERT_TRUE(w.advance(200).ok());
  EXPECT_NEAR(w.state().vx[0] / v, 0.9, 0.009);
  EXPECT_EQ(w.state().vz[0], 0.0);
}

struct Variant {
  double e, kn, dt, v;
};

class RestitutionVariants : public ::testing::TestWithParam<Variant> {};

TEST_P(RestitutionVariants, BeadBeadAndWall) {
  const Variant var = GetParam();
  Params p = isolated_params();
  p.contact.e_bead = p.contact.e_lid = p.contact.e_floor = var.e;
  p.contact.k_n = var.kn;
  p.run.dt = var.dt;
  p.contact.floor_tilt_max = 0.0;
  const Derived d = derive(p);
  const double m = p.bead.mass();
  char what[64];
  std::snprintf(what, sizeof what, "e=%.2f k_n=%g dt=%g bead", var.e, var.kn, var.dt);
  expect_restitution(
      over_phases([&](double ph) { return bead_bead(p, var.v, ph); }, var.e, contact_time(var.kn, m / 2, var.e)),
      phase_bound(d.gamma_bead, m / 2, var.kn, var.dt, var.e), what);
  for (bool up : {true, false}) {
    std::snprintf(what, sizeof what, "e=%.2f k_n=%g dt=%g %s", var.e, var.kn, var.dt, up ? "lid" : "floor");
    expect_restitution(
        over_phases([&](double ph) { return bead_wall(p, var.v, up, ph); }, var.e, contact_time(var.kn, m, var.e)),
        phase_bound(up ? d.gamma_lid : d.gamma_floor, m, var.kn, var.dt, var.e), what);
  }
}

// e = 0.5, 0.99 and 1 at the paper's k_n and dt; k_n = 1e4 N/m (t_c = 45 us bead-bead) at
// dt = 1e-6 s, about the paper's 32 steps per contact, and at a faster impact.
INSTANTIATE_TEST_SUITE_P(Contact, RestitutionVariants,
                         ::testing::Values(Variant{0.5, 200.0, 1e-5, 0.1}, Variant{0.99, 200.0, 1e-5, 0.1},
                                           Variant{1.0, 200.0, 1e-5, 0.1}, Variant{0.9, 1e4, 1e-6, 0.3},
                                           Variant{0.5, 1e4, 1e-6, 0.3}, Variant{0.7, 1e4, 1e-6, 1.0}));

TEST(ContactLaw, NormalAndImplicitTangential) {
  const Params p;
  const Derived d = derive(p);
  const double dt = p.run.dt, kt = p.contact.k_t;
  const ContactLaw law = ContactLaw::make(200.0, 1e-3, 0.5, kt, dt, d.mt_wall);
  // Eq. 4: F_n = -k_n delta - gamma_n d(delta)/dt.
  EXPECT_DOUBLE_EQ(law.normal(-1e-5, -0.1), 200.0 * 1e-5 + 1e-3 * 0.1);
  EXPECT_DOUBLE_EQ(law.normal(-1e-5, 0.0), 2e-3);
  // Implicit constant: kt / (1 + kt dt / m_t).
  EXPECT_DOUBLE_EQ(law.kt_eff, kt / (1.0 + kt * dt / d.mt_wall));
  // Below the Coulomb bound: F_t = -kt_eff u, antiparallel to u.
  double fx, fy, fz;
  law.tangential(1e-6, -2e-6, 0.0, 1.0, fx, fy, fz);
  EXPECT_DOUBLE_EQ(fx, -law.kt_eff * 1e-6);
  EXPECT_DOUBLE_EQ(fy, law.kt_eff * 2e-6);
  EXPECT_EQ(fz, 0.0);
  // Above: |F_t| = mu |F_n| along -u.
  law.tangential(0.3, 0.4, 0.0, 2e-3, fx, fy, fz);
  EXPECT_NEAR(std::hypot(fx, fy), 0.5 * 2e-3, 1e-18);
  EXPECT_NEAR(fx / fy, 0.75, 1e-12);
  EXPECT_LT(fx, 0.0);
  // The impulse of one step never reverses the slip, whatever its size (the point of the implicit law).
  for (double u : {1e-12, 1e-8, 1e-5, 1e-3, 1.0})
    for (double mt : {d.mt_bead, d.mt_wall}) {
      const ContactLaw l = ContactLaw::make(200.0, 0.0, 0.5, kt, dt, mt);
      l.tangential(u, 0.0, 0.0, 1.0, fx, fy, fz);
      const double after = u + fx * dt / mt;
      EXPECT_GE(after, 0.0) << u;
      EXPECT_LT(after, u) << u;
    }
}

TEST(ContactLaw, TangentialForceOnBeadsIsEqualAndOppositeWithConsistentTorques) {
  // Two overlapping beads, one spinning: equal and opposite forces, torques R n x F on each.
  Params p = isolated_params();
  const double a = p.bead.diameter, R = 0.5 * a, z = mid_z(p);
  const World w = make_world(p, {Bead{20e-3, 20e-3, z, 0, 0, 0, 0, 0, 30.0}, Bead{20e-3 + a - 2e-6, 20e-3, z}});
  const State& s = w.state();
  EXPECT_EQ(s.fx[0], -s.fx[1]);
  EXPECT_EQ(s.fy[0], -s.fy[1]);
  EXPECT_EQ(s.fz[0], -s.fz[1]);
  // Normal: k_n * 2 um, repulsive.
  EXPECT_NEAR(s.fx[1], 200.0 * 2e-6, 1e-12);
  // Bead 0 spins +z: its contact point (+R e_x) moves +y at R w; bead 1's point lags, so the
  // slip of 1 relative to 0 is -R w e_y, friction on 1 is +y, on 0 is -y.
  EXPECT_GT(s.fy[1], 0.0);
  // Torque on each bead = (lever) x F_t, levers +R e_x (bead 0) and -R e_x (bead 1): both -z.
  EXPECT_NEAR(s.tz[0], R * s.fy[0], 1e-22);
  EXPECT_NEAR(s.tz[1], -R * s.fy[1], 1e-22);
  EXPECT_LT(s.tz[0], 0.0);
  EXPECT_LT(s.tz[1], 0.0);
}

// A bead launched sliding at v0 (omega = 0) on a fixed, untilted floor under gravity.
struct Slide {
  double v_final = 0.0, slip_final = 0.0, omega_final = 0.0;
  bool sign_change = false;
  int sliding_steps = 0;
};
Slide slide(double v0, double mu, double kt) {
  Params p = isolated_params();
  p.run.gravity = 9.81;
  p.contact.floor_tilt_max = 0.0;
  p.contact.mu = mu;
  p.contact.k_t = kt;
  const double R = p.bead.radius(), m = p.bead.mass();
  // Resting overlap m g / k_n, so the normal force is m g from the first step.
  const double z0 = p.cell.sandpaper_thickness + R - m * 9.81 / p.contact.k_n;
  World w = make_world(p, {Bead{20e-3, 20e-3, z0, v0}});
  Slide out;
  for (int k = 0; k < 3000; ++k) {
    EXPECT_TRUE(w.step().ok());
    const State& s = w.state();
    EXPECT_TRUE(s.floor_contact[0]) << k;
    // Slip of the contact point at -R e_z: u_x = v_x - R omega_y.
    const double u = s.vx[0] - R * s.wy[0];
    // Reversal beyond rounding: once rolling, u = v_x - R omega_y is the difference of two
    // numbers ~ v0 and sits at a few ulps (1e-17 m/s); chatter would flip it by ~ (7/2) mu g dt
    // = 2e-4 m/s.  u starts at +v0.
    if (u < -1e-12) out.sign_change = true;
    if (u > 1e-6) ++out.sliding_steps;
  }
  const State& s = w.state();
  out.v_final = s.vx[0];
  out.slip_final = s.vx[0] - R * s.wy[0];
  out.omega_final = s.wy[0];
  return out;
}

TEST(Friction, SlidingBeadEndsRollingAtFiveSevenths) {
  // Solid sphere, I = (2/5) m R^2 = m a^2 / 10: v_final = 5/7 v0, after t* = 2 v0 / (7 mu g).
  const double v0 = 0.1, mu = 0.5, g = 9.81, dt = 1e-5;
  const Slide s = slide(v0, mu, 1e6);
  std::printf("slide: v_final / v0 = %.6f (5/7 = %.6f), final slip %.2e m/s, sliding %d steps (t* / dt = %.1f)\n",
              s.v_final / v0, 5.0 / 7.0, s.slip_final, s.sliding_steps, 2.0 * v0 / (7.0 * mu * g) / dt);
  EXPECT_NEAR(s.v_final, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  EXPECT_LT(std::abs(s.slip_final), 1e-6);
  EXPECT_NEAR(s.omega_final * 0.5e-3, s.v_final, 1e-6);  // rolling: v = omega R
  EXPECT_FALSE(s.sign_change) << "the slip reversed during the slide (chatter)";
  const double t_star = 2.0 * v0 / (7.0 * mu * g);
  EXPECT_NEAR(s.sliding_steps * dt, t_star, 0.02 * t_star);
}

TEST(Friction, FiveSeventhsIndependentOfMuAndSpeed) {
  for (const auto& [v0, mu] : {std::pair{0.05, 0.2}, std::pair{0.3, 0.8}}) {
    const Slide s = slide(v0, mu, 1e6);
    EXPECT_NEAR(s.v_final, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0) << v0 << " " << mu;
    EXPECT_LT(std::abs(s.slip_final), 1e-6);
    EXPECT_FALSE(s.sign_change);
  }
}

TEST(Friction, FrictionlessFloorKeepsSliding) {
  const Slide s = slide(0.1, 0.0, 1e6);
  EXPECT_EQ(s.v_final, 0.1);
  EXPECT_EQ(s.omega_final, 0.0);
}

// The one-sided contact pass (each contact evaluated once, from its lower-numbered bead, and
// handed to the other negated) gives the two-sided pass's forces, torques and tallies bit for
// bit, on closed and periodic sides and for 1 and 2 threads: a jammed, moving, spinning pack.
TEST(ContactPass, OneSidedEqualsTwoSidedBitForBit) {
  for (const bool periodic : {false, true}) {
    Params p;
    p.cell.periodic = periodic;
    p.cell.lx = p.cell.ly = 16e-3;
    p.init.n = 160;  // phi = 0.49
    p.run.seed = 3;
    State s = make_initial_state(p);
    std::mt19937 gen(5);
    std::normal_distribution<double> jitter(0.0, 0.3e-3), vel(0.0, 0.05), spin(0.0, 60.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
      s.x[i] = std::clamp(s.x[i] + jitter(gen), 0.0, p.cell.lx - 1e-9);
      s.y[i] = std::clamp(s.y[i] + jitter(gen), 0.0, p.cell.ly - 1e-9);
      s.z[i] += jitter(gen);
      s.vx[i] = vel(gen);
      s.vy[i] = vel(gen);
      s.vz[i] = vel(gen);
      s.wx[i] = spin(gen);
      s.wy[i] = spin(gen);
      s.wz[i] = spin(gen);
    }
    const Derived d = derive(p);
    const Box box{p.cell.lx, p.cell.ly, periodic};
    set_reference(s, box);
    NeighbourList nl;
    nl.half = false;
    nl.cutoff = p.bead.diameter + 0.5e-3;
    build_list(s, box, nl, 2);
    ContactPairs cp;
    index_contact_pairs(nl, cp);
    const std::size_t n = s.size();
    State two = s;
    Tally t_two;
    t_two.reset(n);
    reference::add_contact_forces(ForceContext{&p, &d, box, 2}, nl, two, t_two);
    int contacts = 0;
    for (const int c : t_two.contacts) contacts += c;
    ASSERT_GT(contacts / 2, 30) << "the pack has contacts";
    for (const int threads : {1, 2}) {
      State one = s;
      Tally t_one;
      t_one.reset(n);
      add_contact_forces(ForceContext{&p, &d, box, threads}, nl, cp, one, t_one);
      int differ = 0;
      for (std::size_t i = 0; i < n; ++i) {
        differ += !test::same_bits(one.fx[i], two.fx[i]) + !test::same_bits(one.fy[i], two.fy[i]) +
                  !test::same_bits(one.fz[i], two.fz[i]) + !test::same_bits(one.tx[i], two.tx[i]) +
                  !test::same_bits(one.ty[i], two.ty[i]) + !test::same_bits(one.tz[i], two.tz[i]) +
                  !test::same_bits(t_one.spring[i], t_two.spring[i]) +
                  !test::same_bits(t_one.overlap[i], t_two.overlap[i]) + (t_one.contacts[i] != t_two.contacts[i]);
      }
      EXPECT_EQ(differ, 0) << "periodic " << periodic << ", " << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace magbeads::sim
