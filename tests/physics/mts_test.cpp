// Multiple time stepping of the dipole sum (magnetic.far_every > 1): the
// split of Eq. 2 into a near and a far part (DipoleSplit), the far kernel of the
// cluster layout and the near pass that shares the contact list, and the World's
// impulse scheme (restart bit for bit in the middle of a block, same bits for every
// thread count), and the far list's own skin (neighbour.far_skin).  Energy conservation of
// the scheme is in energy_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/near.hpp"
#include "sim/physics/reference.hpp"
#include "sim/physics/world.hpp"
#include "tests/world_test_util.hpp"

using namespace magbeads::sim;

namespace {

const DipoleSplit kSplit = DipoleSplit::make(1.5e-3, 0.3e-3);

DipoleLaw law300G(double rc = 10e-3) {
  Params p;
  return DipoleLaw::make(0.03, derive(p).moment_per_tesla, rc);
}

// Near + far is Eq. 2 exactly (to rounding), and the near force is minus the gradient of
// U S(r) (central differences), for pairs inside, across and beyond the switching region.
TEST(DipoleSplit, PartsSumToEq2AndNearIsAGradient) {
  const DipoleLaw law = law300G();
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> r(0.9e-3, 2.2e-3), ang(0.0, 2.0 * constants::pi), dzs(-0.8e-3, 0.8e-3);
  int in_switch = 0;
  for (int k = 0; k < 2000; ++k) {
    const double rho = r(gen), phi = ang(gen), dz = dzs(gen);
    const double dx = rho * std::cos(phi), dy = rho * std::sin(phi), r2 = dx * dx + dy * dy + dz * dz;
    double fx, fy, fz, nx, ny, nz, gx, gy, gz;
    law.force(dx, dy, dz, r2, fx, fy, fz);
    split_dipole_force<false>(law, kSplit, dx, dy, dz, r2, nx, ny, nz);
    split_dipole_force<true>(law, kSplit, dx, dy, dz, r2, gx, gy, gz);
    const double scale = std::hypot(fx, fy, fz);
    EXPECT_NEAR(nx + gx, fx, 1e-13 * scale);
    EXPECT_NEAR(ny + gy, fy, 1e-13 * scale);
    EXPECT_NEAR(nz + gz, fz, 1e-13 * scale);
    const double rr = std::sqrt(r2);
    if (rr > kSplit.r_in && rr < kSplit.r_out) ++in_switch;
    // U_near(r_j - r_i) = U S; the force on j is -dU_near/d(r_j).
    auto unear = [&](double ax, double ay, double az) {
      const double q2 = ax * ax + ay * ay + az * az;
      double S, dS;
      kSplit.at(std::sqrt(q2), S, dS);
      return law.energy(az, q2) * S;
    };
    const double h = 1e-9;
    const double ex = -(unear(dx + h, dy, dz) - unear(dx - h, dy, dz)) / (2 * h);
    const double ey = -(unear(dx, dy + h, dz) - unear(dx, dy - h, dz)) / (2 * h);
    const double ez = -(unear(dx, dy, dz + h) - unear(dx, dy, dz - h)) / (2 * h);
    EXPECT_NEAR(nx, ex, 1e-6 * scale + 1e-12);
    EXPECT_NEAR(ny, ey, 1e-6 * scale + 1e-12);
    EXPECT_NEAR(nz, ez, 1e-6 * scale + 1e-12);
  }
  EXPECT_GT(in_switch, 200);  // the switching region was exercised
  // Wholly near below r_s - w, wholly far beyond r_s.
  double fx, fy, fz, gx, gy, gz;
  law.force(1.1e-3, 0.0, 0.2e-3, 1.1e-3 * 1.1e-3 + 0.04e-6, fx, fy, fz);
  split_dipole_force<true>(law, kSplit, 1.1e-3, 0.0, 0.2e-3, 1.1e-3 * 1.1e-3 + 0.04e-6, gx, gy, gz);
  EXPECT_EQ(gx, 0.0);
  EXPECT_EQ(gz, 0.0);
  split_dipole_force<false>(law, kSplit, 1.6e-3, 0.0, 0.0, 1.6e-3 * 1.6e-3, gx, gy, gz);
  EXPECT_EQ(gx, 0.0);
}

// The far kernel of the cluster layout and the near pass through the contact list add up to
// the cluster kernel's full sum, and the near cluster kernel agrees with that near pass, on
// closed and periodic cells.
class SplitKernels : public ::testing::TestWithParam<bool> {};

TEST_P(SplitKernels, NearPassPlusFarKernelIsTheFullSum) {
  Params p;
  p.cell.periodic = GetParam();
  p.cell.lx = p.cell.ly = 30e-3;
  p.init.n = 573;
  p.run.seed = 4;
  p.magnetic.far_every = 10;
  State s = make_initial_state(p);
  s.ffx.assign(s.size(), 0.0);
  s.ffy.assign(s.size(), 0.0);
  s.ffz.assign(s.size(), 0.0);
  const Derived d = derive(p);
  ForceContext ctx{&p, &d, Box{p.cell.lx, p.cell.ly, p.cell.periodic}, 2};
  const DipoleLaw law = law300G(p.magnetic.cutoff);
  const double skin = 0.5e-3;

  ClusterList cl;
  cl.cutoff = p.magnetic.cutoff + skin;
  build_clusters(s, ctx.box, cl);
  State full = s;
  add_dipole_forces_clustered(ctx, law, cl, full);
  State far = s;
  add_far_dipole_forces_clustered(ctx, law, kSplit, cl, far);

  NeighbourList nl;
  nl.half = false;
  nl.cutoff = kSplit.r_out + skin;
  build_list(s, ctx.box, nl, 2);
  // Contacts alone, and contacts with the near dipoles: the difference is the near part.
  State c0 = s, c1 = s;
  Tally t0, t1;
  t0.reset(s.size());
  t1.reset(s.size());
  reference::add_contact_forces(ctx, nl, c0, t0);
  reference::add_contact_and_near_dipole_forces(ctx, nl, law, kSplit, c1, t1);

  double fmax = 0.0, near_max = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmax = std::max(fmax, std::hypot(full.fx[i], full.fy[i], full.fz[i]));
    near_max = std::max(near_max, std::abs(c1.fz[i] - c0.fz[i]));
  }
  ASSERT_GT(near_max, 0.01 * fmax);  // the near part is not empty
  // The near list kernel (what World runs: AVX-512 gathers) against the near pass of the
  // plain pair loop, on 1 and 2 threads.
  State nc = s, nc2 = s;
  add_near_dipole_forces_listed(ctx, law, kSplit, nl, nc);
  ForceContext ctx1 = ctx;  // ctx has 2 threads
  ctx1.threads = 1;
  add_near_dipole_forces_listed(ctx1, law, kSplit, nl, nc2);
  EXPECT_EQ(nc.fx, nc2.fx);
  EXPECT_EQ(nc.fz, nc2.fz);
  // Laid out in the clusters' Morton order (what World runs): the same bits.
  NearLayout lay;
  build_near_layout(nl, cl.order, lay);
  State nlay = s;
  add_near_dipole_forces_listed(ctx, law, kSplit, lay, nlay);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(test::same_bits(nlay.fx[i], nc.fx[i]) && test::same_bits(nlay.fy[i], nc.fy[i]) &&
                test::same_bits(nlay.fz[i], nc.fz[i]))
        << "bead " << i;
  }
  EXPECT_THROW(build_near_layout(nl, std::vector<std::int32_t>(3, 0), lay), std::invalid_argument);
  // Single precision (magnetic.precision: single): within 1e-5 of the largest near force, and
  // not the double result (it really runs in float).
  State ns = s;
  add_near_dipole_forces_listed(ctx, law, kSplit, nl, ns, true);
  double dmax = 0.0, nmax = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    dmax =
        std::max({dmax, std::abs(ns.fx[i] - nc.fx[i]), std::abs(ns.fy[i] - nc.fy[i]), std::abs(ns.fz[i] - nc.fz[i])});
    nmax = std::max({nmax, std::abs(nc.fx[i] - s.fx[i]), std::abs(nc.fy[i] - s.fy[i]), std::abs(nc.fz[i] - s.fz[i])});
  }
  EXPECT_LT(dmax, 1e-5 * nmax);
  EXPECT_GT(dmax, 1e-12 * nmax);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(nc.fx[i] - s.fx[i], c1.fx[i] - c0.fx[i], 1e-11 * fmax) << "bead " << i;
    EXPECT_NEAR(nc.fy[i] - s.fy[i], c1.fy[i] - c0.fy[i], 1e-11 * fmax) << "bead " << i;
    EXPECT_NEAR(nc.fz[i] - s.fz[i], c1.fz[i] - c0.fz[i], 1e-11 * fmax) << "bead " << i;
  }
  // The far part in single precision (magnetic.far_precision: single): within 1e-5 of the
  // largest far force, the same bits on 1 and 2 threads, and (where the AVX-512 kernel exists)
  // not the double result.
  State fs = s, fs1 = s;
  add_far_dipole_forces_clustered(ctx, law, kSplit, cl, fs, true);
  add_far_dipole_forces_clustered(ctx1, law, kSplit, cl, fs1, true);
  EXPECT_EQ(fs.ffx, fs1.ffx);
  EXPECT_EQ(fs.ffz, fs1.ffz);
  double fdmax = 0.0, ffmax = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    fdmax = std::max(
        {fdmax, std::abs(fs.ffx[i] - far.ffx[i]), std::abs(fs.ffy[i] - far.ffy[i]), std::abs(fs.ffz[i] - far.ffz[i])});
    ffmax = std::max({ffmax, std::abs(far.ffx[i]), std::abs(far.ffy[i]), std::abs(far.ffz[i])});
  }
  EXPECT_LT(fdmax, 1e-5 * ffmax);
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  EXPECT_GT(fdmax, 1e-12 * ffmax);
#endif
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(c1.fx[i] - c0.fx[i] + far.ffx[i], full.fx[i], 1e-11 * fmax) << "bead " << i;
    EXPECT_NEAR(c1.fy[i] - c0.fy[i] + far.ffy[i], full.fy[i], 1e-11 * fmax) << "bead " << i;
    EXPECT_NEAR(c1.fz[i] - c0.fz[i] + far.ffz[i], full.fz[i], 1e-11 * fmax) << "bead " << i;
    EXPECT_EQ(far.fx[i], s.fx[i]);  // the far kernel writes only ff*
  }
}

INSTANTIATE_TEST_SUITE_P(Sides, SplitKernels, ::testing::Values(false, true));

Params mts_params() {
  Params p;
  p.cell.lx = p.cell.ly = 20e-3;
  p.init.n = 254;
  p.field.points = {{0.0, 0.0}, {0.02, 0.03}};
  p.magnetic.far_every = 7;
  p.run.seed = 9;
  p.run.threads = 1;
  return p;
}

// A World built from a running World's State in the middle of a k-step block continues
// bit for bit (the far forces of the block start travel in the State).
TEST(MultipleTimeStepping, RestartInTheMiddleOfABlockIsBitIdentical) {
  const Params p = mts_params();
  World a(p, make_initial_state(p));
  ASSERT_TRUE(a.advance(1003).ok());  // 1003 = 143 * 7 + 2: mid-block
  World b(p, a.state());
  ASSERT_TRUE(a.advance(1500).ok());
  ASSERT_TRUE(b.advance(1500).ok());
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
}

// The same with the near part as an impulse too (near_every = 4 inside far blocks of 8),
// restarted in the middle of both blocks; and a State without near forces (as a version-2
// checkpoint gives) at a near-block boundary continues bit for bit: they are evaluated there.
TEST(MultipleTimeStepping, NearImpulseRestartsBitIdentically) {
  Params p = mts_params();
  p.magnetic.far_every = 8;
  p.magnetic.near_every = 4;
  ASSERT_EQ(derive(p).near_every, 4);
  World a(p, make_initial_state(p));
  ASSERT_TRUE(a.advance(1003).ok());  // 1003 = 125 * 8 + 3: mid-block for both levels
  World b(p, a.state());
  ASSERT_TRUE(a.advance(5).ok());  // 1008: a boundary of both
  ASSERT_TRUE(b.advance(5).ok());
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
  State old = a.state();
  old.nfx.clear();
  old.nfy.clear();
  old.nfz.clear();
  World c(p, old);
  EXPECT_EQ(state_hash(c.state()), state_hash(a.state()));
  ASSERT_TRUE(a.advance(1500).ok());
  ASSERT_TRUE(b.advance(1500).ok());
  ASSERT_TRUE(c.advance(1500).ok());
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
  EXPECT_EQ(state_hash(a.state()), state_hash(c.state()));
  // The near forces do travel separately: f* excludes them.
  double nmax = 0.0;
  for (std::size_t i = 0; i < a.state().size(); ++i) nmax = std::max(nmax, std::abs(a.state().nfz[i]));
  EXPECT_GT(nmax, 0.0);
}

// magnetic.near_every = 0 (auto): 4, or the largest divisor of far_every below it; 1 without
// the split or the field.
TEST(MultipleTimeStepping, NearEveryAutoDividesTheFarBlock) {
  Params p = mts_params();
  const std::vector<std::pair<int, int>> cases{{20, 4}, {10, 2}, {12, 4}, {9, 3}, {7, 1}, {1, 1}};
  for (const auto& [k, m] : cases) {
    p.magnetic.far_every = k;
    EXPECT_EQ(derive(p).near_every, m) << "far_every " << k;
  }
  p.magnetic.far_every = 20;
  p.magnetic.near_every = 5;
  EXPECT_EQ(derive(p).near_every, 5);
  p.field.points = {{0.0, 0.0}};
  EXPECT_EQ(derive(p).near_every, 1);
}

TEST(MultipleTimeStepping, ThreadCountDoesNotChangeTheBits) {
  Params p = mts_params();
  p.magnetic.far_every = 8;  // near part every 4 steps (auto)
  World one(p, make_initial_state(p));
  p.run.threads = 2;
  World two(p, make_initial_state(p));
  ASSERT_TRUE(one.advance(1500).ok());
  ASSERT_TRUE(two.advance(1500).ok());
  EXPECT_EQ(state_hash(one.state()), state_hash(two.state()));
}

// Without contacts the motion is smooth, and r-RESPA is a second-order scheme: three
// mutually repelling beads (pairs starting inside, across and beyond the switching region)
// follow the every-step trajectory with an error that shrinks as (k dt)^2, so halving k
// divides it by about four.  A first-order mistake (a far kick of k dt instead of k dt / 2,
// or a missing opening half) gives a ratio near two and a far larger error.
double three_bead_error(int far_every, int near_every = 1) {
  Params p = test::isolated_params();
  p.field.points = {{0.0, 0.03}};
  p.cell.h = 20e-3;
  p.magnetic.cutoff = 25e-3;
  const double z = 10e-3;
  const std::vector<test::Bead> beads{{30e-3, 30e-3, z}, {31.35e-3, 30e-3, z}, {30.5e-3, 32.3e-3, z + 0.3e-3}};
  World ref = test::make_world(p, beads);
  p.magnetic.far_every = far_every;
  p.magnetic.near_every = near_every;
  World mts = test::make_world(p, beads);
  const int steps = 2000;  // 20 ms: the beads move apart by about a
  EXPECT_TRUE(ref.advance(steps).ok());
  EXPECT_TRUE(mts.advance(steps).ok());
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < beads.size(); ++i) {
    worst = std::max(worst, std::hypot(ref.state().x[i] - mts.state().x[i], ref.state().y[i] - mts.state().y[i],
                                       ref.state().z[i] - mts.state().z[i]));
    moved = std::max(moved, std::hypot(ref.state().x[i] - beads[i].x, ref.state().y[i] - beads[i].y));
  }
  EXPECT_GT(moved, 0.3e-3);  // the dipoles did push the beads apart
  return worst;
}

TEST(MultipleTimeStepping, SecondOrderInTheBlockLength) {
  const double e20 = three_bead_error(10), e10 = three_bead_error(5);  // named by ratio: e(2k), e(k)
  std::printf("position error after 20 ms: k = 10: %.3e a, k = 5: %.3e a, ratio %.2f\n", e20 / 1e-3, e10 / 1e-3,
              e20 / e10);
  EXPECT_LT(e20, 2e-3 * 1e-3);  // k = 10: below a/500 (1e-6 a when no pair sits in the switching region)
  EXPECT_GT(e20 / e10, 3.0);
  EXPECT_LT(e20 / e10, 5.5);
}

// The near part as an impulse too (near_every = far_every = k: every dipole force enters
// every k steps) is second order as well, and does reach the trajectory: its error differs
// from that of the near part every step at the same k (here it is smaller: without a split
// the switch S(r), whose derivative is steep across [r_s - w, r_s], never enters).
TEST(MultipleTimeStepping, NearImpulseIsSecondOrderToo) {
  const double e20 = three_bead_error(10, 10), e10 = three_bead_error(5, 5), near_every_step = three_bead_error(10, 1);
  std::printf(
      "position error after 20 ms, all dipole forces every k steps: k = 10: %.3e a, k = 5: %.3e a, ratio %.2f;"
      " near part every step, k = 10: %.3e a\n",
      e20 / 1e-3, e10 / 1e-3, e20 / e10, near_every_step / 1e-3);
  EXPECT_LT(e20, 1e-2 * 1e-3);
  EXPECT_GT(e20 / e10, 3.0);
  EXPECT_LT(e20 / e10, 5.5);
  EXPECT_GT(std::abs(e20 - near_every_step), 0.05 * near_every_step);
}

// The far list's own skin (neighbour.far_skin, 1.2 mm here): a hot pack (beads crossing half
// the far skin in a few hundred steps), far part every 8 steps in double, no tail.
Params far_skin_params() {
  Params p = mts_params();
  p.magnetic.far_every = 8;
  p.magnetic.far_precision = MagneticParams::Precision::double_;
  p.magnetic.tail = MagneticParams::Tail::none;
  p.neighbour.far_skin = 1.2e-3;
  return p;
}

State hot_state(const Params& p) {
  State s = make_initial_state(p);
  std::mt19937 gen(11);
  std::normal_distribution<double> v(0.0, 0.15);  // [m/s]: 0.6 mm in ~400 steps
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = v(gen);
    s.vy[i] = v(gen);
  }
  return s;
}

// The far forces of the run, from the list with its own skin, are those of a list built where
// the beads stand, at every far evaluation; the far list is rebuilt, and less often than the
// contact and near lists.
TEST(FarSkin, FarForcesAreAFreshListsAtEveryFarEvaluation) {
  const Params p = far_skin_params();
  ASSERT_EQ(derive(p).far_skin, 1.2e-3);
  World w(p, hot_state(p));
  const Derived d = derive(p);
  const DipoleSplit split = DipoleSplit::make(p.magnetic.near_cutoff, p.magnetic.switch_width);
  const std::int64_t r0 = w.rebuilds(), f0 = w.far_rebuilds();
  double worst = 0.0;
  int checked = 0;
  for (int block = 0; block < 150; ++block) {
    const StepStatus st = w.advance(8);  // to a far evaluation (the step count a multiple of 8)
    ASSERT_TRUE(st.ok()) << st.message;
    const State& s = w.state();
    ClusterList fresh;
    fresh.cutoff = p.magnetic.cutoff;
    build_clusters(s, w.box(), fresh);
    State f = s;
    std::fill(f.ffx.begin(), f.ffx.end(), 0.0);
    std::fill(f.ffy.begin(), f.ffy.end(), 0.0);
    std::fill(f.ffz.begin(), f.ffz.end(), 0.0);
    const DipoleLaw law = DipoleLaw::make(p.field.at(s.t), d.moment_per_tesla, p.magnetic.cutoff);
    add_far_dipole_forces_clustered(ForceContext{&p, &d, w.box(), 1}, law, split, fresh, f);
    double fmax = 0.0, dmax = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      fmax = std::max({fmax, std::abs(f.ffx[i]), std::abs(f.ffy[i]), std::abs(f.ffz[i])});
      dmax =
          std::max({dmax, std::abs(s.ffx[i] - f.ffx[i]), std::abs(s.ffy[i] - f.ffy[i]), std::abs(s.ffz[i] - f.ffz[i])});
    }
    if (fmax > 0.0) {
      worst = std::max(worst, dmax / fmax);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 1e-12) << "a far pair within r_c was missing from the list";
  const std::int64_t far = w.far_rebuilds() - f0, all = w.rebuilds() - r0;
  EXPECT_GE(far, 2) << "the far skin was never crossed: the test does not test the check";
  EXPECT_LT(2 * far, all) << "the far list should be rebuilt far less often than the others";
}

// Without the split (magnetic.far_every = 1, the paper's numerics) the dipole list has no skin
// of its own and is rebuilt with the contact list at every rebuild: after many rebuilds every
// pair within r_c at the beads' current positions is still in it (a rebuild that skipped it
// lost pairs as beads crossed the skin).
TEST(FarSkin, WithoutTheSplitTheDipoleListIsRebuiltWithTheOthers) {
  Params p = far_skin_params();
  p.magnetic.far_every = 1;
  p.magnetic.near_every = 1;
  World w(p, hot_state(p));
  const std::int64_t r0 = w.rebuilds(), f0 = w.far_rebuilds();
  int missing = 0, pairs = 0;
  for (int block = 0; block < 12; ++block) {
    ASSERT_TRUE(w.advance(100).ok());
    const State& s = w.internal_state();  // the list's bead order (neighbour.sort)
    const ClusterList& cl = w.magnetic_clusters();
    const int n = static_cast<int>(s.size());
    for (int i = 0; i < n; ++i) {
      const int c = cl.slot[i] / ClusterList::width;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i], dz = s.z[j] - s.z[i];
        if (dx * dx + dy * dy + dz * dz >= p.magnetic.cutoff * p.magnetic.cutoff) continue;
        ++pairs;
        const auto b = cl.jslot.begin() + cl.offset[c], e = cl.jslot.begin() + cl.offset[c + 1];
        missing += !std::binary_search(b, e, cl.slot[j]);
      }
    }
  }
  EXPECT_GT(pairs, 1000);
  EXPECT_EQ(missing, 0) << "pairs within r_c missing from the dipole list";
  EXPECT_GE(w.rebuilds() - r0, 3) << "no bead crossed the skin: the test does not test the rebuilds";
  EXPECT_EQ(w.far_rebuilds() - f0, w.rebuilds() - r0);
}

// The same run with the far list rebuilt with the others (far_skin = skin) gives the same
// far forces to rounding, and a restart (a World from the State, and from its checkpoint) made
// where the far list is older than the others continues bit for bit.
TEST(FarSkin, RestartWithAnOlderFarListIsBitIdentical) {
  const Params p = far_skin_params();
  World a(p, hot_state(p));
  bool older = false;
  for (int k = 0; k < 400 && !older; ++k) {
    ASSERT_TRUE(a.advance(3).ok());
    older = a.state().far_ref_x != a.state().ref_x;
  }
  ASSERT_TRUE(older) << "never found the far list older than the near lists";
  World b(p, a.state());
  State from_file;
  RunCursor cursor;
  decode_checkpoint(encode_checkpoint(a.state(), RunCursor{}), "test.ckpt", from_file, cursor);
  World c(p, from_file);
  ASSERT_TRUE(a.advance(1200).ok());
  ASSERT_TRUE(b.advance(1200).ok());
  ASSERT_TRUE(c.advance(1200).ok());
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
  EXPECT_EQ(state_hash(a.state()), state_hash(c.state()));
}

// energies() between far evaluations, when a bead has left the far skin, takes a list built
// where the beads stand: the dipolar energy of every pair within r_c.  (In a run the far list
// is rebuilt at the next far evaluation; here beads are moved by hand, 4 mm, without refresh.)
TEST(FarSkin, EnergyWithABeadOutsideTheFarSkinCountsEveryPair) {
  const Params p = far_skin_params();
  World w(p, hot_state(p));
  ASSERT_TRUE(w.advance(1601).ok());  // B > 0, mid-block
  const Derived d = derive(p);
  auto fresh_energy = [&] {
    const State& s = w.state();
    ClusterList fresh;
    fresh.cutoff = p.magnetic.cutoff;
    build_clusters(s, w.box(), fresh);
    const DipoleLaw law = DipoleLaw::make(p.field.at(s.t), d.moment_per_tesla, p.magnetic.cutoff);
    return dipole_energy_clustered(ForceContext{&p, &d, w.box(), 1}, law, fresh, s);
  };
  const double before = fresh_energy();
  ASSERT_NE(before, 0.0);
  EXPECT_NEAR(w.energies().magnetic, before, 1e-12 * std::abs(before));
  State& s = w.mutable_state();
  for (std::size_t i = 0; i < s.size(); i += 10) {  // a tenth of the beads 4 mm along x, in the cell
    s.x[i] += s.x[i] < 0.5 * p.cell.lx ? 4e-3 : -4e-3;
  }
  const double after = fresh_energy();
  EXPECT_GT(std::abs(after - before), 1e-3 * std::abs(before)) << "the moves should change the energy";
  EXPECT_NEAR(w.energies().magnetic, after, 1e-12 * std::abs(after));
}

// On periodic sides the far skin is shortened so that r_c + skin fits half the cell, never
// below neighbour.skin; without the split it is neighbour.skin.
TEST(FarSkin, PeriodicCellShortensTheFarSkin) {
  Params p = far_skin_params();
  p.cell.periodic = true;
  p.cell.lx = p.cell.ly = 14e-3;
  p.magnetic.cutoff = 6e-3;
  const double fs = derive(p).far_skin;
  EXPECT_LT(p.magnetic.cutoff + fs, 0.5 * p.cell.lx);
  EXPECT_GE(fs, p.neighbour.skin);
  EXPECT_LT(fs, p.neighbour.far_skin);
  p.cell.lx = p.cell.ly = 40e-3;
  EXPECT_EQ(derive(p).far_skin, p.neighbour.far_skin);
  p.magnetic.far_every = 1;
  EXPECT_EQ(derive(p).far_skin, p.neighbour.skin);
}

}  // namespace
