// The cluster-pair dipole sum against the plain Verlet-list sum (the reference
// implementation of Eq. 2 over neighbour lists), on closed and periodic cells.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/cluster.hpp"
#include "sim/forces.hpp"
#include "sim/init.hpp"

using namespace magbeads::sim;

namespace {

struct Case {
  double lx, ly;
  int n;
  bool periodic;
  double cutoff;
};

class ClusterVsVerlet : public ::testing::TestWithParam<Case> {};

TEST_P(ClusterVsVerlet, SameForcesAndEnergy) {
  const Case c = GetParam();
  Params p;
  p.cell.lx = c.lx;
  p.cell.ly = c.ly;
  p.cell.periodic = c.periodic;
  p.init.n = c.n;
  p.magnetic.cutoff = c.cutoff;
  p.run.seed = 11;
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
  add_dipole_forces(ctx, law, full, a);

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
  const double ua = dipole_energy(ctx, law, full, s);
  const double ub = dipole_energy_clustered(ctx, law, cl, s);
  EXPECT_NEAR(ua, ub, 1e-11 * std::abs(ua));

  // Every bead appears exactly once in the cluster order.
  std::vector<int> seen(s.size(), 0);
  for (const int i : cl.order)
    if (i >= 0) ++seen[i];
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(seen[i], 1);
}

INSTANTIATE_TEST_SUITE_P(Cells, ClusterVsVerlet,
                         ::testing::Values(Case{20e-3, 20e-3, 150, false, 10e-3},
                                           Case{20e-3, 20e-3, 150, true, 8e-3},
                                           Case{30e-3, 25e-3, 301, true, 10e-3},
                                           Case{60e-3, 60e-3, 2291, false, 10e-3},
                                           Case{9e-3, 9e-3, 37, true, 4e-3}));

}  // namespace
