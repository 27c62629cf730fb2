// The closing kick run inside the step's last force pass (sim/physics/kick.hpp): the contact pass and
// the near part's pass with a fused kick give the bits of the pass followed by the kick over
// all beads, on 1 and 2 threads, with and without the blocks' closing impulses, and their
// checks catch a non-finite bead and find the largest kinetic energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/physics/forces.hpp"
#include "sim/physics/kick.hpp"
#include "sim/physics/near.hpp"
#include "tests/world_test_util.hpp"

using namespace magbeads::sim;

namespace {

// A jammed, moving, spinning pack of 573 beads (9 blocks of kKickBlock and a part), with
// forces, torques and the split's impulse arrays already holding values (as after the walls).
struct Pack {
  Params p;
  Derived d;
  Box box;
  State s;
  NeighbourList contact, near;
  ContactPairs cp;
  NearLayout layout;
};

Pack make_pack() {
  Pack k;
  k.p.cell.lx = k.p.cell.ly = 30e-3;
  k.p.init.n = 573;
  k.p.run.seed = 7;
  k.s = make_initial_state(k.p);
  k.d = derive(k.p);
  k.box = Box{k.p.cell.lx, k.p.cell.ly, false};
  std::mt19937 gen(11);
  std::normal_distribution<double> jitter(0.0, 0.3e-3), vel(0.0, 0.05), spin(0.0, 60.0), force(0.0, 1e-4),
      torque(0.0, 1e-8);
  State& s = k.s;
  const std::size_t n = s.size();
  for (auto* v : {&s.ffx, &s.ffy, &s.ffz, &s.nfx, &s.nfy, &s.nfz}) v->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = std::clamp(s.x[i] + jitter(gen), 0.0, k.p.cell.lx - 1e-9);
    s.y[i] = std::clamp(s.y[i] + jitter(gen), 0.0, k.p.cell.ly - 1e-9);
    s.vx[i] = vel(gen);
    s.vy[i] = vel(gen);
    s.vz[i] = vel(gen);
    s.wx[i] = spin(gen);
    s.wy[i] = spin(gen);
    s.wz[i] = spin(gen);
    s.fx[i] = force(gen);
    s.fy[i] = force(gen);
    s.fz[i] = force(gen);
    s.tx[i] = torque(gen);
    s.ty[i] = torque(gen);
    s.tz[i] = torque(gen);
    s.ffx[i] = force(gen);
    s.ffy[i] = force(gen);
    s.ffz[i] = force(gen);
    s.nfx[i] = force(gen);
    s.nfy[i] = force(gen);
    s.nfz[i] = force(gen);
  }
  set_reference(s, k.box);
  k.contact.half = false;
  k.contact.cutoff = k.p.bead.diameter + 0.5e-3;
  build_list(s, k.box, k.contact, 1);
  index_contact_pairs(k.contact, k.cp);
  k.near.half = false;
  k.near.cutoff = 1.5e-3 + 0.5e-3;
  build_list(s, k.box, k.near, 1);
  std::vector<std::int32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::int32_t>(i);
  build_near_layout(k.near, order, k.layout);
  return k;
}

ClosingKick kick_of(const Derived& d, bool impulses) {
  ClosingKick c;
  const double dt = 1e-5;
  c.hm = 0.5 * dt / d.mass;
  c.hi = 0.5 * dt / d.inertia;
  c.impulses = impulses;
  c.cn = impulses ? 0.5 * 4 * dt / d.mass : 0.0;
  c.cf = impulses ? 0.5 * 20 * dt / d.mass : 0.0;
  c.mass = d.mass;
  c.inertia = d.inertia;
  return c;
}

int differing_bits(const State& a, const State& b) {
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += !test::same_bits(a.vx[i], b.vx[i]) + !test::same_bits(a.vy[i], b.vy[i]) +
              !test::same_bits(a.vz[i], b.vz[i]) + !test::same_bits(a.wx[i], b.wx[i]) +
              !test::same_bits(a.wy[i], b.wy[i]) + !test::same_bits(a.wz[i], b.wz[i]) +
              !test::same_bits(a.fx[i], b.fx[i]) + !test::same_bits(a.fz[i], b.fz[i]) +
              !test::same_bits(a.tx[i], b.tx[i]) + !test::same_bits(a.nfx[i], b.nfx[i]);
  return differ;
}

KickCheck combined(const std::vector<KickCheck>& parts) {
  KickCheck q;
  for (const KickCheck& c : parts) {
    q.poison += c.poison;
    q.ke2 = std::max(q.ke2, c.ke2);
  }
  return q;
}

TEST(FusedKick, ContactPassWithTheKickEqualsThePassThenTheKick) {
  const Pack k = make_pack();
  const ClosingKick c = kick_of(k.d, false);
  // The reference: the pass, then the kick over all beads at once.
  State ref = k.s;
  ContactPairs cp = k.cp;
  Tally t;
  t.reset(ref.size());
  add_contact_forces(ForceContext{&k.p, &k.d, k.box, 1}, k.contact, cp, ref, t);
  KickCheck ref_check;
  closing_kick(ref, c, 0, static_cast<int>(ref.size()), ref_check);
  ASSERT_NE(differing_bits(ref, k.s), 0) << "the kick changed the state";
  ASSERT_GT(ref_check.ke2, 0.0);
  for (const int threads : {1, 2}) {
    State s = k.s;
    Tally tf;
    tf.reset(s.size());
    std::vector<KickCheck> parts(static_cast<std::size_t>(threads), KickCheck{-1.0, -1.0});
    FusedKick fk{c, parts.data()};
    add_contact_forces(ForceContext{&k.p, &k.d, k.box, threads}, k.contact, cp, s, tf, &fk);
    EXPECT_EQ(differing_bits(s, ref), 0) << threads << " threads";
    const KickCheck q = combined(parts);
    EXPECT_EQ(q.poison, 0.0);
    EXPECT_TRUE(test::same_bits(q.ke2, ref_check.ke2)) << q.ke2 << " against " << ref_check.ke2;
    EXPECT_EQ(tf.contacts, t.contacts);
  }
}

TEST(FusedKick, NearPassWithTheKickAndImpulsesEqualsThePassThenTheKick) {
  Pack k = make_pack();
  const ClosingKick c = kick_of(k.d, true);
  const DipoleLaw law = DipoleLaw::make(0.03, k.d.moment_per_tesla, 10e-3);
  const DipoleSplit split = DipoleSplit::make(1.5e-3, 0.3e-3);
  State ref = k.s;
  add_near_dipole_forces_listed(ForceContext{&k.p, &k.d, k.box, 1}, law, split, k.layout, ref, false, ref.nfx.data(),
                                ref.nfy.data(), ref.nfz.data());
  KickCheck ref_check;
  closing_kick(ref, c, 0, static_cast<int>(ref.size()), ref_check);
  for (const int threads : {1, 2}) {
    State s = k.s;
    std::vector<KickCheck> parts(static_cast<std::size_t>(threads));
    FusedKick fk{c, parts.data()};
    add_near_dipole_forces_listed(ForceContext{&k.p, &k.d, k.box, threads}, law, split, k.layout, s, false,
                                  s.nfx.data(), s.nfy.data(), s.nfz.data(), &fk);
    EXPECT_EQ(differing_bits(s, ref), 0) << threads << " threads";
    EXPECT_TRUE(test::same_bits(combined(parts).ke2, ref_check.ke2));
  }
  // The impulses count: without them the velocities differ.
  State plain = k.s;
  KickCheck ignored;
  add_near_dipole_forces_listed(ForceContext{&k.p, &k.d, k.box, 1}, law, split, k.layout, plain, false,
                                plain.nfx.data(), plain.nfy.data(), plain.nfz.data());
  closing_kick(plain, kick_of(k.d, false), 0, static_cast<int>(plain.size()), ignored);
  EXPECT_GT(differing_bits(plain, ref), 0);
}

// The checks of a fused kick: a NaN velocity of one bead in the last block, an infinite
// position of one in the first, and the fastest bead's m v^2 + I omega^2.
TEST(FusedKick, ChecksFindANonFiniteBeadAndTheLargestKineticEnergy) {
  for (const int threads : {1, 2}) {
    for (const int bad : {0, 1, 2}) {
      Pack k = make_pack();
      const int n = static_cast<int>(k.s.size());
      const int fast = 301;
      k.s.vx[fast] = 3.0;
      if (bad == 1) k.s.vy[n - 2] = std::numeric_limits<double>::quiet_NaN();
      if (bad == 2) k.s.z[5] = std::numeric_limits<double>::infinity();
      std::vector<KickCheck> parts(static_cast<std::size_t>(threads));
      FusedKick fk{kick_of(k.d, false), parts.data()};
      Tally t;
      t.reset(k.s.size());
      if (bad == 2) {  // (an infinite height would put the bead out of every list: no pass sees it)
        add_near_dipole_forces_listed(ForceContext{&k.p, &k.d, k.box, threads},
                                      DipoleLaw::make(0.03, k.d.moment_per_tesla, 10e-3),
                                      DipoleSplit::make(1.5e-3, 0.3e-3), k.layout, k.s, false, k.s.nfx.data(),
                                      k.s.nfy.data(), k.s.nfz.data(), &fk);
      } else {
        add_contact_forces(ForceContext{&k.p, &k.d, k.box, threads}, k.contact, k.cp, k.s, t, &fk);
      }
      const KickCheck q = combined(parts);
      if (bad == 0) {
        EXPECT_EQ(q.poison, 0.0);
        double e = 0.0;
        for (int i = 0; i < n; ++i)
          e = std::max(e, k.d.mass * (k.s.vx[i] * k.s.vx[i] + k.s.vy[i] * k.s.vy[i] + k.s.vz[i] * k.s.vz[i]) +
                              k.d.inertia * (k.s.wx[i] * k.s.wx[i] + k.s.wy[i] * k.s.wy[i] + k.s.wz[i] * k.s.wz[i]));
        EXPECT_EQ(q.ke2, e);
        EXPECT_GT(q.ke2, 0.9 * k.d.mass * 9.0);  // the fast bead's
      } else {
        EXPECT_TRUE(std::isnan(q.poison)) << "bad " << bad << ", " << threads << " threads";
      }
    }
  }
}

}  // namespace
