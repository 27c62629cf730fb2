// Neighbour lists: build_list against an independent brute force (images enumerated
// explicitly, not through displacement()), closed and periodic sides, beads at and beyond
// the periodic edges, tiny periodic boxes where the stencil wraps onto itself, full-list
// symmetry, thread independence, and the Verlet criterion along a run (no interacting pair
// ever missing from the lists the world uses).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "sim/physics/cluster.hpp"
#include "sim/physics/neighbour.hpp"
#include "sim/physics/reference.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

using test::Bead;
using test::make_world;
using Pairs = std::set<std::pair<int, int>>;

// Horizontal distance^2 with the nearest of the 3 x 3 images on periodic sides.
double rho2(const State& s, const Box& b, int i, int j) {
  double best = INFINITY;
  const int k = b.periodic ? 1 : 0;
  for (int ix = -k; ix <= k; ++ix)
    for (int iy = -k; iy <= k; ++iy) {
      const double dx = s.x[j] - s.x[i] + ix * b.lx, dy = s.y[j] - s.y[i] + iy * b.ly;
      best = std::min(best, dx * dx + dy * dy);
    }
  return best;
}

Pairs reference_pairs(const State& s, const Box& b, double cut) {
  Pairs out;
  for (int i = 0; i < static_cast<int>(s.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(s.size()); ++j)
      if (rho2(s, b, i, j) < cut * cut) out.emplace(i, j);
  return out;
}

// Unordered pairs of a list; for a full list also checks symmetry and no self pairs.
Pairs pairs_of(const NeighbourList& l, std::size_t n) {
  Pairs out;
  std::set<std::pair<int, int>> directed;
  EXPECT_EQ(l.offset.size(), n + 1);
  for (int i = 0; i < static_cast<int>(n); ++i)
    for (int k = l.offset[i]; k < l.offset[i + 1]; ++k) {
      const int j = l.index[k];
      EXPECT_NE(i, j);
      if (l.half) {
        EXPECT_GT(j, i);
      }
      EXPECT_TRUE(directed.emplace(i, j).second) << "duplicate " << i << " " << j;
      out.emplace(std::min(i, j), std::max(i, j));
    }
  if (!l.half) {
    for (const auto& [i, j] : directed) EXPECT_TRUE(directed.count({j, i})) << i << " " << j;
    EXPECT_EQ(directed.size(), 2 * out.size());
  } else {
    EXPECT_EQ(directed.size(), out.size());
  }
  return out;
}

// Unordered bead pairs the dipole kernel evaluates: every (i, j) with i in a cluster and j
// one of the j-slots listed for that cluster (either direction counts: the force on each
// bead needs its own direction, checked in WorldListsNeverMissAnInteractingPair); also
// checks that the layout holds every bead exactly once.
Pairs cluster_pairs(const ClusterList& l, std::size_t n, std::set<std::pair<int, int>>* directed = nullptr) {
  constexpr int W = ClusterList::width;
  std::vector<int> seen(n, 0);
  for (const int i : l.order)
    if (i >= 0) ++seen[i];
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "bead " << i << " in the layout";
  Pairs out;
  for (int c = 0; c < l.clusters(); ++c)
    for (int q = l.offset[c]; q < l.offset[c + 1]; ++q) {
      const int j = l.order[l.jslot[q]];
      for (int a = 0; a < W; ++a) {
        const int i = l.order[c * W + a];
        if (i < 0 || j < 0 || i == j) continue;
        out.emplace(std::min(i, j), std::max(i, j));
        if (directed) directed->emplace(i, j);  // j acts on i
      }
    }
  return out;
}

State random_state(std::size_t n, double lx, double ly, std::uint64_t seed, double margin = 0.0) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> ux(-margin, lx + margin), uy(-margin, ly + margin), uz(0.6e-3, 1.3e-3);
  State s;
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = ux(gen);
    s.y[i] = uy(gen);
    s.z[i] = uz(gen);
  }
  return s;
}

void check_all(const State& s, const Box& b, double cut) {
  const Pairs want = reference_pairs(s, b, cut);
  // The library's own brute force.
  const auto bf = reference::brute_force_pairs(s, b, cut);
  EXPECT_EQ(Pairs(bf.begin(), bf.end()), want);
  EXPECT_TRUE(std::is_sorted(bf.begin(), bf.end()));
  for (const bool half : {true, false})
    for (const int threads : {1, 2}) {
      NeighbourList l;
      l.cutoff = cut;
      l.half = half;
      build_list(s, b, l, threads);
      EXPECT_EQ(pairs_of(l, s.size()), want) << "half " << half << " threads " << threads;
      // The same list filtered out of a longer-ranged one (the contact list from the near list).
      NeighbourList wide, f;
      wide.cutoff = 1.7 * cut;
      wide.half = f.half = half;
      f.cutoff = cut;
      build_list(s, b, wide, threads);
      filter_list(s, b, wide, f, threads);
      EXPECT_EQ(pairs_of(f, s.size()), want) << "filtered, half " << half << " threads " << threads;
      EXPECT_LE(f.pairs(), wide.pairs());
      // Both in one grid search (World's rebuild): the same two lists, entry for entry.
      NeighbourList wide2, f2;
      wide2.cutoff = wide.cutoff;
      f2.cutoff = cut;
      wide2.half = f2.half = half;
      build_list(s, b, wide2, threads, &f2);
      EXPECT_EQ(wide2.offset, wide.offset);
      EXPECT_EQ(wide2.index, wide.index);
      EXPECT_EQ(f2.offset, f.offset) << "inner, half " << half << " threads " << threads;
      EXPECT_EQ(f2.index, f.index) << "inner, half " << half << " threads " << threads;
    }
  // The dipole kernel's cluster layout must cover every pair within range.
  ClusterList cl;
  cl.cutoff = cut;
  build_clusters(s, b, cl);
  std::set<std::pair<int, int>> covered;
  cluster_pairs(cl, s.size(), &covered);
  int missing = 0;
  for (const auto& [i, j] : want) missing += !covered.count({i, j}) + !covered.count({j, i});
  EXPECT_EQ(missing, 0) << "cluster layout misses " << missing << " of " << want.size() << " pairs";
}

TEST(Neighbour, ClosedBoxMatchesBruteForce) {
  for (const double cut : {1.3e-3, 3e-3, 10.3e-3})
    check_all(random_state(400, 20e-3, 15e-3, 1), Box{20e-3, 15e-3, false}, cut);
}

TEST(Neighbour, PeriodicBoxMatchesBruteForce) {
  for (const double cut : {1.3e-3, 3e-3, 7.3e-3})
    check_all(random_state(400, 20e-3, 15e-3, 2), Box{20e-3, 15e-3, true}, cut);
}

TEST(Neighbour, BeadsOnAndAcrossThePeriodicEdges) {
  // Positions exactly at 0, just below L, and slightly outside [0, L) (as between rebuilds).
  const double L = 10e-3;
  State s = random_state(150, L, L, 3, 0.4e-3);
  const double edge[] = {0.0, std::nextafter(L, 0.0), -1e-18, L, L + 1e-18, 1e-3, -0.3e-3, L + 0.3e-3};
  for (int k = 0; k < 8; ++k) {
    s.x[k] = edge[k];
    s.y[k] = edge[7 - k];
  }
  check_all(s, Box{L, L, true}, 1.3e-3);
  check_all(s, Box{L, L, true}, 3.1e-3);
}

TEST(Neighbour, TinyPeriodicBoxWhereTheStencilWraps) {
  // Bins of cutoff/2 with reach 2: in boxes of a few cutoffs the stencil wraps onto itself.
  for (const double L : {2.6e-3, 3.0e-3, 4.1e-3, 5.5e-3}) {
    check_all(random_state(40, L, 0.9 * L, 4), Box{L, 0.9 * L, true}, 1.3e-3);
  }
  // Box smaller than the cutoff itself: every pair is a neighbour through its nearest image.
  const State s = random_state(12, 1.2e-3, 1.1e-3, 5);
  check_all(s, Box{1.2e-3, 1.1e-3, true}, 1.3e-3);
  EXPECT_EQ(reference_pairs(s, Box{1.2e-3, 1.1e-3, true}, 1.3e-3).size(), 12u * 11u / 2u);
}

TEST(Neighbour, ClosedBoxWithBeadsAtTheWalls) {
  const double L = 6e-3;
  State s = random_state(60, L, L, 6);
  s.x[0] = 0.0;
  s.x[1] = L;
  s.y[2] = 0.0;
  s.y[3] = L;
  s.x[4] = -0.2e-3;
  s.y[5] = L + 0.2e-3;
  check_all(s, Box{L, L, false}, 1.3e-3);
  check_all(s, Box{L, L, false}, 2.5e-3);
}

TEST(Neighbour, RowsHoldEachNeighbourOnceInBinThenIndexOrder) {
  // neighbour.hpp: rows are ordered by grid bin, then by increasing index within a bin;
  // in particular no neighbour appears twice, even when a small periodic box wraps the stencil.
  const State s = random_state(300, 20e-3, 20e-3, 8);
  for (const double cut : {3e-3, 9e-3}) {
    NeighbourList l;
    l.cutoff = cut;
    l.half = false;
    build_list(s, Box{20e-3, 20e-3, true}, l, 1);
    int dup = 0, runs = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      std::vector<std::int32_t> row(l.index.begin() + l.offset[i], l.index.begin() + l.offset[i + 1]);
      for (std::size_t k = 1; k < row.size(); ++k) runs += row[k] < row[k - 1];  // a new bin starts
      std::sort(row.begin(), row.end());
      dup += std::adjacent_find(row.begin(), row.end()) != row.end();
    }
    EXPECT_EQ(dup, 0) << "cutoff " << cut;
    // Increasing runs: at most one per stencil bin (5 x 5 bins of >= cutoff/2).
    EXPECT_LE(runs, static_cast<int>(s.size()) * 25) << "cutoff " << cut;
  }
}

TEST(Neighbour, FilterAndInnerListRefuseAWiderOrDifferentlyHalvedList) {
  const State s = random_state(50, 10e-3, 10e-3, 4);
  const Box b{10e-3, 10e-3, false};
  NeighbourList from, l;
  from.cutoff = 2e-3;
  from.half = l.half = false;
  build_list(s, b, from);
  l.cutoff = 3e-3;
  EXPECT_THROW(filter_list(s, b, from, l), std::invalid_argument);
  l.cutoff = 1e-3;
  l.half = true;
  EXPECT_THROW(filter_list(s, b, from, l), std::invalid_argument);
  // The same rules for an inner list built in the same search.
  EXPECT_THROW(build_list(s, b, from, 1, &l), std::invalid_argument);
  l.half = false;
  l.cutoff = 3e-3;
  EXPECT_THROW(build_list(s, b, from, 1, &l), std::invalid_argument);
}

TEST(Neighbour, ListsAreThreadIndependentBitForBit) {
  const State s = random_state(1000, 30e-3, 30e-3, 9);
  for (const bool per : {false, true}) {
    NeighbourList a, b;
    a.cutoff = b.cutoff = 10.3e-3;
    a.half = b.half = false;
    build_list(s, Box{30e-3, 30e-3, per}, a, 1);
    build_list(s, Box{30e-3, 30e-3, per}, b, 2);
    EXPECT_EQ(a.offset, b.offset);
    EXPECT_EQ(a.index, b.index);
  }
}

TEST(Neighbour, NeedsRebuildAndReference) {
  State s = random_state(10, 10e-3, 10e-3, 10, 1e-3);
  const Box b{10e-3, 10e-3, true};
  set_reference(s, b);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_GE(s.x[i], 0.0);
    EXPECT_LT(s.x[i], b.lx);
    EXPECT_GE(s.y[i], 0.0);
    EXPECT_LT(s.y[i], b.ly);
    EXPECT_EQ(s.ref_x[i], s.x[i]);
  }
  const double skin = 0.3e-3;
  EXPECT_FALSE(needs_rebuild(s, skin));
  s.x[3] += 0.149e-3;
  EXPECT_FALSE(needs_rebuild(s, skin));
  s.y[3] += 0.03e-3;  // now sqrt(0.149^2 + 0.03^2) = 0.152 mm > skin / 2
  EXPECT_TRUE(needs_rebuild(s, skin));
  s.x[3] = s.ref_x[3];
  s.y[3] = s.ref_y[3];
  s.z[3] += 1e-3;  // vertical motion never forces a rebuild
  EXPECT_FALSE(needs_rebuild(s, skin));
}

TEST(Neighbour, WorldListsNeverMissAnInteractingPair) {
  // A hot gas with the field on, 1500 steps; every step, every pair closer than a (contact)
  // and r_c (dipole) must be in the world's current lists.  Small skin forces many rebuilds.
  for (const bool per : {true, false}) {
    Params p;
    p.cell.periodic = per;
    p.cell.lx = 12e-3;
    p.cell.ly = 10e-3;
    p.magnetic.cutoff = 4e-3;
    p.neighbour.skin = 0.1e-3;
    p.field.points = {{0.0, 0.01}};
    p.run.threads = 1;
    std::mt19937_64 gen(12);
    std::normal_distribution<double> v(0.0, 0.12);
    std::vector<Bead> beads;
    for (int iy = 0; iy < 7; ++iy)
      for (int ix = 0; ix < 8; ++ix)
        beads.push_back(Bead{(ix + 0.5) * p.cell.lx / 8, (iy + 0.5) * p.cell.ly / 7, 0.9e-3 + 0.3e-3 * ((ix + iy) % 2),
                             v(gen), v(gen), v(gen)});
    World w = make_world(p, beads);
    long checked_contacts = 0;
    for (int k = 0; k < 1500; ++k) {
      const StepStatus st = w.step();
      ASSERT_TRUE(st.ok()) << st.message;
      const State& s = w.internal_state();  // the lists' bead order (neighbour.sort)
      const Pairs cl = pairs_of(w.contact_list(), s.size());
      std::set<std::pair<int, int>> ml;  // (i, j): the kernel adds j's force to i
      cluster_pairs(w.magnetic_clusters(), s.size(), &ml);
      for (int i = 0; i < static_cast<int>(s.size()); ++i)
        for (int j = i + 1; j < static_cast<int>(s.size()); ++j) {
          const double dz = s.z[j] - s.z[i];
          const double r2 = rho2(s, w.box(), i, j) + dz * dz;
          const double a = p.bead.diameter, rc = p.magnetic.cutoff;
          if (r2 < a * a) {
            ++checked_contacts;
            ASSERT_TRUE(cl.count({i, j})) << "contact " << i << " " << j << " missing at step " << k;
          }
          if (r2 < rc * rc) {
            ASSERT_TRUE(ml.count({i, j})) << "dipole force of " << j << " on " << i << " missing at step " << k;
            ASSERT_TRUE(ml.count({j, i})) << "dipole force of " << i << " on " << j << " missing at step " << k;
          }
        }
    }
    EXPECT_GT(w.rebuilds(), 20);
    EXPECT_GT(checked_contacts, 50);
  }
}

}  // namespace
}  // namespace magbeads::sim
