// Initial states: random placement of the paper's N = 2291 beads and the lattice, checked by
// brute force for overlaps and for staying inside the gap; seeds reproduce; impossible
// requests throw InitError.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "sim/init/init.hpp"
#include "sim/physics/forces.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

// Smallest centre distance over all pairs (minimum image on periodic sides) [m].
double min_distance(const Params& p, const State& s) {
  double best = INFINITY;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
      if (p.cell.periodic) {
        dx -= p.cell.lx * std::round(dx / p.cell.lx);
        dy -= p.cell.ly * std::round(dy / p.cell.ly);
      }
      const double dz = s.z[j] - s.z[i];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
  return std::sqrt(best);
}

// Every bead inside the gap (floor plane z_cell(0) + xi, lid z_cell(0) + h) and the side walls.
void expect_inside(const Params& p, const State& s) {
  const double R = p.bead.radius(), zc = cell_motion(p.cell, derive(p), 0.0).z;
  int outside = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    outside += s.z[i] - R < zc + p.cell.sandpaper_thickness || s.z[i] + R > zc + p.cell.h;
    if (p.cell.periodic)
      outside += s.x[i] < 0 || s.x[i] >= p.cell.lx || s.y[i] < 0 || s.y[i] >= p.cell.ly;
    else
      outside += s.x[i] < R || s.x[i] > p.cell.lx - R || s.y[i] < R || s.y[i] > p.cell.ly - R;
  }
  EXPECT_EQ(outside, 0);
}

bool same_positions(const State& a, const State& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.vx == b.vx && a.vy == b.vy && a.vz == b.vz;
}

TEST(Init, RandomPaperSystemHasNoOverlapsAndStaysInTheGap) {
  Params p;  // N = 2291, 60 x 60 mm, h = 1.8 mm, closed sides
  ASSERT_EQ(p.init.n, 2291);
  const State s = make_initial_state(p);
  ASSERT_EQ(s.size(), 2291u);
  EXPECT_GE(min_distance(p, s), p.bead.diameter);
  expect_inside(p, s);
  // The same seed gives the same state, another seed another one.
  EXPECT_TRUE(same_positions(make_initial_state(p), s));
  Params q = p;
  q.run.seed = 2;
  EXPECT_FALSE(same_positions(make_initial_state(q), s));
  // And the World built from it starts without any contact.
  const World w(p, s);
  EXPECT_EQ(w.stats().contacts, 0);
  EXPECT_EQ(w.stats().wall_contacts, 0);
}

TEST(Init, RandomPeriodicUsesTheMinimumImage) {
  Params p;
  p.cell.periodic = true;
  p.cell.lx = p.cell.ly = 20e-3;
  p.init.n = 250;  // phi = 0.49
  const State s = make_initial_state(p);
  EXPECT_GE(min_distance(p, s), p.bead.diameter);
  expect_inside(p, s);
}

TEST(Init, RandomWithDriveStartsInTheCellAtTimeZero) {
  Params p;
  p.cell.phase = 0.5 * constants::pi;  // z_cell(0) = A
  p.cell.lx = p.cell.ly = 15e-3;
  p.init.n = 100;
  const State s = make_initial_state(p);
  expect_inside(p, s);
}

TEST(Init, LatticeHasNoOverlapsAndIsReproducible) {
  Params p;
  p.init.kind = InitParams::Kind::lattice;
  const State s = make_initial_state(p);
  ASSERT_EQ(s.size(), 2291u);
  EXPECT_GE(min_distance(p, s), p.bead.diameter);
  expect_inside(p, s);
  EXPECT_TRUE(same_positions(make_initial_state(p), s));
  p.run.seed = 9;
  EXPECT_FALSE(same_positions(make_initial_state(p), s));  // the jitter is seeded
}

TEST(Init, TightestAcceptedLatticeStillHasNoOverlaps) {
  // A lattice whose spacing leaves less than the jitter (1e-3 a) of room is refused: 90 beads
  // in 10 x 10 mm would sit exactly a apart.
  Params p;
  p.init.kind = InitParams::Kind::lattice;
  p.cell.lx = p.cell.ly = 10e-3;
  p.init.n = 90;
  EXPECT_THROW(make_initial_state(p), InitError);
  // 81 beads in 9.02 mm: spacing 1.0022 a, just above a + 2 x jitter, is accepted, and its
  // jitter creates no overlap with neighbours or the side walls.
  p.cell.lx = p.cell.ly = 9.02e-3;
  p.init.n = 81;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    p.run.seed = seed;
    const State s = make_initial_state(p);
    EXPECT_GE(min_distance(p, s), p.bead.diameter) << "seed " << seed;
    expect_inside(p, s);
  }
}

TEST(Init, InitialVelocitiesHaveTheRequestedRms) {
  Params p;
  p.init.speed = 0.1;
  const State s = make_initial_state(p);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (double v : {s.vx[i], s.vy[i], s.vz[i]}) {
      sum += v;
      sum2 += v * v;
    }
  const double n = 3.0 * s.size();
  EXPECT_NEAR(sum / n, 0.0, 5 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.1, 0.005);
}

TEST(Init, ImpossibleRequestsThrow) {
  Params p;
  p.cell.lx = p.cell.ly = 3e-3;
  p.init.n = 40;  // 40 beads cannot fit in 3 x 3 x 1.8 mm (at most ~ 9 x 2 layers)
  EXPECT_THROW(make_initial_state(p), InitError);
  p.init.kind = InitParams::Kind::lattice;
  EXPECT_THROW(make_initial_state(p), InitError);
  Params q;
  q.cell.h = 1.0e-3;  // h - xi < a
  q.init.n = 10;
  EXPECT_THROW(make_initial_state(q), InitError);
  Params f;
  f.init.kind = InitParams::Kind::file;
  f.init.file = "/nonexistent/none.xyz";
  EXPECT_THROW(make_initial_state(f), InitError);
}

}  // namespace
}  // namespace magbeads::sim
