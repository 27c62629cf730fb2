// The World's own bead order (neighbour.sort): beads renumbered along a Morton curve at the
// dipole list's builds, invisible outside the World.  state() keeps the ids, the physics is that
// of the unsorted run (only the order of floating-point sums differs), restarts and thread
// counts give the same bits, edits through mutable_state() are taken in, failures name ids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/physics/cluster.hpp"
#include "sim/physics/world.hpp"

using namespace magbeads::sim;

namespace {

// 300 beads in a 20 mm closed cell at 300 G (the split's defaults: far part every 20 steps,
// near part every 4), hot enough that beads cross the skins within a few hundred steps (the far
// skin 0.8 mm).  A flat sandpaper: its random tilts are drawn in the World's bead order, so a
// renumbered run hands other beads the same numbers (statistically the same run, not the same
// trajectories); without them the two runs differ only in the order of their sums.
Params sort_params(bool sort) {
  Params p;
  p.contact.floor_tilt_max = 0.0;
  p.neighbour.far_skin = 0.8e-3;
  p.cell.lx = p.cell.ly = 20e-3;
  p.init.n = 300;
  p.field.points = {{0.0, 0.03}};
  p.run.threads = 1;
  p.neighbour.sort = sort;
  return p;
}

State hot(const Params& p) {
  State s = make_initial_state(p);
  std::mt19937 gen(5);
  std::normal_distribution<double> v(0.0, 0.15);  // [m/s]
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = v(gen);
    s.vy[i] = v(gen);
  }
  // Reverse the beads' order, so that it is far from any spatial order.
  State r = s;
  std::vector<std::int32_t> rev(s.size());
  std::iota(rev.rbegin(), rev.rend(), 0);
  permute_state(s, rev, r);
  return r;
}

bool is_permutation_of_ids(const std::vector<std::int32_t>& id) {
  std::vector<std::int32_t> s = id;
  std::sort(s.begin(), s.end());
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] != static_cast<std::int32_t>(i)) return false;
  return true;
}

// The order of the beads inside the World is the Morton order of the dipole list's last build
// (the far list's reference positions; ties by id): a pure function of positions and ids.
void expect_morton_ordered(const World& w) {
  const State& s = w.internal_state();
  State at;
  at.x = s.far_ref_x.size() == s.size() ? s.far_ref_x : s.ref_x;
  at.y = s.far_ref_y.size() == s.size() ? s.far_ref_y : s.ref_y;
  const std::vector<std::int32_t> order = morton_order(at, w.box(), &w.ids());
  std::vector<std::int32_t> identity(order.size());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(order, identity);
}

// The in-place renumbering the World uses is the copying one, and the inverse undoes it.
TEST(BeadOrder, RenumberingInPlaceEqualsTheCopyAndIsUndone) {
  const Params p = sort_params(true);
  State s = hot(p);
  s.far_ref_x.clear();  // an optional array left empty stays so
  s.far_ref_y.clear();
  for (std::size_t i = 0; i < s.size(); ++i) s.floor_contact[i] = static_cast<std::uint8_t>(i % 3);
  std::vector<std::int32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  State copied, back;
  permute_state(s, order, copied);
  State in_place = s;
  std::vector<double> buf;
  permute_state_in_place(in_place, order, buf);
  EXPECT_EQ(state_hash(in_place), state_hash(copied));
  EXPECT_EQ(in_place.floor_contact, copied.floor_contact);
  EXPECT_TRUE(in_place.far_ref_x.empty());
  EXPECT_EQ(copied.x[5], s.x[order[5]]);
  unpermute_state(copied, order, back);
  EXPECT_EQ(state_hash(back), state_hash(s));
  EXPECT_EQ(back.floor_contact, s.floor_contact);
}

TEST(BeadOrder, TheWorldKeepsItsBeadsInMortonOrderAndStateInIdOrder) {
  const Params p = sort_params(true);
  const State s0 = hot(p);
  World w(p, s0);
  ASSERT_EQ(w.ids().size(), s0.size());
  EXPECT_TRUE(is_permutation_of_ids(w.ids()));
  std::vector<std::int32_t> identity(s0.size());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_NE(w.ids(), identity) << "the reversed start should have been renumbered";
  expect_morton_ordered(w);
  // state() is the start, in its own order; internal_state() the same beads renumbered.
  EXPECT_EQ(w.state().x, s0.x);
  EXPECT_EQ(w.state().vy, s0.vy);
  for (std::size_t k = 0; k < s0.size(); ++k) EXPECT_EQ(w.internal_state().x[k], s0.x[w.ids()[k]]);
  const std::int64_t f0 = w.far_rebuilds();
  ASSERT_TRUE(w.advance(600).ok());
  EXPECT_GE(w.far_rebuilds() - f0, 2) << "no renumbering in the run: the test does not test it";
  expect_morton_ordered(w);
  for (std::size_t k = 0; k < s0.size(); ++k) EXPECT_EQ(w.internal_state().vz[k], w.state().vz[w.ids()[k]]);
}

// The sorted and the unsorted runs are the same physics: bead by bead (by id) the same
// trajectories to rounding, over a stretch short enough that the rounding differences of the
// sums' orders have not grown (granular contacts amplify them); their statistics equal.
TEST(BeadOrder, SortedAndUnsortedRunsAgreeBeadByBead) {
  const Params ps = sort_params(true), pu = sort_params(false);
  World a(ps, hot(ps)), b(pu, hot(pu));
  EXPECT_TRUE(b.ids().empty());
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(a.advance(50).ok());
    ASSERT_TRUE(b.advance(50).ok());
    const State &sa = a.state(), &sb = b.state();
    ASSERT_EQ(sa.step, sb.step);
    for (std::size_t i = 0; i < sa.size(); ++i)
      worst = std::max({worst, std::abs(sa.x[i] - sb.x[i]), std::abs(sa.y[i] - sb.y[i]), std::abs(sa.z[i] - sb.z[i])});
  }
  EXPECT_LT(worst, 1e-9) << "[m]: the renumbered run moved a bead differently";
  EXPECT_GT(a.rebuilds(), 1);
  EXPECT_EQ(a.stats().contacts, b.stats().contacts);
  EXPECT_NEAR(a.stats().max_overlap, b.stats().max_overlap, 1e-12);
  EXPECT_NEAR(a.energies().total(), b.energies().total(), 1e-9 * std::abs(b.energies().total()));
}

// A World made from state() (in id order), or from its checkpoint, finds the running World's
// order again and continues bit for bit, through later renumberings; two threads give the bits
// of one.
TEST(BeadOrder, RestartsAndThreadCountsGiveTheSameBits) {
  const Params p = sort_params(true);
  World a(p, hot(p));
  ASSERT_TRUE(a.advance(333).ok());  // mid-block, some near rebuilds after the last renumbering
  World b(p, a.state());
  State from_file;
  RunCursor cursor;
  decode_checkpoint(encode_checkpoint(a.state(), RunCursor{}), "test.ckpt", from_file, cursor);
  World c(p, from_file);
  EXPECT_EQ(b.ids(), a.ids());
  Params p2 = p;
  p2.run.threads = 2;
  World d(p2, a.state());
  const std::int64_t f0 = a.far_rebuilds();
  for (World* w : {&a, &b, &c, &d}) ASSERT_TRUE(w->advance(700).ok());
  EXPECT_GE(a.far_rebuilds() - f0, 1);
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
  EXPECT_EQ(state_hash(a.state()), state_hash(c.state()));
  EXPECT_EQ(state_hash(a.state()), state_hash(d.state()));
}

// Edits through mutable_state() (bead ids), even through a reference kept across steps, act
// as on the unsorted World.
TEST(BeadOrder, EditsThroughMutableStateAreTakenIn) {
  const Params ps = sort_params(true), pu = sort_params(false);
  World a(ps, hot(ps)), b(pu, hot(pu));
  State& ea = a.mutable_state();
  State& eb = b.mutable_state();
  for (State* e : {&ea, &eb}) e->vz[7] = 0.3;
  ASSERT_TRUE(a.advance(20).ok());
  ASSERT_TRUE(b.advance(20).ok());
  EXPECT_NEAR(ea.z[7], eb.z[7], 1e-12);
  for (State* e : {&ea, &eb}) e->vx[11] = -0.2;  // through the kept references
  ASSERT_TRUE(a.advance(20).ok());
  ASSERT_TRUE(b.advance(20).ok());
  EXPECT_NEAR(ea.x[11], eb.x[11], 1e-12);
  EXPECT_NEAR(a.state().x[11], b.state().x[11], 1e-12);
  EXPECT_NEAR(a.energies().translational, b.energies().translational, 1e-9 * b.energies().translational);
  // Two beads moved by hand (their places swapped), then refresh(): the lists and the order
  // follow them.
  for (State* e : {&ea, &eb}) {
    std::swap(e->x[3], e->x[200]);
    std::swap(e->y[3], e->y[200]);
    std::swap(e->z[3], e->z[200]);
  }
  const std::vector<std::int32_t> before = a.ids();
  a.refresh();
  b.refresh();
  expect_morton_ordered(a);
  EXPECT_NE(a.ids(), before);
  const StepStatus sa = a.advance(20), sb = b.advance(20);
  ASSERT_TRUE(sa.ok()) << sa.message;
  ASSERT_TRUE(sb.ok()) << sb.message;
  EXPECT_NEAR(a.state().y[3], b.state().y[3], 1e-12);
  EXPECT_NEAR(a.state().x[200], b.state().x[200], 1e-12);
}

// A failing step names the bead by its id, not by its place inside the World.
TEST(BeadOrder, AFailureNamesTheBeadsId) {
  const Params p = sort_params(true);
  World w(p, hot(p));
  int id = -1;
  for (std::size_t k = 0; k < w.ids().size(); ++k)
    if (w.ids()[k] != static_cast<std::int32_t>(k)) {
      id = w.ids()[k];
      break;
    }
  ASSERT_GE(id, 0);
  w.mutable_state().vy[id] = std::numeric_limits<double>::quiet_NaN();
  const StepStatus st = w.step();
  EXPECT_EQ(st.error, StepError::non_finite);
  EXPECT_EQ(st.bead, id);
  EXPECT_NE(st.message.find("bead " + std::to_string(id) + " "), std::string::npos) << st.message;
}

}  // namespace
