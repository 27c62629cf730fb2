// The mean-field tail of the dipole sum beyond r_c (sim/physics/tail.hpp): its integrals against
// closed forms and a brute-force quadrature, the table against the integrals, the force
// against the uncut pair sum it stands in for, and the energy against the force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/tail.hpp"
#include "sim/physics/world.hpp"

namespace magbeads::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A point at distance d from the wall x = 0 of a cell so large that its other walls are
// 1e4 r_c away: the half-plane's closed forms (outside the cell: x < -d, beyond r_c).
//   d >= r_c: A_x = -2 / (3 d^2), M = 2 pi / (3 r_c^3) - 4 / (9 d^3), Phi = 2 pi / r_c - 2 / d
//   d <  r_c: A_x = -[sin p / r_c^2 + (2/3 - sin p + sin^3 p / 3) / d^2], p = acos(d / r_c)
TEST(TailIntegrals, HalfPlaneClosedForms) {
  const double rc = 6e-3, big = 1e4 * rc;
  for (double d : {0.1e-3, 1e-3, 3e-3, 5.9e-3, 6e-3, 9e-3, 30e-3}) {
    const TailIntegrals t = tail_integrals(big, big, rc, d, 0.5 * big);
    double ax, m, phi;
    if (d >= rc) {
      ax = -2.0 / (3.0 * d * d);
      m = 2.0 * kPi / (3.0 * rc * rc * rc) - 4.0 / (9.0 * d * d * d);
      phi = 2.0 * kPi / rc - 2.0 / d;
    } else {
      const double sp = std::sin(std::acos(d / rc));
      ax = -(sp / (rc * rc) + (2.0 / 3.0 - sp + sp * sp * sp / 3.0) / (d * d));
      // M and Phi: the same split of directions (near the normal rho_0 = r_c, beyond it d / cos).
      m = 2.0 * kPi / (3.0 * rc * rc * rc) - (2.0 * std::acos(d / rc) / (3.0 * rc * rc * rc) +
                                              2.0 * (2.0 / 3.0 - sp + sp * sp * sp / 3.0) / (3.0 * d * d * d));
      phi = 2.0 * kPi / rc - (2.0 * std::acos(d / rc) / rc + 2.0 * (1.0 - sp) / d);
    }
    // (+ the other walls' 1/L^2)
    EXPECT_NEAR(t.ax, ax, 1e-7 * std::abs(ax) + 10.0 / (big * big)) << "d = " << d;
    EXPECT_NEAR(t.ay, 0.0, 1e-9 * std::abs(ax)) << "d = " << d;
    EXPECT_NEAR(t.m, m, 1e-7 * m) << "d = " << d;
    // Phi ~ 1/rho decays slowly: the other three walls, 0.5e4 r_c and more away, add ~2/distance each.
    EXPECT_NEAR(t.phi, phi, 1e-7 * phi + 10.0 / big) << "d = " << d;
  }
}

// Far from every wall of a square cell, by symmetry: A = 0 at the centre.
TEST(TailIntegrals, CentreOfASquareFeelsNoLateralTail) {
  const TailIntegrals t = tail_integrals(60e-3, 60e-3, 6e-3, 30e-3, 30e-3);
  EXPECT_NEAR(t.ax, 0.0, 1e-12 / (6e-3 * 6e-3));
  EXPECT_NEAR(t.ay, 0.0, 1e-12 / (6e-3 * 6e-3));
  EXPECT_GT(t.m, 0.0);
}

// Near a corner (where two walls and their shared quadrant matter) against a brute-force
// sum over a fine grid of the cell outside the disk.
TEST(TailIntegrals, CornerAgainstBruteForceQuadrature) {
  const double lx = 30e-3, ly = 20e-3, rc = 6e-3, h = 10e-6;
  for (const auto& [x, y] : {std::pair{2e-3, 3e-3}, std::pair{0.5e-3, 0.5e-3}, std::pair{25e-3, 8e-3}}) {
    double ax = 0, ay = 0, m = 0, phi = 0;
    for (double X = 0.5 * h; X < lx; X += h)
      for (double Y = 0.5 * h; Y < ly; Y += h) {
        const double dx = X - x, dy = Y - y, r2 = dx * dx + dy * dy;
        if (r2 < rc * rc) continue;
        const double r = std::sqrt(r2);
        // A = -(integral over the cell beyond r_c of rho / rho^5): the cell's own side.
        ax -= dx / (r2 * r2 * r) * h * h;
        ay -= dy / (r2 * r2 * r) * h * h;
        m += 1.0 / (r2 * r2 * r) * h * h;
        phi += 1.0 / (r2 * r) * h * h;
      }
    const TailIntegrals t = tail_integrals(lx, ly, rc, x, y);
    const double scale = 1.0 / (rc * rc);
    EXPECT_NEAR(t.ax, ax, 2e-3 * scale) << x << ", " << y;
    EXPECT_NEAR(t.ay, ay, 2e-3 * scale) << x << ", " << y;
    EXPECT_NEAR(t.m, m, 2e-3 * m) << x << ", " << y;
    EXPECT_NEAR(t.phi, phi, 2e-3 * phi) << x << ", " << y;
  }
}

// The table read bilinearly against the integrals at random points of the main case's cell.
TEST(DipoleTail, TableMatchesTheIntegrals) {
  const Box box{60e-3, 60e-3, false};
  const double rc = 6e-3;
  const DipoleTail t = DipoleTail::make(box, rc, 2291);
  EXPECT_DOUBLE_EQ(t.density, 2291 / (60e-3 * 60e-3));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 60e-3);
  // 1%: the integrals have kinks along the lines r_c from a wall, where bilinear reading is
  // first order (0.4% at worst here); the tail is at most ~1e-2 of the force, so its table
  // adds ~1e-4 to a force error of ~3e-3.
  const double scale = 1.0 / (rc * rc);
  for (int k = 0; k < 200; ++k) {
    const double x = u(rng), y = u(rng);
    const TailIntegrals want = tail_integrals(box.lx, box.ly, rc, x, y), got = t.at(x, y);
    EXPECT_NEAR(got.ax, want.ax, 1e-2 * std::max(std::abs(want.ax), scale)) << x << ", " << y;
    EXPECT_NEAR(got.ay, want.ay, 1e-2 * std::max(std::abs(want.ay), scale)) << x << ", " << y;
    EXPECT_NEAR(got.m, want.m, 1e-2 * want.m) << x << ", " << y;
    EXPECT_NEAR(got.phi, want.phi, 1e-2 * want.phi) << x << ", " << y;
  }
}

TEST(DipoleTail, PeriodicSidesHaveOnlyTheVerticalTail) {
  const DipoleTail t = DipoleTail::make(Box{40e-3, 40e-3, true}, 5e-3, 1000);
  const TailIntegrals v = t.at(1e-3, 39e-3);
  EXPECT_EQ(v.ax, 0.0);
  EXPECT_EQ(v.ay, 0.0);
  EXPECT_DOUBLE_EQ(v.m, 2.0 * kPi / (3.0 * 125e-9));
  EXPECT_DOUBLE_EQ(v.phi, 2.0 * kPi / 5e-3);
}

// What the tail is for: on the main case's state (2,291 beads in 60 mm x 60 mm), the cut
// sum plus the tail is much closer to the uncut sum than the cut sum alone.
TEST(DipoleTail, BringsTheCutSumCloserToTheUncutSum) {
  LoadOptions opt;
  const Params p = load_scene_text("field: {b: 300 G}\nrun: {threads: 1}\nmagnetic: {cutoff: 6 mm}\n", "tail", {}, opt);
  const Derived d = derive(p);
  const State s = make_initial_state(p);
  const Box box{p.cell.lx, p.cell.ly, false};
  const int n = static_cast<int>(s.size());
  const DipoleLaw uncut = DipoleLaw::make(0.03, d.moment_per_tesla, INFINITY);
  const DipoleLaw cut = DipoleLaw::make(0.03, d.moment_per_tesla, p.magnetic.cutoff);
  std::vector<double> ref(3 * n, 0.0), cx(n, 0.0), cy(n, 0.0), cz(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i], dz = s.z[j] - s.z[i];
      const double r2 = dx * dx + dy * dy + dz * dz;
      double gx, gy, gz;
      uncut.force(dx, dy, dz, r2, gx, gy, gz);
      ref[3 * i] -= gx;
      ref[3 * i + 1] -= gy;
      ref[3 * i + 2] -= gz;
      if (r2 >= cut.rc2) continue;
      cut.force(dx, dy, dz, r2, gx, gy, gz);
      cx[i] -= gx;
      cy[i] -= gy;
      cz[i] -= gz;
    }
  auto rel = [&](const std::vector<double>& fx, const std::vector<double>& fy, const std::vector<double>& fz) {
    double e2 = 0, r2 = 0;
    for (int i = 0; i < n; ++i) {
      const double ex = fx[i] - ref[3 * i], ey = fy[i] - ref[3 * i + 1], ez = fz[i] - ref[3 * i + 2];
      e2 += ex * ex + ey * ey + ez * ez;
      r2 += ref[3 * i] * ref[3 * i] + ref[3 * i + 1] * ref[3 * i + 1] + ref[3 * i + 2] * ref[3 * i + 2];
    }
    return std::sqrt(e2 / r2);
  };
  const double before = rel(cx, cy, cz);
  const DipoleTail tail = DipoleTail::make(box, p.magnetic.cutoff, s.size());
  ForceContext ctx{&p, &d, box, 1};
  add_dipole_tail(ctx, cut, tail, s, cx.data(), cy.data(), cz.data());
  const double after = rel(cx, cy, cz);
  EXPECT_LT(after, before / 3.0) << "cut " << before << ", cut + tail " << after;
}

// The vertical tail force is the z-derivative of the tail energy (periodic sides, where M is
// uniform and the relation is exact).
TEST(DipoleTail, VerticalForceIsMinusTheEnergyGradient) {
  const Box box{40e-3, 40e-3, true};
  State s;
  s.resize(50);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 40e-3), uz(0.5e-3, 1.3e-3);
  for (int i = 0; i < 50; ++i) {
    s.x[i] = u(rng);
    s.y[i] = u(rng);
    s.z[i] = uz(rng);
  }
  const DipoleTail tail = DipoleTail::make(box, 5e-3, s.size());
  const DipoleLaw law = DipoleLaw::make(0.03, 1e-3, 5e-3);
  Params p;
  const Derived d = derive(p);
  ForceContext ctx{&p, &d, box, 1};
  std::vector<double> fx(50, 0.0), fy(50, 0.0), fz(50, 0.0);
  add_dipole_tail(ctx, law, tail, s, fx.data(), fy.data(), fz.data());
  for (int i : {0, 7, 31}) {
    const double h = 1e-7, z0 = s.z[i];
    s.z[i] = z0 + h;
    const double up = dipole_tail_energy(law, tail, s);
    s.z[i] = z0 - h;
    const double down = dipole_tail_energy(law, tail, s);
    s.z[i] = z0;
    EXPECT_NEAR(fz[i], -(up - down) / (2 * h), 1e-6 * std::abs(fz[i]) + 1e-20) << "bead " << i;
  }
}

// magnetic.tail: none is the paper's truncation: the run's forces differ from the default's
// by the tail, and with none they are those of the pair sum alone.
TEST(DipoleTail, SceneKeyTurnsItOff) {
  LoadOptions opt;
  const Params on = load_scene_text("field: {b: 300 G}\nrun: {threads: 1}\nmagnetic: {far_every: 1}\n", "t", {}, opt);
  const Params off =
      load_scene_text("field: {b: 300 G}\nrun: {threads: 1}\nmagnetic: {far_every: 1, tail: none}\n", "t", {}, opt);
  EXPECT_EQ(on.magnetic.tail, MagneticParams::Tail::mean_field);
  EXPECT_EQ(off.magnetic.tail, MagneticParams::Tail::none);
  const State s0 = make_initial_state(on);
  const World a(on, s0), b(off, s0);
  double most = 0.0;
  const Box box{on.cell.lx, on.cell.ly, false};
  const DipoleTail tail = DipoleTail::make(box, on.magnetic.cutoff, s0.size());
  for (std::size_t i = 0; i < s0.size(); ++i) {
    const TailIntegrals v = tail.at(s0.x[i], s0.y[i]);
    const double want = DipoleLaw::make(0.03, derive(on).moment_per_tesla, 0.0).k * tail.density * v.ax;
    EXPECT_NEAR(a.state().fx[i] - b.state().fx[i], want, 1e-9 * std::abs(want) + 1e-18) << i;
    most = std::max(most, std::abs(a.state().fx[i] - b.state().fx[i]));
  }
  EXPECT_GT(most, 0.0);
}

}  // namespace
}  // namespace magbeads::sim
