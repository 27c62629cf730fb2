// The readings of Sec. II that the paper leaves open (ContactParams): which rate the
// sandpaper's dashpot damps, the effective mass of the wall contacts' gamma_n, how the tilt of
// Eq. 6 is drawn, gamma_n as a number, and a frictionless lid; each against its closed form,
// and each default against the plain model.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sim/io/scene.hpp"
#include "sim/physics/forces.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

using test::Bead;
using test::isolated_params;
using test::make_state;

// A bead overlapping the sandpaper by delta, already in contact with the tilted normal n
// (kept: the wall pass draws a normal only for a new contact), moving at v, in a cell at rest
// with no friction: the force of the floor's contact plus gravity (none here).
struct FloorCase {
  Params p;
  double delta = 4e-6;
  double n[3];
  double v[3] = {0.03, -0.02, -0.1};
};

FloorCase floor_case(ContactParams::FloorDamping damping) {
  FloorCase c;
  c.p = isolated_params();
  c.p.contact.mu = 0.0;
  c.p.contact.floor_damping = damping;
  const double th = 0.3, ph = 0.7;  // a large tilt, so that the readings differ clearly
  c.n[0] = std::sin(th) * std::cos(ph);
  c.n[1] = std::sin(th) * std::sin(ph);
  c.n[2] = std::cos(th);
  return c;
}

std::array<double, 3> floor_force(const FloorCase& c) {
  const double R = c.p.bead.radius();
  State s = make_state(c.p, {Bead{20e-3, 20e-3, c.p.cell.sandpaper_thickness + R - c.delta, c.v[0], c.v[1], c.v[2]}});
  s.floor_contact[0] = 1;
  s.floor_nx[0] = c.n[0];
  s.floor_ny[0] = c.n[1];
  s.floor_nz[0] = c.n[2];
  const World w(c.p, s);
  EXPECT_TRUE(w.state().floor_contact[0]);
  EXPECT_EQ(w.state().floor_nz[0], c.n[2]);  // the normal was kept
  return {w.state().fx[0], w.state().fy[0], w.state().fz[0]};
}

TEST(Readings, FloorDashpotNormalDampsTheApproachAlongTheTiltedNormal) {
  const FloorCase c = floor_case(ContactParams::FloorDamping::normal);
  const double g = derive(c.p).gamma_floor;
  const double vn = c.v[0] * c.n[0] + c.v[1] * c.n[1] + c.v[2] * c.n[2];
  const double fn = c.p.contact.k_n * c.delta - g * vn;
  const auto f = floor_force(c);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], fn * c.n[k], 1e-15) << k;
}

TEST(Readings, FloorDashpotVerticalDampsTheMeasuredOverlapRate) {
  // delta is measured from the flat plane, so d(delta)/dt = v_z; the force stays along n.
  const FloorCase c = floor_case(ContactParams::FloorDamping::vertical);
  const double g = derive(c.p).gamma_floor;
  const double fn = c.p.contact.k_n * c.delta - g * c.v[2];
  const auto f = floor_force(c);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], fn * c.n[k], 1e-15) << k;
  // And it differs from the normal reading by more than rounding.
  const auto f0 = floor_force(floor_case(ContactParams::FloorDamping::normal));
  EXPECT_GT(std::abs(f[2] - f0[2]), 1e-6);
}

TEST(Readings, FloorDashpotRelativeDampsTheWholeRelativeVelocity) {
  // F = k delta n - gamma v: the spring along n, the dashpot against all of v.
  const FloorCase c = floor_case(ContactParams::FloorDamping::relative);
  const double g = derive(c.p).gamma_floor;
  const auto f = floor_force(c);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], c.p.contact.k_n * c.delta * c.n[k] - g * c.v[k], 1e-15) << k;
}

TEST(Readings, FloorDashpotReadingsAgreeOnAFlatFloorHeadOn) {
  // n = e_z and v vertical: every reading is Eq. 4 itself, to the bit.
  std::vector<std::array<double, 3>> fs;
  for (auto d : {ContactParams::FloorDamping::normal, ContactParams::FloorDamping::vertical,
                 ContactParams::FloorDamping::relative}) {
    FloorCase c = floor_case(d);
    c.n[0] = c.n[1] = 0.0;
    c.n[2] = 1.0;
    c.v[0] = c.v[1] = 0.0;
    fs.push_back(floor_force(c));
  }
  EXPECT_EQ(fs[0], fs[1]);
  EXPECT_EQ(fs[0], fs[2]);
}

// A bead dropped head-on onto the flat sandpaper: the ratio of the rebound to the impact speed.
double floor_restitution(const Params& base) {
  Params p = base;
  p.contact.floor_tilt_max = 0.0;
  const double R = p.bead.radius(), v0 = 0.2;
  World w(p, make_state(p, {Bead{20e-3, 20e-3, p.cell.sandpaper_thickness + R + 1e-6, 0.0, 0.0, -v0}}));
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    EXPECT_TRUE(w.step().ok());
    if (w.state().floor_contact[0]) touched = true;
    if (touched && !w.state().floor_contact[0]) return w.state().vz[0] / v0;
  }
  return NAN;
}

TEST(Readings, WallMassPairGivesTheSandpaperAHigherRestitution) {
  // gamma_n from e_s with m/2, acting on a bead of mass m against the wall: zeta' = zeta / sqrt(2)
  // and e' = exp(-pi zeta' / sqrt(1 - zeta'^2)) (0.778 for e_s = 0.7).
  Params p = isolated_params();
  p.contact.e_floor = 0.7;  // the paper's printed e_s
  const double e_bead_mass = floor_restitution(p);
  EXPECT_NEAR(e_bead_mass, 0.7, 0.002);
  p.contact.wall_mass = ContactParams::WallMass::pair;
  const double ls = std::log(0.7), zeta = -ls / std::sqrt(constants::pi * constants::pi + ls * ls);
  const double z2 = zeta / std::sqrt(2.0);
  const double want = std::exp(-constants::pi * z2 / std::sqrt(1.0 - z2 * z2));
  EXPECT_NEAR(want, 0.778, 0.001);
  EXPECT_NEAR(floor_restitution(p), want, 0.002);
  Params p0;
  p0.contact.e_floor = 0.7;
  const Derived d = derive(p), d0 = derive(p0);
  EXPECT_NEAR(d.gamma_floor / d0.gamma_floor, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(d.gamma_lid / d0.gamma_lid, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(d.gamma_bead, d0.gamma_bead);
}

TEST(Readings, GammaNAsANumberReplacesAllButTheSandpaper) {
  Params p;
  p.contact.gamma_n = 4.19e-6;
  const Derived d = derive(p), d0 = derive(Params{});
  EXPECT_EQ(d.gamma_bead, 4.19e-6);
  EXPECT_EQ(d.gamma_lid, 4.19e-6);
  EXPECT_EQ(d.gamma_side, 4.19e-6);
  EXPECT_EQ(d.gamma_floor, d0.gamma_floor);
  // The literal value leaves the bead-bead contact nearly elastic (2 zeta sqrt(k m/2) = gamma).
  const double zeta = 4.19e-6 / (2.0 * std::sqrt(p.contact.k_n * 0.5 * d.mass));
  EXPECT_GT(std::exp(-constants::pi * zeta / std::sqrt(1.0 - zeta * zeta)), 0.999);
}

TEST(Readings, FrictionlessLidTakesNoTangentialForce) {
  // A bead pressed against the lid and sliding: mu |F_n| opposes the slip, or nothing.
  Params p = isolated_params();
  const double R = p.bead.radius(), delta = 4e-6;
  auto fx = [&](bool friction) {
    Params q = p;
    q.contact.lid_friction = friction;
    const World w(q, make_state(q, {Bead{20e-3, 20e-3, q.cell.h - R + delta, 0.05, 0.0, 0.0}}));
    return w.state().fx[0];
  };
  EXPECT_NEAR(fx(true), -p.contact.mu * p.contact.k_n * delta, 1e-12);
  EXPECT_EQ(fx(false), 0.0);
}

TEST(Readings, TiltByAngleIsUniformInTheAngle) {
  Rng rng(7);
  const double alpha = 0.08;
  const int n = 100000;
  std::vector<double> u;
  double mean = 0.0;
  for (int k = 0; k < n; ++k) {
    double nx, ny, nz;
    sample_tilt_angle(rng, alpha, nx, ny, nz);
    ASSERT_NEAR(nx * nx + ny * ny + nz * nz, 1.0, 1e-15);
    const double th = std::atan2(std::hypot(nx, ny), nz);
    ASSERT_LE(th, alpha * (1 + 1e-12));
    u.push_back(th / alpha);
    mean += th;
  }
  std::sort(u.begin(), u.end());
  double dmax = 0.0;
  for (int i = 0; i < n; ++i) dmax = std::max({dmax, (i + 1.0) / n - u[i], u[i] - i / double(n)});
  EXPECT_LT(std::sqrt(double(n)) * dmax, 1.949);  // KS at 0.1%
  EXPECT_NEAR(mean / n / alpha, 0.5, 0.005);      // the cap's would be 2/3
}

TEST(Readings, SceneKeysNameEachReading) {
  const Params p = load_scene_text(
      "contact: {floor_damping: relative, wall_mass: pair, floor_tilt: angle, gamma_n: 4.19e-6 kg/s, "
      "lid_friction: false}\n",
      "readings.yaml");
  EXPECT_EQ(p.contact.floor_damping, ContactParams::FloorDamping::relative);
  EXPECT_EQ(p.contact.wall_mass, ContactParams::WallMass::pair);
  EXPECT_EQ(p.contact.floor_tilt, ContactParams::FloorTilt::angle);
  EXPECT_EQ(p.contact.gamma_n, 4.19e-6);
  EXPECT_FALSE(p.contact.lid_friction);
  // The resolved scene carries them and reads back to the same model.
  EXPECT_TRUE(same_params(load_scene_text(resolved_yaml(p), "resolved.yaml"), p));
  EXPECT_THROW(load_scene_text("contact: {floor_damping: sideways}\n", "bad.yaml"), SceneError);
}

}  // namespace
}  // namespace magbeads::sim
