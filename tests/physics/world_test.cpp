// World-level behaviour: instability is detected and reported, never reset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/physics/world.hpp"

using namespace magbeads::sim;

namespace {

Params small() {
  Params p;
  p.cell.lx = p.cell.ly = 10e-3;
  p.init.n = 30;
  p.field.points = {{0.0, 0.03}};
  return p;
}

TEST(World, NonFiniteStateStopsTheStepNamingTheBead) {
  const Params p = small();
  World w(p, make_initial_state(p));
  ASSERT_TRUE(w.advance(10).ok());
  w.mutable_state().vx[17] = std::numeric_limits<double>::quiet_NaN();
  const StepStatus st = w.step();
  EXPECT_EQ(st.error, StepError::non_finite);
  EXPECT_EQ(st.bead, 17);
  EXPECT_NE(st.message.find("run.dt"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("bead 17"), std::string::npos) << st.message;
}

TEST(World, InfiniteVelocityIsCaughtToo) {
  const Params p = small();
  World w(p, make_initial_state(p));
  w.mutable_state().wz[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(w.step().error, StepError::non_finite);
}

TEST(World, OverlapBeyondTheBoundStopsTheRun) {
  Params p = small();
  p.max_overlap = 0.01;
  World w(p, make_initial_state(p));
  // Push two beads into each other by 2% of a diameter.
  State& s = w.mutable_state();
  s.x[1] = s.x[0] + 0.98e-3;
  s.y[1] = s.y[0];
  s.z[1] = s.z[0];
  w.refresh();
  const StepStatus st = w.step();
  EXPECT_EQ(st.error, StepError::overlap) << st.message;
  EXPECT_NE(st.message.find("contact.k_n"), std::string::npos) << st.message;
}

// advance() on a team (one parallel region for many steps) stops at the first failing step,
// as on one thread: the same step, bead and message; and a healthy run ends with the same
// statistics.
TEST(World, TeamStopsAtTheFirstFailingStepAsOneThreadDoes) {
  for (const bool overlap : {false, true}) {
    std::vector<StepStatus> got;
    std::vector<std::int64_t> steps;
    for (const int threads : {1, 2}) {
      Params p = small();
      p.run.threads = threads;
      if (overlap) p.max_overlap = 0.01;
      World w(p, make_initial_state(p));
      ASSERT_EQ(w.threads(), threads);
      ASSERT_TRUE(w.advance(40).ok());
      State& s = w.mutable_state();
      if (overlap) {
        s.x[1] = s.x[0] + 0.98e-3;
        s.y[1] = s.y[0];
        s.z[1] = s.z[0];
        w.refresh();
      } else {
        s.vx[17] = std::numeric_limits<double>::quiet_NaN();
      }
      got.push_back(w.advance(100));
      steps.push_back(w.state().step);
    }
    EXPECT_FALSE(got[0].ok());
    EXPECT_EQ(got[1].error, got[0].error) << got[1].message;
    EXPECT_EQ(got[1].bead, got[0].bead);
    EXPECT_EQ(got[1].message, got[0].message);
    EXPECT_EQ(steps[1], steps[0]);
    EXPECT_EQ(steps[0], 41) << "the first step after the edit fails";
  }
  Params p1 = small(), p2 = small();
  p1.run.threads = 1;
  p2.run.threads = 2;
  World a(p1, make_initial_state(p1)), b(p2, make_initial_state(p2));
  ASSERT_TRUE(a.advance(300).ok());
  ASSERT_TRUE(b.advance(300).ok());
  EXPECT_EQ(b.state().step, 300);
  EXPECT_EQ(b.stats().contacts, a.stats().contacts);
  EXPECT_EQ(b.stats().max_overlap, a.stats().max_overlap);
  EXPECT_EQ(b.stats().spring_energy, a.stats().spring_energy);
}

TEST(World, HealthyRunReportsOk) {
  const Params p = small();
  World w(p, make_initial_state(p));
  EXPECT_TRUE(w.advance(500).ok());
}

}  // namespace
