// Structural analysis (Sec. III-V of the paper) on configurations with known answers: a
// hexagonal lattice (g peaks at 1, sqrt 3, 2 spacings, six first neighbours, N_c = 1), ideal
// zigzag chains between floor and lid (Eq. 9 exact), isolated beads, hand-built triangles and
// wedges (theta, opening, domains exact), ideal gases (g = 1 in closed and periodic cells)
// and the idealized state of Sec. V (Eq. 10-11: 672 beads, 32.6 mm x 32.3 mm).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "sim/analysis/analysis.hpp"
#include "sim/analysis/reference.hpp"
#include "sim/init/init.hpp"
#include "sim/model/state.hpp"

namespace magbeads::sim {
namespace {

constexpr double a = 1.0e-3;
constexpr double xi = 85e-6;
const double pi = std::acos(-1.0);
const double sqrt3 = std::sqrt(3.0);

Snapshot empty_cell(double lx, double ly, double h, bool periodic) {
  Snapshot s;
  s.lx = lx, s.ly = ly, s.h = h, s.diameter = a, s.periodic = periodic;
  return s;
}

// Periodic hexagonal lattice of spacing d: nx columns, 2 ny rows (Ly = ny sqrt(3) d), mid-gap.
Snapshot hex_lattice(int nx, int ny, double d) {
  Snapshot s = empty_cell(nx * d, ny * sqrt3 * d, 1.2e-3, true);
  for (int j = 0; j < 2 * ny; ++j)
    for (int i = 0; i < nx; ++i) s.pos.push_back({(i + 0.5 * (j % 2)) * d, j * sqrt3 / 2 * d, 0.6e-3});
  return s;
}

TEST(Analysis, HexagonalLatticePeaksAndSingletons) {
  const double d = 1.5 * a;  // > a (1 + tol): no contacts
  const Snapshot s = hex_lattice(20, 12, d);
  const auto nb = first_neighbours(s);
  EXPECT_TRUE(nb.pairs.empty());
  const auto c = chains(s, nb);
  EXPECT_EQ(c.count(), static_cast<int>(s.size()));
  EXPECT_DOUBLE_EQ(c.mean, 1.0);
  EXPECT_DOUBLE_EQ(c.std_dev, 0.0);
  EXPECT_DOUBLE_EQ(c.bead_mean, 1.0);

  PairCorrelationOptions opt;
  opt.bin_width = 0.02e-3;
  opt.rho_max = 3.5e-3;
  const auto g = pair_correlation(s, opt);
  const double w = opt.bin_width;
  EXPECT_NEAR(peak_position(g, 0.5 * d, 1.3 * d), d, w);
  EXPECT_NEAR(peak_position(g, 1.5 * d, 1.9 * d), sqrt3 * d, w);
  EXPECT_NEAR(peak_position(g, 1.9 * d, 2.2 * d), 2.0 * d, w);
  // Nothing below the first shell; six beads in it: rho0 * sum g 2 pi rho w = 6.
  const double rho0 = (s.size() - 1.0) / (s.lx * s.ly);
  double shell = 0.0;
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    if (g.rho[k] < 0.95 * d) {
      EXPECT_EQ(g.g[k], 0.0) << g.rho[k];
    }
    if (g.rho[k] < 1.3 * d)
      shell += rho0 * g.g[k] * pi * ((g.rho[k] + w / 2) * (g.rho[k] + w / 2) - (g.rho[k] - w / 2) * (g.rho[k] - w / 2));
  }
  EXPECT_NEAR(shell, 6.0, 1e-9);
}

TEST(Analysis, LatticeInContactIsOneChain) {
  // Spacing a: every lattice neighbour touches, one chain; spacing 1.019 a: still within tol.
  for (double d : {a, 1.019 * a}) {
    const Snapshot s = hex_lattice(6, 3, d);
    const auto nb = first_neighbours(s);
    EXPECT_EQ(nb.pairs.size(), 3 * s.size());
    const auto c = chains(s, nb);
    EXPECT_EQ(c.count(), 1);
    EXPECT_DOUBLE_EQ(c.mean, static_cast<double>(s.size()));
  }
  EXPECT_TRUE(first_neighbours(hex_lattice(6, 3, 1.021 * a)).pairs.empty());
}

TEST(Analysis, ZigzagChainsFollowEq9) {
  const double h = 1.6e-3;
  const double dz = eq9_dz_over_a(h / a, xi / a) * a, drho = eq9_drho_over_a(h / a, xi / a) * a;
  EXPECT_NEAR(dz, 0.515e-3, 1e-15);
  EXPECT_NEAR(drho, std::sqrt(1.0 - 0.515 * 0.515) * a, 1e-15);
  Snapshot s = empty_cell(30e-3, 30e-3, h, false);
  const double zlo = xi + a / 2, zhi = h - a / 2;
  ASSERT_NEAR(zhi - zlo, dz, 1e-15);
  // Two zigzag chains of 5 along x and along a 30 deg line, and three isolated beads.
  for (int i = 0; i < 5; ++i) s.pos.push_back({3e-3 + i * drho, 5e-3, i % 2 ? zhi : zlo});
  const double c30 = std::cos(pi / 6), s30 = std::sin(pi / 6);
  for (int i = 0; i < 5; ++i) s.pos.push_back({5e-3 + i * drho * c30, 15e-3 + i * drho * s30, i % 2 ? zlo : zhi});
  s.pos.push_back({20e-3, 20e-3, zlo});
  s.pos.push_back({25e-3, 25e-3, zhi});
  s.pos.push_back({25e-3, 5e-3, zlo});
  Snapshot st = s;
  const auto r = annotate(st);
  EXPECT_EQ(r.neighbours.pairs.size(), 8u);
  EXPECT_EQ(r.distances.pairs, 8u);
  EXPECT_NEAR(r.distances.dz, dz, 1e-12);
  EXPECT_NEAR(r.distances.drho, drho, 1e-12);
  EXPECT_NEAR(r.distances.dz_std, 0.0, 1e-9);
  EXPECT_NEAR(r.distances.drho_std, 0.0, 1e-9);
  // Chains {5, 5, 1, 1, 1}: N_c = 13/5, spread sqrt(mean of squares - mean^2), weight mean 53/13.
  EXPECT_EQ(r.chain.count(), 5);
  EXPECT_DOUBLE_EQ(r.chain.mean, 13.0 / 5.0);
  EXPECT_NEAR(r.chain.std_dev, std::sqrt(53.0 / 5.0 - (13.0 / 5.0) * (13.0 / 5.0)), 1e-12);
  EXPECT_DOUBLE_EQ(r.chain.bead_mean, 53.0 / 13.0);
  // No triangles (the bottom-top-bottom pieces are open), fields written.
  EXPECT_TRUE(r.triangles.empty());
  ASSERT_EQ(st.fields.at("chain").size(), s.size());
  EXPECT_EQ(st.fields.at("chain")[4], 0.0);
  EXPECT_EQ(st.fields.at("chain")[5], 1.0);
  EXPECT_EQ(st.fields.at("chain")[12], 4.0);
  for (double v : st.fields.at("domain")) EXPECT_EQ(v, -1.0);
  // Three-bead zigzag pieces pass as (open) upright triangles only when asked.
  Snapshot three = empty_cell(30e-3, 30e-3, 1.8e-3, false);
  const double dz3 = eq9_dz_over_a(1.8, xi / a) * a, dr3 = eq9_drho_over_a(1.8, xi / a) * a;
  for (int i = 0; i < 3; ++i) three.pos.push_back({5e-3 + i * dr3, 5e-3, xi + a / 2 + (i % 2) * dz3});
  const auto nb3 = first_neighbours(three);
  const auto c3 = chains(three, nb3);
  EXPECT_TRUE(upright_triangles(three, nb3, c3).empty());
  const auto open = upright_triangles(three, nb3, c3, false);
  ASSERT_EQ(open.size(), 1u);
  EXPECT_FALSE(open[0].closed);
  EXPECT_EQ(open[0].top, 1);
}

TEST(Analysis, Eq9AndFreeTriangleMeetAtTheThreshold) {
  const double t = triangle_threshold_h_over_a(xi / a);
  EXPECT_NEAR(t, 1.95, 0.002);
  EXPECT_NEAR(eq9_dz_over_a(t, xi / a), free_triangle_dz_over_a(), 1e-12);
  EXPECT_NEAR(eq9_drho_over_a(t, xi / a), free_triangle_drho_over_a(), 1e-12);
  EXPECT_TRUE(std::isnan(eq9_drho_over_a(2.2, xi / a)));
  EXPECT_NEAR(eq9_drho_over_a(1.0 + xi / a, xi / a), 1.0, 1e-12);  // flat: d_z = 0, d_rho = a
}

TEST(Analysis, IsolatedBeadsAreChainsOfOne) {
  Snapshot s = empty_cell(20e-3, 20e-3, 2e-3, true);
  Rng rng(7);
  while (s.size() < 60) {  // random sequential addition, gaps > 0.05 a
    const std::array<double, 3> p{20e-3 * rng.uniform(), 20e-3 * rng.uniform(), xi + a / 2 + 0.8e-3 * rng.uniform()};
    bool ok = true;
    for (const auto& q : s.pos) {
      double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      dx -= 20e-3 * std::round(dx / 20e-3), dy -= 20e-3 * std::round(dy / 20e-3);
      ok = ok && dx * dx + dy * dy + dz * dz > 1.05 * 1.05 * a * a;
    }
    if (ok) s.pos.push_back(p);
  }
  const auto nb = first_neighbours(s);
  EXPECT_TRUE(nb.pairs.empty());
  const auto c = chains(s, nb);
  EXPECT_DOUBLE_EQ(c.mean, 1.0);
  EXPECT_DOUBLE_EQ(c.std_dev, 0.0);
  const auto d = neighbour_distances(s, nb);
  EXPECT_EQ(d.pairs, 0u);
  EXPECT_EQ(d.dz, 0.0);
  // Two beads touching across the periodic edge are one chain (minimum image).
  Snapshot e = empty_cell(10e-3, 10e-3, 2e-3, true);
  e.pos = {{0.2e-3, 5e-3, 1e-3}, {9.8e-3 - 0.5e-3, 5e-3, 1e-3}};
  EXPECT_EQ(first_neighbours(e).pairs.size(), 1u);
  e.periodic = false;
  EXPECT_TRUE(first_neighbours(e).pairs.empty());
}

// An upright closed triangle: top at (x, y), bottoms at (x, y) -+ (a/2) u, u at angle deg.
void add_triangle(Snapshot& s, double x, double y, double deg) {
  const double ux = 0.5 * a * std::cos(deg * pi / 180), uy = 0.5 * a * std::sin(deg * pi / 180);
  const double zb = xi + a / 2;
  s.pos.push_back({x - ux, y - uy, zb});
  s.pos.push_back({x + ux, y + uy, zb});
  s.pos.push_back({x, y, zb + sqrt3 / 2 * a});
}

std::array<double, 2> rot(double x, double y, double deg) {
  const double c = std::cos(deg * pi / 180), s = std::sin(deg * pi / 180);
  return {c * x - s * y, s * x + c * y};
}

TEST(Analysis, WedgeAngleOpeningAndDomain) {
  // A V of opening 75 deg (Fig. 10a): top beads along e_x at distance s, b lines at -52.5 deg
  // (left) and +52.5 deg (right); oriented to point to one another, b = (cos, -sin) 52.5 and
  // b' = (-cos, -sin) 52.5, so b + b' points along -e_y: theta = 270 deg.  The whole pattern
  // is then rotated by psi, giving theta = 270 + psi.
  const double sm = eq10_mesh_over_a(0.5) * a;
  struct Case {
    double psi, theta;
    int domain;
  };
  for (const Case k : {Case{20, 290, 2}, Case{100, 10, 0}, Case{150, 60, 1}, Case{-45, 225, 1}, Case{85, 355, 0}}) {
    Snapshot s = empty_cell(30e-3, 30e-3, 2e-3, false);
    const auto p0 = rot(-sm / 2, 0, k.psi), p1 = rot(sm / 2, 0, k.psi);
    // Bottom order chosen so the raw b of the first triangle points away from the second.
    add_triangle(s, 15e-3 + p0[0], 15e-3 + p0[1], -52.5 + k.psi + 180);
    add_triangle(s, 15e-3 + p1[0], 15e-3 + p1[1], 52.5 + k.psi);
    s.pos.push_back({3e-3, 3e-3, xi + a / 2});  // a lone bead
    const auto r = annotate(s);
    ASSERT_EQ(r.triangles.size(), 2u);
    EXPECT_TRUE(r.triangles[0].closed);
    EXPECT_EQ(r.triangles[0].top, 2);
    EXPECT_EQ(r.triangles[1].top, 5);
    ASSERT_EQ(r.wedge.size(), 1u) << k.psi;
    const auto& w = r.wedge[0];
    EXPECT_NEAR(w.opening_deg, 75.0, 1e-9);
    EXPECT_NEAR(w.theta_deg, k.theta, 1e-9) << k.psi;
    EXPECT_EQ(w.domain, k.domain);
    // b points toward the other top bead, b' back.
    const auto d = rot(1, 0, k.psi);
    EXPECT_GT(w.b0[0] * d[0] + w.b0[1] * d[1], 0.0);
    EXPECT_LT(w.b1[0] * d[0] + w.b1[1] * d[1], 0.0);
    EXPECT_NEAR(std::hypot(w.b0[0], w.b0[1]), a, 1e-12);
    const auto& dom = s.fields.at("domain");
    for (int i = 0; i < 6; ++i) EXPECT_EQ(dom[i], k.domain) << k.psi;
    EXPECT_EQ(dom[6], -1.0);
    EXPECT_EQ(s.fields.at("chain")[3], 1.0);
    EXPECT_EQ(s.fields.at("chain")[6], 2.0);
  }
}

TEST(Analysis, ParallelOrDistantTrianglesMakeNoWedge) {
  const double sm = eq10_mesh_over_a(0.5) * a;
  Snapshot s = empty_cell(30e-3, 30e-3, 2e-3, false);
  add_triangle(s, 10e-3, 10e-3, 70);
  add_triangle(s, 10e-3 + sm, 10e-3, 70);  // parallel lines: b' = -b, opening 180
  const auto r = annotate(s);
  EXPECT_EQ(r.triangles.size(), 2u);
  EXPECT_TRUE(r.wedge.empty());
  for (double v : s.fields.at("domain")) EXPECT_EQ(v, -1.0);
  // A V whose top beads are farther apart than the cutoff is no wedge.
  Snapshot f = empty_cell(30e-3, 30e-3, 2e-3, false);
  add_triangle(f, 10e-3, 10e-3, -52.5);
  add_triangle(f, 10e-3 + 2 * sm, 10e-3, 52.5);
  WedgeOptions opt;
  opt.neighbour_cutoff = 1.5 * sm;
  EXPECT_TRUE(wedges(f, upright_triangles(f, first_neighbours(f), chains(f, first_neighbours(f))), opt).empty());
  opt.neighbour_cutoff = 2.5 * sm;
  EXPECT_EQ(wedges(f, upright_triangles(f, first_neighbours(f), chains(f, first_neighbours(f))), opt).size(), 1u);
}

TEST(Analysis, InvertedTriangleIsNotUpright) {
  Snapshot s = empty_cell(30e-3, 30e-3, 2e-3, false);
  const double zt = 2e-3 - a / 2, zb = zt - sqrt3 / 2 * a;
  s.pos = {{10e-3 - a / 2, 10e-3, zt}, {10e-3 + a / 2, 10e-3, zt}, {10e-3, 10e-3, zb}};
  const auto nb = first_neighbours(s);
  EXPECT_EQ(nb.pairs.size(), 3u);
  EXPECT_TRUE(upright_triangles(s, nb, chains(s, nb), false).empty());
}

TEST(Analysis, DomainOfAngleFoldsModulo180) {
  EXPECT_EQ(domain_of_angle(0), 0);
  EXPECT_EQ(domain_of_angle(180), 0);
  EXPECT_EQ(domain_of_angle(359), 0);
  EXPECT_EQ(domain_of_angle(29.9), 0);
  EXPECT_EQ(domain_of_angle(30.1), 1);
  EXPECT_EQ(domain_of_angle(60), 1);
  EXPECT_EQ(domain_of_angle(240), 1);
  EXPECT_EQ(domain_of_angle(120), 2);
  EXPECT_EQ(domain_of_angle(300), 2);
  EXPECT_EQ(domain_of_angle(-60), 2);
  EXPECT_EQ(domain_of_angle(149.9), 2);
  EXPECT_EQ(domain_of_angle(150.1), 0);
}

TEST(Analysis, TriangleInSeveralWedgesTakesTheirMeanDirector) {
  // Middle triangle in two wedges, theta = 10 and 40 deg (mod 180: mean 25 -> domain 0).
  Snapshot s = empty_cell(40e-3, 40e-3, 2e-3, false);
  std::vector<Triangle> tris(3);
  for (int t = 0; t < 3; ++t) {
    add_triangle(s, 10e-3 + 3e-3 * t, 10e-3, 0);
    tris[t].bottom = {3 * t, 3 * t + 1};
    tris[t].top = 3 * t + 2;
  }
  Wedge w0, w1;
  w0.t0 = 0, w0.t1 = 1, w0.theta_deg = 10;
  w1.t0 = 1, w1.t1 = 2, w1.theta_deg = 220;  // 40 mod 180
  const auto lab = domain_labels(s, tris, {w0, w1});
  EXPECT_EQ(lab[0], 0);
  EXPECT_EQ(lab[3], 0);
  EXPECT_EQ(lab[5], 0);
  EXPECT_EQ(lab[6], 1);
}

// Uniform random centres (ideal gas) in the region a bead centre can reach.
Snapshot ideal_gas(bool periodic, std::uint64_t seed, int n) {
  Snapshot s = empty_cell(40e-3, 30e-3, 2e-3, periodic);
  Rng rng(seed);
  const double m = periodic ? 0.0 : a / 2;
  for (int i = 0; i < n; ++i)
    s.pos.push_back(
        {m + (s.lx - 2 * m) * rng.uniform(), m + (s.ly - 2 * m) * rng.uniform(), xi + a / 2 + 0.9e-3 * rng.uniform()});
  return s;
}

// g = 1 in every bin within 6 Poisson sigmas of its pair count (expected count of a full annulus,
// halved to stay conservative where the closed cell cuts the annulus), mean within 1%.
void expect_flat(const PairCorrelation& g, int n, double area, const char* what) {
  double sum = 0.0;
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    const double r0 = g.rho[k] - g.bin_width / 2, r1 = g.rho[k] + g.bin_width / 2;
    const double pairs = g.samples * 0.5 * n * (n - 1.0) / area * pi * (r1 * r1 - r0 * r0);
    EXPECT_NEAR(g.g[k], 1.0, 6.0 / std::sqrt(0.5 * pairs)) << what << " rho = " << g.rho[k];
    sum += g.g[k];
    EXPECT_GT(g.g_std[k], 0.0);
  }
  EXPECT_NEAR(sum / g.g.size(), 1.0, 0.01) << what;
}

TEST(Analysis, IdealGasIsFlatInClosedAndPeriodicCells) {
  PairCorrelationOptions opt;
  opt.bin_width = 0.25e-3;
  opt.rho_max = 12e-3;  // 40% of Ly: the closed-cell edge deficit would be ~50% without correction
  for (bool periodic : {false, true}) {
    std::vector<Snapshot> snaps;
    for (int k = 0; k < 8; ++k) snaps.push_back(ideal_gas(periodic, 100 + k, 1500));
    const auto g = pair_correlation(snaps, opt);
    EXPECT_EQ(g.samples, 8);
    ASSERT_EQ(g.g.size(), 48u);
    const double area = periodic ? 40e-3 * 30e-3 : 39e-3 * 29e-3;
    expect_flat(g, 1500, area, periodic ? "periodic" : "closed");
  }
  // Periodic range is capped at min(Lx, Ly) / 2.
  opt.rho_max = 20e-3;
  EXPECT_EQ(pair_correlation(ideal_gas(true, 1, 50), opt).g.size(), 60u);
  // Ripley-free closed-cell check on a tiny cell where most annuli leave it: still flat.
  PairCorrelationOptions o2;
  o2.bin_width = 0.5e-3;
  o2.rho_max = 6e-3;
  std::vector<Snapshot> small;
  for (int k = 0; k < 200; ++k) {
    Snapshot s = empty_cell(8e-3, 6e-3, 2e-3, false);
    Rng rng(500 + k);
    for (int i = 0; i < 40; ++i) s.pos.push_back({a / 2 + 7e-3 * rng.uniform(), a / 2 + 5e-3 * rng.uniform(), 1e-3});
    small.push_back(s);
  }
  const auto gs = pair_correlation(small, o2);
  for (std::size_t k = 0; k < gs.g.size(); ++k) EXPECT_NEAR(gs.g[k], 1.0, 0.08) << gs.rho[k];
  EXPECT_THROW(pair_correlation(small[0], PairCorrelationOptions{0.0, 1e-3}), std::invalid_argument);
}

TEST(Analysis, Eq10Eq11AndThePaperCell) {
  EXPECT_NEAR(eq10_mesh_over_a(0.5), 2.33, 0.005);
  EXPECT_NEAR(eq10_mesh_over_a(0.5), std::sqrt(sqrt3 * pi), 1e-12);
  EXPECT_EQ(eq11_bead_count(14, 8, 0.5), 672);
  const auto c = idealized_cell(14, 8, 0.5);
  // Exact Eq. 10 mesh s = 2.3326 mm: Lx = 32.66 mm, Ly = 32.32 mm.  The paper prints
  // 32.6 and 32.3 mm, which are 14 x 2.33 = 32.62 and 8 sqrt(3) x 2.33 = 32.29 mm: it used
  // the mesh rounded to 2.33 mm.  Both agree with the printed values to 0.07 mm.
  EXPECT_NEAR(c.lx, 32.66e-3, 0.005e-3);
  EXPECT_NEAR(c.ly, 32.32e-3, 0.005e-3);
  EXPECT_NEAR(c.lx, 32.6e-3, 0.07e-3);
  EXPECT_NEAR(c.ly, 32.3e-3, 0.07e-3);
  EXPECT_NEAR(14 * 2.33e-3, 32.6e-3, 0.05e-3);
  EXPECT_NEAR(8 * sqrt3 * 2.33e-3, 32.3e-3, 0.05e-3);
  EXPECT_EQ(c.n, 672);
  // phi = N pi a^2 / (4 Lx Ly) = 0.5 for the idealized cell.
  EXPECT_NEAR(c.n * pi * a * a / (4 * c.lx * c.ly), 0.5, 1e-3);
}

TEST(Analysis, IdealizedTrianglesState) {
  const double h = 2.0e-3;
  Snapshot s = idealized_triangles(14, 8, 0.5, h, 3);
  ASSERT_EQ(s.size(), 672u);
  EXPECT_TRUE(s.periodic);
  const double sm = eq10_mesh_over_a(0.5) * a;
  EXPECT_NEAR(s.lx, 14 * sm, 1e-15);
  EXPECT_NEAR(s.ly, 8 * sqrt3 * sm, 1e-15);
  // No overlaps; in the cell; floor and lid respected.
  double dmin = 1e9;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_GE(s.pos[i][0], 0.0);
    EXPECT_LT(s.pos[i][0], s.lx);
    EXPECT_GE(s.pos[i][1], 0.0);
    EXPECT_LT(s.pos[i][1], s.ly);
    EXPECT_GE(s.pos[i][2], xi + a / 2 - 1e-15);
    EXPECT_LE(s.pos[i][2], h - a / 2);
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.pos[j][0] - s.pos[i][0], dy = s.pos[j][1] - s.pos[i][1], dz = s.pos[j][2] - s.pos[i][2];
      dx -= s.lx * std::round(dx / s.lx), dy -= s.ly * std::round(dy / s.ly);
      dmin = std::min(dmin, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  EXPECT_NEAR(dmin, a, 1e-12);
  const auto r = annotate(s);
  EXPECT_EQ(r.neighbours.pairs.size(), 672u);  // three contacts per triangle
  EXPECT_DOUBLE_EQ(r.chain.mean, 3.0);
  EXPECT_DOUBLE_EQ(r.chain.std_dev, 0.0);
  ASSERT_EQ(r.triangles.size(), 224u);
  for (const auto& t : r.triangles) {
    EXPECT_TRUE(t.closed);
    EXPECT_NEAR(std::hypot(t.b[0], t.b[1]), a, 1e-12);
  }
  // All contacts: d_z = (0 + 2 sqrt(3)/2) a / 3, d_rho = (1 + 1/2 + 1/2) a / 3;
  // legs only: the free-triangle values of Fig. 6.
  EXPECT_NEAR(r.distances.dz, a / sqrt3, 1e-12);
  EXPECT_NEAR(r.distances.drho, 2 * a / 3, 1e-12);
  const auto legs = neighbour_distances(s, r.neighbours, a / 4);
  EXPECT_EQ(legs.pairs, 448u);
  EXPECT_NEAR(legs.dz, free_triangle_dz_over_a() * a, 1e-12);
  EXPECT_NEAR(legs.drho, free_triangle_drho_over_a() * a, 1e-12);
  // Top-bead g: first peak at the Eq. 10 mesh, six neighbours there.
  PairCorrelationOptions opt;
  opt.bin_width = 0.02e-3;
  opt.rho_max = 6e-3;
  const auto gt = top_pair_correlation(s, opt);
  EXPECT_NEAR(peak_position(gt, 1.5e-3, 3e-3), sm, opt.bin_width);
  EXPECT_NEAR(peak_position(gt, 3e-3, 4.4e-3), sqrt3 * sm, opt.bin_width);
  for (std::size_t k = 0; k < gt.g.size(); ++k)
    if (gt.rho[k] < 0.95 * sm) {
      EXPECT_EQ(gt.g[k], 0.0);
    }
  // Whole-system g: peaks at a/2 (top-bottom) and a (bottom-bottom), as Fig. 8 at h/a = 2.
  const auto g = pair_correlation(s, opt);
  EXPECT_NEAR(peak_position(g, 0.3e-3, 0.7e-3), 0.5e-3, opt.bin_width);
  EXPECT_NEAR(peak_position(g, 0.8e-3, 1.2e-3), 1.0e-3, opt.bin_width);
  // Random orientations: seeded, reproducible, and different seeds differ.
  EXPECT_EQ(idealized_triangles(14, 8, 0.5, h, 3).pos, s.pos);
  EXPECT_NE(idealized_triangles(14, 8, 0.5, h, 4).pos, s.pos);
  EXPECT_GT(s.fields.at("chain").back(), 200.0);
  // Too low a lid for an upright triangle.
  EXPECT_THROW(idealized_triangles(14, 8, 0.5, 1.9e-3, 3), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The grid pair searches give what the brute-force loops over all pairs give, bit for bit.
// ---------------------------------------------------------------------------------------

void expect_same(const Neighbours& got, const Neighbours& ref, const std::string& what) {
  EXPECT_EQ(got.tol, ref.tol) << what;
  EXPECT_EQ(got.cutoff, ref.cutoff) << what;
  EXPECT_EQ(got.pairs, ref.pairs) << what;
  EXPECT_EQ(got.adjacency, ref.adjacency) << what;
}

void expect_same(const PairCorrelation& got, const PairCorrelation& ref, const std::string& what) {
  EXPECT_EQ(got.bin_width, ref.bin_width) << what;
  EXPECT_EQ(got.samples, ref.samples) << what;
  EXPECT_EQ(got.rho, ref.rho) << what;
  EXPECT_EQ(got.g, ref.g) << what;  // exact: same counts, same areas summed in the same order
  EXPECT_EQ(got.g_std, ref.g_std) << what;
}

void expect_same(const std::vector<Wedge>& got, const std::vector<Wedge>& ref, const std::string& what) {
  ASSERT_EQ(got.size(), ref.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].t0, ref[k].t0) << what << " wedge " << k;
    EXPECT_EQ(got[k].t1, ref[k].t1) << what << " wedge " << k;
    EXPECT_EQ(got[k].b0, ref[k].b0) << what << " wedge " << k;
    EXPECT_EQ(got[k].b1, ref[k].b1) << what << " wedge " << k;
    EXPECT_EQ(got[k].theta_deg, ref[k].theta_deg) << what << " wedge " << k;
    EXPECT_EQ(got[k].opening_deg, ref[k].opening_deg) << what << " wedge " << k;
    EXPECT_EQ(got[k].domain, ref[k].domain) << what << " wedge " << k;
  }
}

// The whole structure (contacts, chains, triangles, wedges, domains) from the grid searches
// against the same chain of functions on the brute-force contacts and wedges.
void expect_same_structure(const Snapshot& s, const std::string& what) {
  Snapshot annotated = s;
  const Structure st = annotate(annotated);
  const Neighbours nb = reference::first_neighbours(s);
  expect_same(st.neighbours, nb, what);
  const Chains c = chains(s, nb);
  EXPECT_EQ(st.chain.id, c.id) << what;
  EXPECT_EQ(st.chain.size, c.size) << what;
  EXPECT_EQ(st.chain.mean, c.mean) << what;
  EXPECT_EQ(st.chain.std_dev, c.std_dev) << what;
  EXPECT_EQ(st.chain.bead_mean, c.bead_mean) << what;
  const NeighbourDistances d = neighbour_distances(s, nb);
  EXPECT_EQ(st.distances.pairs, d.pairs) << what;
  EXPECT_EQ(st.distances.dz, d.dz) << what;
  EXPECT_EQ(st.distances.drho, d.drho) << what;
  const auto tris = upright_triangles(s, nb, c);
  ASSERT_EQ(st.triangles.size(), tris.size()) << what;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    EXPECT_EQ(st.triangles[k].top, tris[k].top) << what;
    EXPECT_EQ(st.triangles[k].bottom, tris[k].bottom) << what;
    EXPECT_EQ(st.triangles[k].b, tris[k].b) << what;
  }
  const auto ws = reference::wedges(s, tris);
  expect_same(st.wedge, ws, what);
  EXPECT_EQ(st.domain, domain_labels(s, tris, ws)) << what;
}

// Random beads: centres uniform over the cell (closed cells: a few on and beyond the walls
// too), heights between floor and lid, so that contacts in 3-D are common.
Snapshot random_beads(bool periodic, std::uint64_t seed, int n, double lx, double ly) {
  Snapshot s = empty_cell(lx, ly, 1.8e-3, periodic);
  Rng rng(seed);
  const double z0 = xi + a / 2, dz = 1.8e-3 - a - xi;
  for (int i = 0; i < n; ++i) s.pos.push_back({lx * rng.uniform(), ly * rng.uniform(), z0 + dz * rng.uniform()});
  if (!periodic)  // on the centre rectangle's edges, on the walls, beyond them
    for (double x : {a / 2, 0.0, -0.2e-3, lx - a / 2, lx, lx + 0.2e-3})
      for (int k = 0; k < 3; ++k) {
        s.pos.push_back({x, ly * rng.uniform(), z0 + dz * rng.uniform()});
        s.pos.push_back({lx * rng.uniform(), x / lx * ly, z0 + dz * rng.uniform()});
      }
  return s;
}

// Beads on the lines where a grid of cells `range` wide may cut the cell (k L / M for the
// M around L / range, 0 and L included) and partners just within range of them across
// those lines: along x, along y, diagonally, and across the periodic edge (some of those
// left unwrapped, beyond L or below 0).  All at one height, so 3-D and horizontal distances
// agree.  Random order.
Snapshot edge_beads(bool periodic, std::uint64_t seed, double lx, double ly, double range) {
  Snapshot s = empty_cell(lx, ly, 1.8e-3, periodic);
  Rng rng(seed);
  const double z = xi + a / 2, r = range * (1.0 - 1e-9), r2 = r / std::sqrt(2.0);
  auto lines = [&](double l) {
    std::vector<double> out;
    const int m0 = static_cast<int>(std::floor(l / range));
    for (int m = std::max(1, m0 - 1); m <= m0 + 1; ++m)
      for (int k = 0; k <= m; ++k) out.push_back(k * l / m);
    out.push_back(std::nextafter(l, 0.0));
    out.push_back(std::nextafter(0.0, -1.0));
    return out;
  };
  for (const double x : lines(lx)) {
    const double y = ly * rng.uniform();
    for (const auto& d : {std::array<double, 2>{0, 0}, {r, 0}, {-r, 0}, {r2, r2}, {-r2, -r2}, {r2, -r2}})
      s.pos.push_back({x + d[0], y + d[1], z});
  }
  for (const double y : lines(ly)) {
    const double x = lx * rng.uniform();
    for (const auto& d : {std::array<double, 2>{0, 0}, {0, r}, {0, -r}, {r2, r2}, {-r2, r2}})
      s.pos.push_back({x + d[0], y + d[1], z});
  }
  for (const double x : lines(lx))  // cell corners
    for (const double y : lines(ly))
      if (rng.uniform() < 0.2) {
        s.pos.push_back({x, y, z});
        s.pos.push_back({x + r2, y - r2, z});
      }
  if (periodic)  // wrap most into [0, L), leave the rest as they are
    for (auto& p : s.pos)
      if (rng.uniform() < 0.7) {
        p[0] -= lx * std::floor(p[0] / lx);
        p[1] -= ly * std::floor(p[1] / ly);
      }
  for (std::size_t i = s.pos.size(); i > 1; --i)
    std::swap(s.pos[i - 1], s.pos[static_cast<std::size_t>(rng.uniform() * i)]);
  return s;
}

// Triangles in name only (wedges() reads only their top beads and b): every bead a top with a
// random b of length a.
std::vector<Triangle> every_bead_a_top(const Snapshot& s, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Triangle> tris(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double phi = 2 * pi * rng.uniform();
    tris[i].top = static_cast<int>(i);
    tris[i].b = {a * std::cos(phi), a * std::sin(phi)};
  }
  return tris;
}

TEST(AnalysisGrid, ContactsOfRandomBeadsMatchBruteForce) {
  int pairs = 0;
  for (const bool periodic : {false, true})
    for (const int n : {300, 1500, 3000}) {
      const double l = std::sqrt(n / 1.4) * 1e-3;  // 1.4 beads per mm^2: many contacts
      const Snapshot s = random_beads(periodic, 10 + n, n, l, 0.8 * l);
      const std::string what = (periodic ? "periodic N=" : "closed N=") + std::to_string(n);
      const auto ref = reference::first_neighbours(s);
      expect_same(first_neighbours(s), ref, what);
      expect_same(first_neighbours(s, 0.3), reference::first_neighbours(s, 0.3), what + " tol 0.3");
      pairs += static_cast<int>(ref.pairs.size());
    }
  EXPECT_GT(pairs, 5000);  // the comparison is not between two empty lists
}

TEST(AnalysisGrid, ContactsAcrossCellLinesAndThePeriodicEdge) {
  const double cutoff = a * (1 + default_contact_tol);
  for (const bool periodic : {false, true})
    for (const double lx : {20e-3, 20.4e-3, 2.5 * cutoff}) {  // 2.5 cutoffs: fewer than 3 cells
      const Snapshot s = edge_beads(periodic, 3, lx, 17.3e-3, cutoff);
      const std::string what = std::string(periodic ? "periodic" : "closed") + " Lx=" + std::to_string(lx);
      const auto ref = reference::first_neighbours(s);
      EXPECT_GT(ref.pairs.size(), s.size() / 2) << what;
      expect_same(first_neighbours(s), ref, what);
    }
}

TEST(AnalysisGrid, PairCorrelationMatchesBruteForce) {
  PairCorrelationOptions opt;  // 0.02 mm bins to 6 mm
  PairCorrelationOptions coarse;
  coarse.bin_width = 0.1e-3;
  coarse.rho_max = 2.5e-3;
  for (const bool periodic : {false, true})
    for (const int n : {300, 2000}) {
      const double l = std::sqrt(n / 1.4) * 1e-3;
      const Snapshot s = random_beads(periodic, 20 + n, n, l, 0.8 * l);
      const std::string what = (periodic ? "periodic N=" : "closed N=") + std::to_string(n);
      const auto ref = reference::pair_correlation(s, opt);
      ASSERT_GE(ref.g.size(), 290u);  // 300, or Ly / 2 in the smallest periodic cell
      EXPECT_GT(*std::max_element(ref.g.begin(), ref.g.end()), 0.5) << what;
      expect_same(pair_correlation(s, opt), ref, what);
      expect_same(pair_correlation(s, coarse), reference::pair_correlation(s, coarse), what + " coarse");
      // A subset in random order (pairs p < q of the subset's order).
      Rng rng(n);
      std::vector<int> sub;
      for (int i = 0; i < static_cast<int>(s.size()); ++i)
        if (rng.uniform() < 0.3) sub.push_back(i);
      for (std::size_t i = sub.size(); i > 1; --i)
        std::swap(sub[i - 1], sub[static_cast<std::size_t>(rng.uniform() * i)]);
      expect_same(pair_correlation(s, opt, sub), reference::pair_correlation(s, opt, sub), what + " subset");
    }
  // Periodic range capped at L/2 (rho_max = Ly/2: one or two cells), and the top-bead g.
  const Snapshot tiny = random_beads(true, 5, 400, 14e-3, 12e-3);
  expect_same(pair_correlation(tiny, opt), reference::pair_correlation(tiny, opt), "Ly/2");
  const Snapshot tri = idealized_triangles(14, 8, 0.5, 2e-3, 9);
  const auto tops = triangle_top_beads(tri, chains(tri, reference::first_neighbours(tri)));
  ASSERT_EQ(tops.size(), 224u);
  expect_same(top_pair_correlation(tri, opt), reference::pair_correlation(tri, opt, tops), "top");
}

TEST(AnalysisGrid, PairCorrelationAcrossCellLinesAndThePeriodicEdge) {
  PairCorrelationOptions opt;
  opt.bin_width = 0.02e-3;
  opt.rho_max = 3e-3;
  const double rmax = 150 * opt.bin_width;  // the range the grid is built for
  for (const bool periodic : {false, true})
    for (const double lx : {30e-3, 31.5e-3, 7.2e-3}) {  // 7.2 mm: two cells
      const Snapshot s = edge_beads(periodic, 4, lx, 25e-3, rmax);
      const std::string what = std::string(periodic ? "periodic" : "closed") + " Lx=" + std::to_string(lx);
      const auto ref = reference::pair_correlation(s, opt);
      ASSERT_EQ(ref.g.size(), 150u);
      EXPECT_GT(ref.g.back(), 0.0) << what;  // pairs just within range were counted
      expect_same(pair_correlation(s, opt), ref, what);
    }
}

TEST(AnalysisGrid, WedgesMatchBruteForce) {
  // Idealized triangles, jittered so that b and the top-bead distances vary, in the periodic
  // cell and, shifted inside it, in a closed one: the whole structure.
  for (const bool periodic : {true, false}) {
    Snapshot s = idealized_triangles(28, 16, 0.5, 2e-3, 11);  // 2688 beads
    Rng rng(12);
    for (std::size_t i = 2; i < s.size(); i += 3) {  // move whole triangles
      const double dx = 0.3e-3 * (rng.uniform() - 0.5), dy = 0.3e-3 * (rng.uniform() - 0.5);
      for (std::size_t j = i - 2; j <= i; ++j) s.pos[j][0] += dx, s.pos[j][1] += dy;
    }
    if (!periodic) {
      s.periodic = false;
      s.lx += 2 * a, s.ly += 2 * a;
      for (auto& p : s.pos) p[0] += a, p[1] += a;
    }
    Snapshot annotated = s;
    const Structure st = annotate(annotated);
    EXPECT_GT(st.triangles.size(), 800u);
    EXPECT_GT(st.wedge.size(), 100u);
    expect_same_structure(s, periodic ? "periodic triangles" : "closed triangles");
  }
  // Random beads (few triangles) and wedges among synthetic triangles at cell lines, with the
  // default cutoff and with given ones.
  for (const bool periodic : {false, true}) {
    expect_same_structure(random_beads(periodic, 30, 2000, 40e-3, 35e-3),
                          periodic ? "random periodic" : "random closed");
    for (const double cutoff : {2.5e-3, 4e-3}) {
      const Snapshot s = edge_beads(periodic, 5, 30e-3, 26e-3, cutoff);
      const auto tris = every_bead_a_top(s, 6);
      WedgeOptions opt;
      opt.neighbour_cutoff = cutoff;
      const std::string what = std::string(periodic ? "periodic" : "closed") + " cutoff " + std::to_string(cutoff);
      const auto ref = reference::wedges(s, tris, opt);
      EXPECT_GT(ref.size(), 50u) << what;
      expect_same(wedges(s, tris, opt), ref, what);
      expect_same(wedges(s, tris), reference::wedges(s, tris), what + " default cutoff");
    }
  }
}

}  // namespace
}  // namespace magbeads::sim
