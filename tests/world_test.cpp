// World-level behaviour: instability is detected and reported, never reset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/init.hpp"
#include "sim/world.hpp"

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
  p.output.max_overlap = 0.01;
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

TEST(World, HealthyRunReportsOk) {
  const Params p = small();
  World w(p, make_initial_state(p));
  EXPECT_TRUE(w.advance(500).ok());
}

}  // namespace
