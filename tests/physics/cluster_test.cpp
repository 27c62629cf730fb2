// The cluster-pair dipole sum against the plain Verlet-list sum (the reference
// implementation of Eq. 2 over neighbour lists), on closed and periodic cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/reference.hpp"

using namespace magbeads::sim;

namespace {

struct Case {
  double lx, ly;
  int n;
  bool periodic;
  double cutoff;
};

// The defaults with the case's cell, bead count and random seed.
Params case_params(const Case& c, std::uint64_t seed) {
  Params p;
  p.cell.lx = c.lx;
  p.cell.ly = c.ly;
  p.cell.periodic = c.periodic;
  p.init.n = c.n;
  p.run.seed = seed;
  return p;
}

class ClusterVsVerlet : public ::testing::TestWithParam<Case> {};

TEST_P(ClusterVsVerlet, SameForcesAndEnergy) {
  const Case c = GetParam();
  Params p = case_params(c, 11);
  p.magnetic.cutoff = c.cutoff;
  State s = make_initial_state(p);
  const Derived d = derive(p);
  ForceContext ctx{&p, &d, Box{p.cell.lx, p.cell.ly, p.cell.periodic}, 2};
  const DipoleLaw law = DipoleLaw::make(0.03, d.moment_per_tesla, p.magnetic.cutoff);
  const double skin = 0.3e-3;

  NeighbourList full;
  full.half = false;
  full.cutoff = p.magnetic.cutoff + skin;
  build_list(s, ctx.box, full, 2);
  State a = s;
  reference::add_dipole_forces(ctx, law, full, a);

  ClusterList cl;
  cl.cutoff = p.magnetic.cutoff + skin;
  build_clusters(s, ctx.box, cl);
  State b = s;
  add_dipole_forces_clustered(ctx, law, cl, b);

  double fmax = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) fmax = std::max(fmax, std::abs(a.fx[i]) + std::abs(a.fz[i]));
  ASSERT_GT(fmax, 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(a.fx[i], b.fx[i], 1e-12 * fmax) << "bead " << i;
    EXPECT_NEAR(a.fy[i], b.fy[i], 1e-12 * fmax) << "bead " << i;
    EXPECT_NEAR(a.fz[i], b.fz[i], 1e-12 * fmax) << "bead " << i;
  }
  const double ua = reference::dipole_energy(ctx, law, full, s);
  const double ub = dipole_energy_clustered(ctx, law, cl, s);
  EXPECT_NEAR(ua, ub, 1e-11 * std::abs(ua));

  // Every bead appears exactly once in the cluster order.
  std::vector<int> seen(s.size(), 0);
  for (const int i : cl.order)
    if (i >= 0) ++seen[i];
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(seen[i], 1);
}

INSTANTIATE_TEST_SUITE_P(Cells, ClusterVsVerlet,
                         ::testing::Values(Case{20e-3, 20e-3, 150, false, 10e-3}, Case{20e-3, 20e-3, 150, true, 8e-3},
                                           Case{30e-3, 25e-3, 301, true, 10e-3}, Case{60e-3, 60e-3, 2291, false, 10e-3},
                                           Case{9e-3, 9e-3, 37, true, 4e-3}));

// The cluster-pair rows against brute force over every pair of clusters, by the rule of
// sim/physics/cluster.hpp: the j-beads of every cluster whose box comes within the list range of the
// i-cluster's box, and that are themselves within range of that box.  Sparse cells make
// every cluster stretched (Morton-consecutive beads lie far apart), which the grid search
// must handle by each cluster's own extent.
double gap1(double a0, double a1, double b0, double b1, double period) {
  auto g = [](double p0, double p1, double q0, double q1) { return std::max(0.0, std::max(q0 - p1, p0 - q1)); };
  double d = g(a0, a1, b0, b1);
  if (period > 0) d = std::min({d, g(a0, a1, b0 + period, b1 + period), g(a0, a1, b0 - period, b1 - period)});
  return d;
}

class ClusterRows : public ::testing::TestWithParam<Case> {};

TEST_P(ClusterRows, EqualBruteForceOverClusterPairs) {
  const Case c = GetParam();
  const Params p = case_params(c, 5);
  const State s = make_initial_state(p);
  const Box box{p.cell.lx, p.cell.ly, p.cell.periodic};
  ClusterList cl;
  cl.cutoff = c.cutoff;
  build_clusters(s, box, cl, 2);
  constexpr int W = ClusterList::width;
  const int nc = cl.clusters();
  ASSERT_EQ(static_cast<int>(cl.offset.size()), nc + 1);
  // Boxes as build_clusters makes them: from the first bead, minimum image.
  std::vector<double> x0(nc), x1(nc), y0(nc), y1(nc);
  for (int k = 0; k < nc; ++k) {
    const int f = cl.order[k * W];
    x0[k] = x1[k] = s.x[f];
    y0[k] = y1[k] = s.y[f];
    for (int l = 1; l < W && cl.order[k * W + l] >= 0; ++l) {
      const int i = cl.order[k * W + l];
      double dx = s.x[i] - s.x[f], dy = s.y[i] - s.y[f];
      displacement(box, dx, dy);
      x0[k] = std::min(x0[k], s.x[f] + dx), x1[k] = std::max(x1[k], s.x[f] + dx);
      y0[k] = std::min(y0[k], s.y[f] + dy), y1[k] = std::max(y1[k], s.y[f] + dy);
    }
  }
  const double px = box.periodic ? box.lx : 0.0, py = box.periodic ? box.ly : 0.0, cut2 = c.cutoff * c.cutoff;
  double widest = 0.0;
  for (int i = 0; i < nc; ++i) {
    widest = std::max({widest, x1[i] - x0[i], y1[i] - y0[i]});
    std::vector<std::int32_t> want;
    for (int d = 0; d < nc; ++d) {
      const double g1 = gap1(x0[i], x1[i], x0[d], x1[d], px), g2 = gap1(y0[i], y1[i], y0[d], y1[d], py);
      if (g1 * g1 + g2 * g2 >= cut2) continue;
      for (int m = 0; m < W && cl.order[d * W + m] >= 0; ++m) {
        const int j = cl.order[d * W + m];
        const double b1 = gap1(x0[i], x1[i], s.x[j], s.x[j], px), b2 = gap1(y0[i], y1[i], s.y[j], s.y[j], py);
        if (b1 * b1 + b2 * b2 < cut2) want.push_back(d * W + m);
      }
    }
    const std::vector<std::int32_t> got(cl.jslot.begin() + cl.offset[i], cl.jslot.begin() + cl.offset[i + 1]);
    EXPECT_EQ(got, want) << "cluster " << i;
  }
  if (c.n * 1e-6 < 0.05 * c.lx * c.ly) {
    EXPECT_GT(widest, 2 * c.cutoff) << "the sparse case should stretch clusters";
  }
}

INSTANTIATE_TEST_SUITE_P(Cells, ClusterRows,
                         ::testing::Values(Case{60e-3, 60e-3, 2291, false, 10.5e-3},  // the main case
                                           Case{30e-3, 25e-3, 301, true, 10.5e-3}, Case{9e-3, 9e-3, 37, true, 4e-3},
                                           Case{100e-3, 100e-3, 60, false, 6e-3},  // sparse: stretched clusters
                                           Case{100e-3, 80e-3, 60, true, 6e-3},
                                           Case{150e-3, 150e-3, 9000, true, 3e-3}));

}  // namespace
