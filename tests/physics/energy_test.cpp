// Energy conservation of the whole step for a conservative model: e = 1 on every contact
// (no dashpots), mu = 0 (no friction), no drive, no gravity, untilted floor (a tilted normal
// with the overlap measured from the flat plane is not a gradient force), and a dipole
// cutoff larger than the closed cell, so no pair ever crosses r_c (a truncated, unshifted
// potential would jump there).  What is left is a Hamiltonian system integrated by a
// symplectic KDK leapfrog: the total energy must fluctuate but not drift.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

using test::Bead;
using test::make_world;

Params conservative_params() {
  Params p;
  p.run.gravity = 0.0;
  p.cell.gamma = 0.0;
  p.cell.periodic = false;
  p.cell.lx = 8e-3;
  p.cell.ly = 8e-3;
  p.cell.h = 1.8e-3;
  p.contact.e_bead = p.contact.e_floor = p.contact.e_lid = p.contact.e_side = 1.0;
  p.contact.mu = 0.0;
  p.contact.floor_tilt_max = 0.0;
  p.field.points = {{0.0, 0.03}};
  // Farther than any two beads can be (diagonal of 8 x 8 x 1.8 mm is 11.5 mm).
  p.magnetic.cutoff = 14e-3;
  p.magnetic.far_every = 1;  // the paper's direct sum every step unless a test asks for the split
  p.run.threads = 1;
  return p;
}

// 36 beads on a 6 x 6 lattice (spacing 1.33 mm) at alternating heights, with random
// velocities of 0.15 m/s rms per component.
std::vector<Bead> dense_beads(const Params& p) {
  std::mt19937_64 gen(5);
  std::normal_distribution<double> v(0.0, 0.15);
  std::vector<Bead> beads;
  const double s = p.cell.lx / 6, R = p.bead.radius();
  const double zlo = p.cell.sandpaper_thickness + R + 0.05e-3, zhi = p.cell.h - R - 0.05e-3;
  for (int iy = 0; iy < 6; ++iy)
    for (int ix = 0; ix < 6; ++ix)
      beads.push_back(Bead{(ix + 0.5) * s, (iy + 0.5) * s, (ix + iy) % 2 ? zlo : zhi, v(gen), v(gen), v(gen)});
  return beads;
}

// Runs `steps` steps and reports the largest |E(t) - E(0)| / KE(0) sampled every 100 steps,
// and the number of contact events (contact-steps divided by steps per contact).
struct EnergyRun {
  double worst = 0.0, ke0 = 0.0, u_mag = 0.0, events = 0.0, secs = 0.0;
};
EnergyRun run_conservative(double dt, int steps, int far_every = 1) {
  Params p = conservative_params();
  p.run.dt = dt;
  p.magnetic.far_every = far_every;
  World w = make_world(p, dense_beads(p));
  const auto t0 = std::chrono::steady_clock::now();
  const Energies e0 = w.energies();
  EnergyRun r;
  r.ke0 = e0.translational;
  double bead_steps = 0, wall_steps = 0;
  for (int k = 1; k <= steps; ++k) {
    const StepStatus st = w.step();
    EXPECT_TRUE(st.ok()) << st.message;
    if (!st.ok()) break;
    bead_steps += w.stats().contacts;
    wall_steps += w.stats().wall_contacts;
    if (k % 100 == 0) r.worst = std::max(r.worst, std::abs(w.energies().total() - e0.total()) / r.ke0);
  }
  const Derived& d = w.derived();
  r.events = bead_steps * dt / d.contact_time_bead + wall_steps * dt / d.contact_time_wall;
  r.u_mag = std::abs(w.energies().magnetic);
  EXPECT_EQ(w.energies().rotational, 0.0);  // no friction, no field torque
  r.secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// Why the energy is not conserved exactly, and the bounds used.  Between contacts the
// force is smooth and the leapfrog keeps a shadow energy within O(dt^2) of E without drift.
// But a contact switches the spring on and off at delta = 0, between steps: each contact
// event (touch to separation) changes the energy by up to (omega_0 dt)^2 / 4 of its normal
// kinetic energy, with a sign set by the impact phase (Restitution tests: |e - 1| <=
// (omega_0 dt)^2 / 8 at e = 1).  These errors are independent, so E random-walks:
//   |dE| ~ sqrt(N_events) (omega_0 dt)^2 / 4 * KE0 / N,
// with omega_0 = sqrt(2 k_n / m), the bead-bead value (the larger one).  The paper-dt run
// must stay within 3 times that; a systematic error per contact (energy injected or lost at
// every touch, an inconsistent spring or dipole energy) grows like N_events instead and would
// be 100 times larger here.  At dt = 2.5 us the same run must conserve E to 2e-4 of KE0.
TEST(Energy, ConservativeMagnetisedSystemAtPaperStep) {
  const double dt = 1e-5;
  const EnergyRun r = run_conservative(dt, 100000);
  const Params p = conservative_params();
  const double w0dt = std::sqrt(2.0 * p.contact.k_n / p.bead.mass()) * dt;
  const double walk = std::sqrt(r.events) * w0dt * w0dt / 4.0 / 36.0;
  std::printf(
      "dt = %g: max |dE|/KE0 = %.3e over %.0f contact events; random-walk scale %.3e; |U_mag|/KE0 = %.2f; %.1f s\n", dt,
      r.worst, r.events, walk, r.u_mag / r.ke0, r.secs);
  EXPECT_GT(r.events, 5000);        // the run exercises contacts...
  EXPECT_GT(r.u_mag, 0.3 * r.ke0);  // ...and a field energy of the order of the kinetic one
  EXPECT_LT(r.worst, 3.0 * walk);
}

TEST(Energy, ConservativeMagnetisedSystemAtQuarterStep) {
  const double dt = 2.5e-6;
  const EnergyRun r = run_conservative(dt, 100000);
  std::printf("dt = %g: max |dE|/KE0 = %.3e over %.0f contact events; %.1f s\n", dt, r.worst, r.events, r.secs);
  EXPECT_GT(r.events, 1000);
  EXPECT_LT(r.worst, 2e-4);
}

// Multiple time stepping (r-RESPA, far part of the dipole sum every 10 steps as an impulse):
// each part of the split potential is a gradient, so the scheme stays symplectic and the
// energy must not drift either; the contact bound is the same random walk.  The far impulse
// adds an O((k dt)^2) error of its own, which at 0.1 ms blocks must stay within the same bound.
TEST(Energy, ConservativeSystemWithFarFieldEveryTenSteps) {
  const double dt = 1e-5;
  const EnergyRun r = run_conservative(dt, 100000, 10);
  const Params p = conservative_params();
  const double w0dt = std::sqrt(2.0 * p.contact.k_n / p.bead.mass()) * dt;
  const double walk = std::sqrt(r.events) * w0dt * w0dt / 4.0 / 36.0;
  std::printf("far_every = 10: max |dE|/KE0 = %.3e over %.0f contact events; random-walk scale %.3e; %.1f s\n", r.worst,
              r.events, walk, r.secs);
  EXPECT_GT(r.events, 5000);
  EXPECT_GT(r.u_mag, 0.3 * r.ke0);
  EXPECT_LT(r.worst, 3.0 * walk);
}

// Largest |E(t) - E(0)| [J] over 60 ms of three mutually repelling beads (no contacts, no walls
// touched, all pairs within r_c throughout), and U_mag(0), KE at the end.
struct DipoleRun {
  double worst = 0.0, u0 = 0.0, ke_end = 0.0;
};
DipoleRun three_beads(double dt) {
  Params p = conservative_params();
  p.run.dt = dt;
  p.cell.periodic = true;
  p.cell.lx = p.cell.ly = 60e-3;
  p.cell.h = 20e-3;
  p.magnetic.cutoff = 25e-3;
  const double z = 10e-3;
  World w = make_world(p, {Bead{30e-3, 30e-3, z}, Bead{31.5e-3, 30e-3, z}, Bead{30.5e-3, 31.3e-3, z + 0.3e-3}});
  DipoleRun r;
  const double E0 = w.energies().total();
  r.u0 = w.energies().magnetic;
  const int steps = static_cast<int>(std::lround(0.06 / dt));
  for (int k = 1; k <= steps; ++k) {
    EXPECT_TRUE(w.step().ok());
    EXPECT_EQ(w.stats().contacts + w.stats().wall_contacts, 0);
    if (k % static_cast<int>(std::lround(5e-4 / dt)) == 0)
      r.worst = std::max(r.worst, std::abs(w.energies().total() - E0));
  }
  const State& s = w.state();
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      EXPECT_LT(std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i], s.z[j] - s.z[i]), p.magnetic.cutoff);
  r.ke_end = w.energies().translational;
  return r;
}

TEST(Energy, DipolesAloneConserveEnergyToSecondOrder) {
  // Smooth forces: the leapfrog's energy error is O((dt / T)^2), T ~ 7 ms the time for the
  // initial force to move a bead by a: about (dt/T)^2 / 8 ~ 3e-7 of U_mag at the paper's
  // step, and four times smaller at half the step.
  const DipoleRun full = three_beads(1e-5), half = three_beads(5e-6);
  std::printf("dipoles only: |dE|/|U0| = %.3e (dt = 1e-5), %.3e (dt = 5e-6), ratio %.2f\n",
              full.worst / std::abs(full.u0), half.worst / std::abs(half.u0), full.worst / half.worst);
  EXPECT_GT(full.ke_end, 0.5 * std::abs(full.u0));  // most of U0 has turned into kinetic energy
  EXPECT_LT(full.worst, 3e-6 * std::abs(full.u0));
  EXPECT_GT(full.worst / half.worst, 3.0);
  EXPECT_LT(full.worst / half.worst, 5.0);
}

TEST(Energy, FreeFallConservesMechanicalEnergy) {
  // Gravity alone: m v^2 / 2 + m g z is conserved up to KDK's O(dt^2) on the kinetic part,
  // which for a constant force is exactly (m/2)(g dt/2)^2-bounded: here to 1e-12 relative.
  Params p = conservative_params();
  p.run.gravity = 9.81;
  p.field.points = {{0.0, 0.0}};
  p.cell.h = 0.1;
  World w = make_world(p, {Bead{4e-3, 4e-3, 0.09, 0.0, 0.0, 0.1}});
  const double E0 = w.energies().total();
  ASSERT_TRUE(w.advance(5000).ok());
  EXPECT_NEAR(w.energies().total(), E0, 1e-10 * std::abs(E0));
}

}  // namespace
}  // namespace magbeads::sim
