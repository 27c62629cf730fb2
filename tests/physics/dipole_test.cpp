// Induced-dipole force, Eq. 2, against closed forms, an independent vector evaluation,
// and LAMMPS's two-atom check (../shared/anchors/lammps/forcecheck.log and its README.md, the LAMMPS peer decks beside
// the repository).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "sim/physics/forces.hpp"
#include "sim/physics/reference.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

using test::Bead;
using test::isolated_params;
using test::make_world;
using test::mid_z;
using V3 = std::array<double, 3>;

constexpr double kA = 1.0e-3;  // bead diameter a [m]
constexpr double kB = 0.03;    // 300 G [T]
constexpr double kChi = 2.98;  // chi_m (Sec. II)

// Eq. 1 written out here: m = (pi a^3 / 6) (chi / mu0) B  [A m^2].
double moment(double b) { return constants::pi * kA * kA * kA / 6.0 * kChi / constants::mu0 * b; }
// K = 3 mu0 m^2 / (4 pi a^4) [N], the Eq. 2 prefactor at r = a.
double k_contact(double b) {
  const double m = moment(b);
  return 3.0 * constants::mu0 * m * m / (4.0 * constants::pi * kA * kA * kA * kA);
}

// Eq. 2 in its vector form, force on the bead at r_i + r from the bead at r_i:
// F = 3 mu0 m^2 / (4 pi |r|^4) [n + 2 (n.e_z) e_z - 5 (n.e_z)^2 n], in long double.
V3 eq2(const V3& r, double b) {
  const long double m = moment(b);
  const long double rr = std::sqrt((long double)r[0] * r[0] + (long double)r[1] * r[1] + (long double)r[2] * r[2]);
  const long double n[3] = {r[0] / rr, r[1] / rr, r[2] / rr};
  const long double c = n[2];  // n . e_z
  const long double pre = 3.0L * constants::mu0 * m * m / (4.0L * constants::pi * rr * rr * rr * rr);
  V3 f;
  for (int k = 0; k < 3; ++k)
    f[k] = static_cast<double>(pre * (n[k] + (k == 2 ? 2.0L * c : 0.0L) - 5.0L * c * c * n[k]));
  return f;
}

double norm(const V3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void expect_close(const V3& got, const V3& want, double rel, const char* what) {
  const double scale = norm(want);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], rel * scale) << what << " component " << k;
}

Params field_params(double b = kB) {
  Params p = isolated_params();
  p.field.points = {{0.0, b}};
  return p;
}

// Forces in State::f* after construction of a two-bead world with bead 2 at bead 1 + r.
std::array<V3, 2> world_forces(const Params& p, const V3& r) {
  const double x0 = 20e-3, y0 = 20e-3, z0 = 3e-3;
  const World w = make_world(p, {Bead{x0, y0, z0}, Bead{x0 + r[0], y0 + r[1], z0 + r[2]}});
  const State& s = w.state();
  return {V3{s.fx[0], s.fy[0], s.fz[0]}, V3{s.fx[1], s.fy[1], s.fz[1]}};
}

// The separation that the world really sees (x0 + a - x0 is not exactly a in binary).
V3 realised(const V3& r) {
  const double x0 = 20e-3, y0 = 20e-3, z0 = 3e-3;
  return {(x0 + r[0]) - x0, (y0 + r[1]) - y0, (z0 + r[2]) - z0};
}

TEST(Dipole, PrefactorMatchesEq1AndEq2) {
  // m = 3.725e-5 A m^2 and K = 4.1627e-4 N for a = 1 mm, chi = 2.98, B = 300 G (../shared/anchors/lammps/README.md).
  EXPECT_NEAR(moment(kB), 3.725e-5, 1e-8);
  EXPECT_NEAR(k_contact(kB), 4.162687e-4, 1e-9);
  const Params p = field_params();
  const Derived d = derive(p);
  EXPECT_NEAR(d.moment_per_tesla * kB, moment(kB), 1e-15 * moment(kB));
  const DipoleLaw law = DipoleLaw::make(kB, d.moment_per_tesla, p.magnetic.cutoff);
  EXPECT_NEAR(law.k / (kA * kA * kA * kA), k_contact(kB), 1e-14 * k_contact(kB));
  EXPECT_DOUBLE_EQ(law.rc2, p.magnetic.cutoff * p.magnetic.cutoff);
}

TEST(Dipole, LawSideBySideRepelsWithK) {
  const Params p = field_params();
  const DipoleLaw law = DipoleLaw::make(kB, derive(p).moment_per_tesla, p.magnetic.cutoff);
  double fx, fy, fz;
  law.force(kA, 0.0, 0.0, kA * kA, fx, fy, fz);
  EXPECT_NEAR(fx, k_contact(kB), 1e-13 * k_contact(kB));  // +x: repulsion
  EXPECT_EQ(fy, 0.0);
  EXPECT_EQ(fz, 0.0);
  law.force(0.0, kA, 0.0, kA * kA, fx, fy, fz);
  EXPECT_NEAR(fy, k_contact(kB), 1e-13 * k_contact(kB));
}

TEST(Dipole, LawStackedAttractsWithTwiceK) {
  const Params p = field_params();
  const DipoleLaw law = DipoleLaw::make(kB, derive(p).moment_per_tesla, p.magnetic.cutoff);
  double fx, fy, fz;
  law.force(0.0, 0.0, kA, kA * kA, fx, fy, fz);
  EXPECT_EQ(fx, 0.0);
  EXPECT_EQ(fy, 0.0);
  EXPECT_NEAR(fz, -2.0 * k_contact(kB), 1e-13 * k_contact(kB));  // -z on the upper bead: attraction
}

TEST(Dipole, LawMatchesVectorFormEverywhere) {
  // Random directions and distances up to the cutoff, against the long-double vector form.
  const Params p = field_params();
  const DipoleLaw law = DipoleLaw::make(kB, derive(p).moment_per_tesla, p.magnetic.cutoff);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), len(0.5 * kA, 9.9 * kA);
  for (int k = 0; k < 1000; ++k) {
    V3 r{u(gen), u(gen), u(gen)};
    const double l = norm(r);
    if (l < 1e-3 || l > 1.0) {
      --k;
      continue;
    }
    const double s = len(gen) / l;
    for (double& c : r) c *= s;
    V3 f;
    law.force(r[0], r[1], r[2], r[0] * r[0] + r[1] * r[1] + r[2] * r[2], f[0], f[1], f[2]);
    expect_close(f, eq2(r, kB), 1e-13, "random pair");
    // Swapping i and j negates every input, hence every output, to the last bit.
    V3 g;
    law.force(-r[0], -r[1], -r[2], r[0] * r[0] + r[1] * r[1] + r[2] * r[2], g[0], g[1], g[2]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(g[c], -f[c]);
  }
}

TEST(Dipole, LawIsMinusGradientOfItsEnergy) {
  // U = (K/3)(1 - 3 (n.e_z)^2)/r^3; central differences of U against the force.
  const Params p = field_params();
  const DipoleLaw law = DipoleLaw::make(kB, derive(p).moment_per_tesla, p.magnetic.cutoff);
  auto u = [&](const V3& r) { return law.energy(r[2], r[0] * r[0] + r[1] * r[1] + r[2] * r[2]); };
  for (const V3& r : {V3{1.1e-3, 0.2e-3, 0.3e-3}, V3{0.3e-3, -0.5e-3, 0.7e-3}, V3{2.5e-3, 1e-3, -0.6e-3}}) {
    V3 f;
    law.force(r[0], r[1], r[2], r[0] * r[0] + r[1] * r[1] + r[2] * r[2], f[0], f[1], f[2]);
    V3 g;
    const double h = 1e-9;
    for (int c = 0; c < 3; ++c) {
      V3 rp = r, rm = r;
      rp[c] += h;
      rm[c] -= h;
      g[c] = -(u(rp) - u(rm)) / (2.0 * h);
    }
    expect_close(f, g, 1e-6, "gradient");
  }
  // Closed form: side by side at r = a, U = mu0 m^2 / (4 pi a^3) = K a / 3.
  EXPECT_NEAR(law.energy(0.0, kA * kA), k_contact(kB) * kA / 3.0, 1e-13 * k_contact(kB) * kA);
}

TEST(Dipole, LawIsZeroBeyondCutoff) {
  const Params p = field_params();
  const double rc = p.magnetic.cutoff;
  const DipoleLaw law = DipoleLaw::make(kB, derive(p).moment_per_tesla, rc);
  double fx, fy, fz;
  const double out = rc * (1.0 + 1e-12), in = rc * (1.0 - 1e-9);
  law.force(out, 0.0, 0.0, out * out, fx, fy, fz);
  EXPECT_EQ(fx, 0.0);
  EXPECT_EQ(fz, 0.0);
  EXPECT_EQ(law.energy(0.0, out * out), 0.0);
  law.force(in, 0.0, 0.0, in * in, fx, fy, fz);
  EXPECT_GT(fx, 0.0);
  // The cutoff is on the 3-D distance: horizontal 9.9 mm plus 2 mm vertical is out.
  law.force(9.9e-3, 0.0, 2e-3, 9.9e-3 * 9.9e-3 + 4e-6, fx, fy, fz);
  EXPECT_EQ(fx, 0.0);
  EXPECT_EQ(fz, 0.0);
}

// LAMMPS 29 Sep 2021, in.forcecheck, force on atom 2 [N] (../shared/anchors/lammps/forcecheck.log).
// LAMMPS's rounded Coulomb constant (qqr2e = 8.9876e9) puts a constant +5.36 ppm on every
// number, so these are compared at 1e-5 relative, and the ratio to ours must be that constant.
struct LammpsCase {
  const char* name;
  V3 r;   // r_2 - r_1 [m]
  V3 f2;  // LAMMPS force on atom 2 [N]
};
const double kS = std::sqrt(0.5);
const LammpsCase kLammps[] = {
    {"side by side r=a", {1e-3, 0, 0}, {4.16270983023232e-4, 0, 0}},
    {"stacked r=a", {0, 0, 1e-3}, {0, 0, -8.32541966046465e-4}},
    {"side by side r=2a", {2e-3, 0, 0}, {2.6016936438952e-05, 0, 0}},
    {"45 deg r=a", {kS * 1e-3, 0, kS * 1e-3}, {-4.41522052360376e-4, 0, 1.47174017453459e-4}},
};
constexpr double kLammpsOffset = 5.364e-6;

TEST(Dipole, WorldMatchesLammpsForceCheck) {
  const Params p = field_params();
  for (const LammpsCase& c : kLammps) {
    const auto f = world_forces(p, c.r);
    expect_close(f[1], c.f2, 1e-5, c.name);
    const double ratio = norm(c.f2) / norm(f[1]);
    EXPECT_NEAR(ratio - 1.0, kLammpsOffset, 5e-9) << c.name;
    // The independent vector form at the separation the world actually sees.
    expect_close(f[1], eq2(realised(c.r), kB), 1e-13, c.name);
  }
}

TEST(Dipole, WorldClosedFormsAndNewtonThirdLaw) {
  const Params p = field_params();
  const double K = k_contact(kB);
  {
    const auto f = world_forces(p, {kA, 0, 0});
    EXPECT_NEAR(f[1][0], K, 1e-12 * K);
    EXPECT_NEAR(f[0][0], -K, 1e-12 * K);
    EXPECT_EQ(f[0][0] + f[1][0], 0.0);
    EXPECT_EQ(f[1][1], 0.0);
    EXPECT_EQ(f[1][2], 0.0);
  }
  {
    const auto f = world_forces(p, {0, 0, kA});
    EXPECT_NEAR(f[1][2], -2.0 * K, 1e-12 * K);
    EXPECT_NEAR(f[0][2], 2.0 * K, 1e-12 * K);
    EXPECT_EQ(f[0][2] + f[1][2], 0.0);
  }
  {
    const auto f = world_forces(p, {0, 2 * kA, 0});
    EXPECT_NEAR(f[1][1], K / 16.0, 1e-12 * K);  // r^-4
  }
  {
    // 45 degrees: F = K (-3/2 s, 0, 1/2 s), s = 1/sqrt 2.
    const auto f = world_forces(p, {kS * kA, 0, kS * kA});
    EXPECT_NEAR(f[1][0], -1.5 * kS * K, 1e-12 * K);
    EXPECT_NEAR(f[1][2], 0.5 * kS * K, 1e-12 * K);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(f[0][c] + f[1][c], 0.0);
  }
}

TEST(Dipole, WorldMagneticEnergyMatchesLammps) {
  // LAMMPS PotEng of case A (side by side, r = a) and case D (45 deg): 1.3875699e-07, -6.9378497e-08 J.
  const Params p = field_params();
  const double x0 = 20e-3, z0 = 3e-3;
  {
    const World w = make_world(p, {Bead{x0, x0, z0}, Bead{x0 + kA, x0, z0}});
    EXPECT_NEAR(w.energies().magnetic, 1.3875699e-07, 1e-5 * 1.3875699e-07);
    EXPECT_NEAR(w.energies().magnetic, k_contact(kB) * kA / 3.0, 1e-12 * k_contact(kB) * kA);
  }
  {
    const World w = make_world(p, {Bead{x0, x0, z0}, Bead{x0 + kS * kA, x0, z0 + kS * kA}});
    EXPECT_NEAR(w.energies().magnetic, -6.9378497e-08, 1e-5 * 6.9378497e-08);
  }
}

TEST(Dipole, WorldNoTorqueFromTheField) {
  // LAMMPS puts tau_y = K a / 2 on each atom at 45 degrees (README caveat 1); induced dipoles
  // along B feel no torque, so magbeads must leave every torque at zero without contacts.
  const Params p = field_params();
  const double x0 = 20e-3, z0 = 3e-3;
  World w = make_world(
      p, {Bead{x0, x0, z0}, Bead{x0 + kS * 1.2e-3, x0, z0 + kS * 1.2e-3}, Bead{x0 + 3e-3, x0 + 1e-3, z0 - 1e-3}});
  for (int step = 0; step < 50; ++step) {
    const State& s = w.state();
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(s.tx[i], 0.0);
      EXPECT_EQ(s.ty[i], 0.0);
      EXPECT_EQ(s.tz[i], 0.0);
      EXPECT_EQ(s.wx[i], 0.0);
      EXPECT_EQ(s.wy[i], 0.0);
      EXPECT_EQ(s.wz[i], 0.0);
    }
    ASSERT_TRUE(w.step().ok());
  }
  EXPECT_EQ(w.stats().contacts, 0);
}

TEST(Dipole, WorldCutoffIsOnTheThreeDimensionalDistance) {
  const Params p = field_params();
  const double rc = p.magnetic.cutoff;
  EXPECT_GT(world_forces(p, {rc * (1.0 - 1e-9), 0, 0})[1][0], 0.0);
  const auto out = world_forces(p, {rc * (1.0 + 1e-9), 0, 0});
  for (int c = 0; c < 3; ++c) EXPECT_EQ(out[1][c], 0.0);
  // Within the list (horizontal 9.9 mm < r_c) but |r| > r_c.
  const auto tilt = world_forces(p, {9.9e-3, 0, 2e-3});
  for (int c = 0; c < 3; ++c) EXPECT_EQ(tilt[1][c], 0.0);
  // Far beyond the list range.
  const auto far = world_forces(p, {20e-3, 0, 0});
  for (int c = 0; c < 3; ++c) EXPECT_EQ(far[1][c], 0.0);
}

TEST(Dipole, WorldUsesMinimumImageAcrossPeriodicSides) {
  // Beads 0.5 mm from opposite edges of a periodic 50 mm cell are 1 mm apart through the edge.
  const Params p = field_params();
  const double z0 = 3e-3;
  const World w = make_world(p, {Bead{0.5e-3, 10e-3, z0}, Bead{p.cell.lx - 0.5e-3, 10e-3, z0}});
  const State& s = w.state();
  const double K = k_contact(kB);
  const double r = s.x[0] + p.cell.lx - s.x[1];              // the image separation the world sees
  EXPECT_NEAR(s.fx[0], K * std::pow(kA / r, 4), 1e-12 * K);  // pushed +x, away from the image
  EXPECT_NEAR(s.fx[1], -K * std::pow(kA / r, 4), 1e-12 * K);
}

TEST(Dipole, WorldManyBeadsMatchBruteForceAndConserveMomentum) {
  // 60 beads in a small periodic cell, forces against an O(N^2) sum of the vector form
  // with an explicit minimum image; the total force vanishes (Newton's third law).
  Params p = field_params();
  p.cell.lx = 12e-3;
  p.cell.ly = 11e-3;
  p.magnetic.cutoff = 5e-3;  // < L/2, so the minimum image is the only image within r_c
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> ux(0, p.cell.lx), uy(0, p.cell.ly), uz(1e-3, 9e-3);
  std::vector<Bead> beads;
  while (beads.size() < 60) {
    const Bead b{ux(gen), uy(gen), uz(gen)};
    bool ok = true;
    for (const Bead& o : beads) {
      double dx = b.x - o.x, dy = b.y - o.y;
      dx -= p.cell.lx * std::round(dx / p.cell.lx);
      dy -= p.cell.ly * std::round(dy / p.cell.ly);
      ok &= dx * dx + dy * dy + (b.z - o.z) * (b.z - o.z) > 1.05 * kA * kA;
    }
    if (ok) beads.push_back(b);
  }
  const World w = make_world(p, beads);
  const State& s = w.state();
  double sx = 0, sy = 0, sz = 0, fmax = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    V3 want{0, 0, 0};
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j == i) continue;
      // Force on i from j: r = r_i - r_j, minimum image.
      V3 r{s.x[i] - s.x[j], s.y[i] - s.y[j], s.z[i] - s.z[j]};
      r[0] -= p.cell.lx * std::round(r[0] / p.cell.lx);
      r[1] -= p.cell.ly * std::round(r[1] / p.cell.ly);
      if (norm(r) >= p.magnetic.cutoff) continue;
      const V3 f = eq2(r, kB);
      for (int c = 0; c < 3; ++c) want[c] += f[c];
    }
    fmax = std::max(fmax, norm(want));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR((c == 0 ? s.fx : c == 1 ? s.fy : s.fz)[i], want[c], 1e-12 * k_contact(kB)) << i;
    sx += s.fx[i];
    sy += s.fy[i];
    sz += s.fz[i];
  }
  EXPECT_GT(fmax, 1e-6);
  EXPECT_LT(std::abs(sx), 1e-18);
  EXPECT_LT(std::abs(sy), 1e-18);
  EXPECT_LT(std::abs(sz), 1e-18);
}

TEST(Dipole, ListKernelMatchesBruteForce) {
  // add_dipole_forces over a full Verlet list (forces.hpp), called directly.
  for (const bool per : {true, false}) {
    Params p = field_params();
    p.cell.periodic = per;
    p.cell.lx = p.cell.ly = 15e-3;
    p.magnetic.cutoff = 6e-3;
    const Derived d = derive(p);
    std::mt19937_64 gen(13);
    std::uniform_real_distribution<double> ux(0, p.cell.lx), uz(1e-3, 9e-3);
    State s;
    s.resize(80);
    for (std::size_t i = 0; i < s.size(); ++i) {
      s.x[i] = ux(gen);
      s.y[i] = ux(gen);
      s.z[i] = uz(gen);
    }
    ForceContext ctx{&p, &d, Box{p.cell.lx, p.cell.ly, per}, 1};
    NeighbourList full;
    full.half = false;
    full.cutoff = p.magnetic.cutoff + 0.3e-3;
    build_list(s, ctx.box, full, 1);
    const DipoleLaw law = DipoleLaw::make(kB, d.moment_per_tesla, p.magnetic.cutoff);
    reference::add_dipole_forces(ctx, law, full, s);
    double u = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      V3 want{0, 0, 0};
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (j == i) continue;
        V3 r{s.x[i] - s.x[j], s.y[i] - s.y[j], s.z[i] - s.z[j]};
        if (per) {
          r[0] -= p.cell.lx * std::round(r[0] / p.cell.lx);
          r[1] -= p.cell.ly * std::round(r[1] / p.cell.ly);
        }
        if (norm(r) >= p.magnetic.cutoff) continue;
        const V3 f = eq2(r, kB);
        for (int c = 0; c < 3; ++c) want[c] += f[c];
        if (j > i) u += law.energy(r[2], r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
      }
      EXPECT_NEAR(s.fx[i], want[0], 1e-12 * k_contact(kB)) << i;
      EXPECT_NEAR(s.fy[i], want[1], 1e-12 * k_contact(kB)) << i;
      EXPECT_NEAR(s.fz[i], want[2], 1e-12 * k_contact(kB)) << i;
    }
    EXPECT_NEAR(reference::dipole_energy(ctx, law, full, s), u, 1e-12 * std::abs(u) + 1e-22);
  }
}

TEST(Dipole, NoDipoleKernelWhenFieldIsZeroThroughout) {
  Params p = isolated_params();  // B = 0 throughout
  const double z0 = 3e-3;
  World w = make_world(p, {Bead{20e-3, 20e-3, z0, 0.01}, Bead{21.5e-3, 20e-3, z0}});
  EXPECT_FALSE(w.derived().magnetic_on);
  ASSERT_TRUE(w.advance(200).ok());
  EXPECT_EQ(w.dipole_calls(), 0);
  EXPECT_EQ(w.magnetic_clusters().jslot.size(), 0u);
  EXPECT_EQ(w.energies().magnetic, 0.0);
  EXPECT_EQ(w.state().fy[0], 0.0);

  p.field.points = {{0.0, kB}};
  World wf = make_world(p, {Bead{20e-3, 20e-3, z0}, Bead{21.5e-3, 20e-3, z0}});
  ASSERT_TRUE(wf.advance(200).ok());
  EXPECT_EQ(wf.dipole_calls(), 201);  // construction plus one per step
  EXPECT_GT(wf.magnetic_clusters().jslot.size(), 0u);

  // A ramp from zero: no call while B(t) = 0 (t = 0 only), then one per step.
  p.field.points = {{0.0, 0.0}, {1.0, kB}};
  World wr = make_world(p, {Bead{20e-3, 20e-3, z0}, Bead{21.5e-3, 20e-3, z0}});
  EXPECT_EQ(wr.dipole_calls(), 0);
  ASSERT_TRUE(wr.advance(10).ok());
  EXPECT_EQ(wr.dipole_calls(), 10);
  // The force follows B(t)^2: at t = 10 dt, B = 3e-6 T.
  const double b = p.field.at(wr.state().t);
  const double r = wr.state().x[1] - wr.state().x[0];
  EXPECT_NEAR(wr.state().fx[1], k_contact(b) * std::pow(kA / r, 4), 1e-10 * k_contact(b));
}

}  // namespace
}  // namespace magbeads::sim
