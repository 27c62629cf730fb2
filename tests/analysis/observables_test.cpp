// Observables: the grid search for nearest neighbours (E_m, Eq. 7) against brute force, to the bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "sim/analysis/observables.hpp"
#include "sim/analysis/reference.hpp"
#include "sim/init/init.hpp"
#include "sim/physics/world.hpp"

using namespace magbeads::sim;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<int> all_beads(const State& s) {
  std::vector<int> v(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

// Grid and brute force agree exactly, bead by bead.
void expect_same_nearest(const State& s, const Box& box) {
  const std::vector<int> who = all_beads(s);
  const std::vector<double> grid = nearest_rho2(s, box, who);
  const std::vector<double> brute = reference::nearest_rho2(s, box, who);
  ASSERT_EQ(grid.size(), brute.size());
  int mismatches = 0;
  for (std::size_t k = 0; k < who.size(); ++k)
    if (!same_bits(grid[k], brute[k]) && mismatches++ < 5)
      ADD_FAILURE() << "bead " << who[k] << ": grid " << grid[k] << " brute " << brute[k];
  EXPECT_EQ(mismatches, 0);
}

State random_layer(double lx, double ly, int n, bool periodic, std::uint64_t seed) {
  Params p;
  p.cell.lx = lx;
  p.cell.ly = ly;
  p.cell.periodic = periodic;
  p.init.n = n;
  p.run.seed = seed;
  return make_initial_state(p);
}

struct Case {
  double lx, ly;
  int n;
  bool periodic;
};

class NearestNeighbour : public ::testing::TestWithParam<Case> {};

TEST_P(NearestNeighbour, GridEqualsBruteForceOnRandomStates) {
  const Case c = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const State s = random_layer(c.lx, c.ly, c.n, c.periodic, seed);
    expect_same_nearest(s, Box{c.lx, c.ly, c.periodic});
  }
}

INSTANTIATE_TEST_SUITE_P(Cells, NearestNeighbour,
                         ::testing::Values(Case{60e-3, 60e-3, 2291, false},  // the main case
                                           Case{30e-3, 20e-3, 300, true}, Case{20e-3, 20e-3, 40, false},  // sparse
                                           Case{3e-3, 3e-3, 3, true},      // a tiny periodic box
                                           Case{40e-3, 5e-3, 60, true}));  // a thin strip

// Uniform random points, some outside the box (periodic beads drift out between list
// rebuilds; wall beads pressed into a side wall), a crowded corner far from a few lone beads
// (the ring search must reach across the box), and two beads at the same place.
TEST(NearestNeighbour, GridEqualsBruteForceOnAwkwardStates) {
  for (const bool periodic : {false, true}) {
    const double lx = 50e-3, ly = 30e-3;
    Rng rng(7);
    State s;
    s.resize(700);
    for (std::size_t i = 0; i < 500; ++i) {
      s.x[i] = lx * (1.2 * rng.uniform() - 0.1);
      s.y[i] = ly * (1.2 * rng.uniform() - 0.1);
      s.z[i] = 1e-3 * rng.uniform();
    }
    for (std::size_t i = 500; i < 696; ++i) {  // a crowded corner
      s.x[i] = 4e-3 * rng.uniform();
      s.y[i] = 4e-3 * rng.uniform();
    }
    s.x[696] = 0.9 * lx, s.y[696] = 0.9 * ly;  // lone beads
    s.x[697] = 0.5 * lx, s.y[697] = 0.95 * ly;
    s.x[698] = s.x[3], s.y[698] = s.y[3];  // on top of bead 3: rho = 0
    s.x[699] = 0.7 * lx, s.y[699] = 0.2 * ly;
    expect_same_nearest(s, Box{lx, ly, periodic});

    // Only the crowded corner and the lone beads, so that most of the grid is empty.
    State t;
    t.resize(200);
    for (std::size_t i = 0; i < 200; ++i) {
      t.x[i] = s.x[500 + i];
      t.y[i] = s.y[500 + i];
    }
    expect_same_nearest(t, Box{lx, ly, periodic});
  }
}

// Many random states of a dense clump (which makes the grid fine) and a few beads scattered
// over the rest of the cell, closed and periodic: the scattered beads' nearest neighbours lie
// many bins away, where a ring search that stopped one ring early would go wrong.
TEST(NearestNeighbour, GridEqualsBruteForceOnClumpsAndScatteredBeads) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int clump = 200, scattered = 2 + trial % 30, n = clump + scattered;
    const double lx = 20e-3 + 60e-3 * rng.uniform(), ly = 20e-3 + 60e-3 * rng.uniform();
    State s;
    s.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double f = i < clump ? 0.15 : 1.0;
      s.x[i] = f * lx * rng.uniform();
      s.y[i] = f * ly * rng.uniform();
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_same_nearest(s, Box{lx, ly, trial % 2 == 1});
  }
}

TEST(NearestNeighbour, NoOtherBeadGivesInfinity) {
  State s;
  s.resize(1);
  s.x[0] = s.y[0] = 1e-3;
  const std::vector<double> d = nearest_rho2(s, Box{10e-3, 10e-3, false}, {0});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(std::isinf(d[0]));
  // Two beads: each is the other's nearest, across the periodic edge when that is closer.
  s.resize(2);
  s.x[0] = 0.5e-3, s.y[0] = 5e-3;
  s.x[1] = 9.0e-3, s.y[1] = 5e-3;
  const std::vector<double> w = nearest_rho2(s, Box{10e-3, 10e-3, true}, {0, 1});
  EXPECT_NEAR(w[0], 1.5e-3 * 1.5e-3, 1e-15);
  EXPECT_TRUE(same_bits(w[0], w[1]));
  const std::vector<double> c = nearest_rho2(s, Box{10e-3, 10e-3, false}, {0, 1});
  EXPECT_NEAR(c[0], 8.5e-3 * 8.5e-3, 1e-15);
}

// measure()'s E_m (Eq. 7) is the brute-force one to the bit, on a settled main-case patch.
TEST(Measure, MagneticEnergyUsesTheExactNearestNeighbours) {
  Params p;
  p.cell.lx = p.cell.ly = 30e-3;
  p.init.n = 573;
  p.field.points = {{0.0, 0.03}};
  p.run.threads = 1;
  World w(p, make_initial_state(p));
  ASSERT_TRUE(w.advance(300).ok());
  const Observables o = measure(w, p.output.central_fraction);
  const State& s = w.state();
  const double f = p.output.central_fraction;
  std::vector<int> central;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.x[i] >= 0.5 * (1 - f) * p.cell.lx && s.x[i] <= 0.5 * (1 + f) * p.cell.lx &&
        s.y[i] >= 0.5 * (1 - f) * p.cell.ly && s.y[i] <= 0.5 * (1 + f) * p.cell.ly)
      central.push_back(static_cast<int>(i));
  ASSERT_GT(central.size(), 50u);
  EXPECT_EQ(o.central, static_cast<int>(central.size()));
  const std::vector<double> r2 = reference::nearest_rho2(s, w.box(), central);
  double inv_rho3 = 0.0;
  for (const double b : r2)
    if (std::isfinite(b) && b > 0) inv_rho3 += 1.0 / (b * std::sqrt(b));
  const double a = p.bead.diameter;
  const double e_m = constants::pi * std::pow(a, 6) / (16.0 * constants::mu0) * o.b * o.b * inv_rho3 /
                     static_cast<double>(central.size());
  EXPECT_GT(o.e_m, 0.0);
  EXPECT_TRUE(same_bits(o.e_m, e_m)) << o.e_m << " vs " << e_m;
}

}  // namespace
