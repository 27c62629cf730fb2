// Determinism: the same Params and seed give a bit-identical state after N steps, for every
// thread count; a different seed does not.  The system has everything on: drive, field,
// friction, sandpaper tilts (random draws), side walls.
#include <gtest/gtest.h>

#include <cstdio>
#include <type_traits>
#include <vector>

#include "sim/init/init.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

Params busy_params(int threads, std::uint64_t seed = 1) {
  Params p;
  p.cell.lx = 20e-3;
  p.cell.ly = 20e-3;
  p.init.n = 200;
  p.init.speed = 0.05;
  p.field.points = {{0.0, 0.0}, {0.005, 0.03}};  // ramp to 300 G within the run
  p.run.seed = seed;
  p.run.threads = threads;
  return p;
}

std::uint64_t run_hash(const Params& p, int steps, std::int64_t* rebuilds = nullptr) {
  World w(p, make_initial_state(p));
  const StepStatus st = w.advance(steps);
  EXPECT_TRUE(st.ok()) << st.message;
  EXPECT_GT(w.stats().contacts + w.stats().wall_contacts, 0);
  if (rebuilds) *rebuilds = w.rebuilds();
  return state_hash(w.state());
}

TEST(Determinism, SameSeedSameHash) {
  const Params p = busy_params(1);
  std::int64_t rebuilds = 0;
  const std::uint64_t a = run_hash(p, 2000, &rebuilds);
  const std::uint64_t b = run_hash(p, 2000);
  std::printf("state_hash after 2000 steps: %016llx (%lld list rebuilds)\n", static_cast<unsigned long long>(a),
              static_cast<long long>(rebuilds));
  EXPECT_EQ(a, b);
  EXPECT_GT(rebuilds, 1);  // the run crosses list rebuilds
}

TEST(Determinism, ThreadCountDoesNotChangeTheBits) {
  // 1000 steps (a dozen list rebuilds): two threads on a loaded 2-core machine are slow.
  const std::uint64_t one = run_hash(busy_params(1), 1000);
  const std::uint64_t two = run_hash(busy_params(2), 1000);
  EXPECT_EQ(one, two);
  // Periodic sides too (the minimum image in the vectorised loop).
  Params p1 = busy_params(1), p2 = busy_params(2);
  p1.cell.periodic = p2.cell.periodic = true;
  EXPECT_EQ(run_hash(p1, 400), run_hash(p2, 400));
}

// The step's loops split their work by the threads' measured speeds (TeamBalance): no split
// changes a bit.  Fixed, lopsided splits on 2 and 3 threads give the 1-thread state.
TEST(Determinism, WorkSplitDoesNotChangeTheBits) {
  const std::uint64_t one = run_hash(busy_params(1), 600);
  const std::vector<std::vector<double>> splits{{0.0, 0.15}, {0.0, 0.85}, {0.0, 0.1, 0.3}};
  for (const auto& b : splits) {
    const int threads = static_cast<int>(b.size());
    const Params p = busy_params(threads);
    World w(p, make_initial_state(p));
    w.team_balance().fix(b.data(), threads);
    ASSERT_TRUE(w.advance(600).ok());
    EXPECT_EQ(w.team_balance().bound(1), b[1]) << "the split stays fixed";
    EXPECT_EQ(state_hash(w.state()), one) << threads << " threads, first share " << b[1];
  }
}

// The balance gives a thread that waits at the barriers more of the work: thread 1 waited half
// of the time, so it runs twice as fast; the boundary moves halfway towards shares 1/3 : 2/3.
// Each share stays at least a quarter of an equal one.
TEST(TeamBalance, MovesWorkTowardsTheFasterThread) {
  TeamBalance b;
  b.reset(2);
  EXPECT_EQ(b.bound(1), 0.5);
  b.add_region(1000);
  b.add_wait(1, 500);
  b.update();
  EXPECT_NEAR(b.bound(1), 0.5 * 0.5 + 0.5 / 3.0, 1e-12);
  for (int k = 0; k < 50; ++k) {  // thread 1 always waits nearly all the time
    b.add_region(1000);
    b.add_wait(1, 990);
    b.update();
  }
  EXPECT_NEAR(b.bound(1), 0.125, 1e-12);
  EXPECT_LT(b.bound(1), 0.2);
  b.add_region(1000);  // equal waits hold the split where it is
  b.add_wait(0, 100);
  b.add_wait(1, 100);
  const double before = b.bound(1);
  b.update();
  EXPECT_NEAR(b.bound(1), before, 1e-12);
}

TEST(Determinism, DifferentSeedDifferentHash) {
  EXPECT_NE(run_hash(busy_params(1, 1), 200), run_hash(busy_params(1, 2), 200));
}

TEST(Determinism, HashSeesEveryBit) {
  const Params p = busy_params(1);
  const State s = make_initial_state(p);
  const std::uint64_t h = state_hash(s);
  State t = s;
  t.vz[17] = std::nextafter(t.vz[17], 1.0);
  EXPECT_NE(state_hash(t), h);
  t = s;
  t.rng.next();
  EXPECT_NE(state_hash(t), h);
  t = s;
  t.floor_contact[3] ^= 1;
  EXPECT_NE(state_hash(t), h);
  EXPECT_EQ(state_hash(s), h);
}

TEST(Determinism, RestartFromStateContinuesBitForBit) {
  // state.hpp: "Everything a run needs to continue exactly lives here".  A World rebuilt from
  // the State of another one mid-run must then reach the same bits as the uninterrupted run.
  const Params p = busy_params(1);
  World a(p, make_initial_state(p));
  ASSERT_TRUE(a.advance(1000).ok());
  World b(p, a.state());
  ASSERT_TRUE(a.advance(1000).ok());
  ASSERT_TRUE(b.advance(1000).ok());
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
}

TEST(Determinism, WorldIsNotCopyable) {
  // World's ForceContext holds pointers to the World's own Params and Derived; a copied or
  // moved World would keep pointing into the original.  Copies must therefore be impossible.
  EXPECT_FALSE(std::is_copy_constructible_v<World>);
  EXPECT_FALSE(std::is_move_constructible_v<World>);
}

}  // namespace
}  // namespace magbeads::sim
