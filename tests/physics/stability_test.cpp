// Stability margins (sim/physics/stability.hpp): what check and run print and what the scene
// validator refuses; the energy blow-up check of a running World.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/io/scene.hpp"
#include "sim/physics/stability.hpp"
#include "tests/world_test_util.hpp"

namespace magbeads::sim {
namespace {

bool has(const std::vector<Diagnostic>& d, const std::string& key, const std::string& text) {
  for (const auto& x : d)
    if (x.key == key && x.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(Stability, PaperDefaultsAreStableAndEveryMarginIsReported) {
  const Params p;
  const Margins m = stability_margins(p);
  EXPECT_TRUE(m.stable()) << format_margins(m);
  for (const char* name :
       {"contact", "dashpot", "contact_wall", "dashpot_wall", "tangential", "vibration", "magnetic", "overlap"})
    EXPECT_NE(m.find(name), nullptr) << name;
  // The contact margin is the derived contact time in steps.
  EXPECT_DOUBLE_EQ(m.find("contact")->steps, derive(p).contact_time_bead / p.run.dt);
  EXPECT_GE(m.max_stable_dt, p.run.dt);
  EXPECT_TRUE(stability_diagnostics(p).empty());
}

TEST(Stability, TangentialIsImplicitAndNeverRefused) {
  Params p;
  p.contact.k_t = 1e12;                     // k_t dt / m_t ~ 1e13
  const Margins ms = stability_margins(p);  // find() points into it: keep it alive
  const Margin* t = ms.find("tangential");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->implicit);
  EXPECT_TRUE(t->ok());
  EXPECT_GT(1.0 / t->steps, 1e12);
  EXPECT_NE(format_margins(stability_margins(p)).find("implicit"), std::string::npos);
}

TEST(Stability, MagneticMarginFollowsTheField) {
  Params p;
  p.field.points = {{0.0, 0.0}};
  EXPECT_EQ(stability_margins(p).find("magnetic"), nullptr) << "no field, no magnetic time";
  p.field.points = {{0.0, 0.03}};
  const double t300 = stability_margins(p).find("magnetic")->tau;
  p.field.points = {{0.0, 0.06}};
  const double t600 = stability_margins(p).find("magnetic")->tau;
  EXPECT_NEAR(t300 / t600, 2.0, 1e-12) << "k_mag ~ B^2, so tau ~ 1/B";
}

// Multiple time stepping: blocks beyond a third of the contact period are refused with a
// far_every that passes (k = 50 at dt = 1e-5 s heats a conservative system, docs/accuracy.md).
TEST(Stability, LongFarFieldBlocksAreRefusedWithAFarEveryThatPasses) {
  Params p;
  p.magnetic.far_every = 1;
  EXPECT_EQ(stability_margins(p).find("far_block"), nullptr) << "far_every = 1: no block";
  p.magnetic.far_every = 0;  // auto: the largest k <= 20 within the margin
  EXPECT_EQ(derive(p).far_every, 20);
  ASSERT_NE(stability_margins(p).find("far_block"), nullptr);
  EXPECT_TRUE(stability_margins(p).find("far_block")->ok());
  p.contact.k_n = 2000;  // 10 times stiffer: t_c / sqrt(10), so auto takes k = 6
  EXPECT_EQ(derive(p).far_every, static_cast<int>(2.0 * derive(p).contact_time_bead / 3.0 / p.run.dt));
  EXPECT_LT(derive(p).far_every, 20);
  EXPECT_TRUE(stability_margins(p).find("far_block")->ok());
  p = Params{};
  p.magnetic.far_every = 20;
  ASSERT_NE(stability_margins(p).find("far_block"), nullptr);
  EXPECT_TRUE(stability_margins(p).stable()) << format_margins(stability_margins(p));
  p.magnetic.far_every = 50;
  const auto d = stability_diagnostics(p);
  ASSERT_TRUE(has(d, "magnetic.far_every", "contact period")) << (d.empty() ? "" : d[0].message);
  p.magnetic.far_every = static_cast<int>(stability_margins(p).find("far_block")->suggest);
  EXPECT_GE(p.magnetic.far_every, 20);
  EXPECT_TRUE(stability_margins(p).stable()) << format_margins(stability_margins(p));
  p.field.points = {{0.0, 0.0}};
  p.magnetic.far_every = 50;
  EXPECT_EQ(stability_margins(p).find("far_block"), nullptr) << "no field: the split never runs";
}

TEST(Stability, ShortDtIsRefusedWithADtThatPasses) {
  Params p;
  p.contact.k_n = 1e5;
  const auto d = stability_diagnostics(p);
  ASSERT_TRUE(has(d, "run.dt", "steps per bead-bead contact")) << (d.empty() ? "" : d[0].message);
  EXPECT_TRUE(has(d, "run.dt", "--allow-unstable"));
  const Margins m = stability_margins(p);
  p.run.dt = m.max_stable_dt;
  EXPECT_TRUE(stability_margins(p).stable()) << format_margins(stability_margins(p));
}

TEST(Stability, StrongFieldOnSoftContactsIsRefusedWithAStiffnessThatPasses) {
  Params p;
  p.field.points = {{0.0, 0.2}};  // 2000 G
  const auto d = stability_diagnostics(p);
  ASSERT_TRUE(has(d, "contact.k_n", "predicted overlap")) << (d.empty() ? "" : d[0].message);
  p.contact.k_n = stability_margins(p).find("overlap")->suggest;
  EXPECT_TRUE(stability_margins(p).find("overlap")->ok());
}

TEST(Stability, AllowUnstableLoadsWhatValidationRefuses) {
  const std::vector<std::string> sets = {"run.dt=5e-5 s"};
  EXPECT_THROW(load_scene_text("", "s.yaml", sets), SceneError);
  EXPECT_NO_THROW(load_scene_text("", "s.yaml", sets, {.allow_unstable = true}));
  // Other problems are still refused.
  EXPECT_THROW(load_scene_text("", "s.yaml", {"run.dt=5e-5 s", "cell.h=0.5 mm"}, {.allow_unstable = true}), SceneError);
}

TEST(Stability, EnergyBoundIsAboveThePlausibleEnergy) {
  Params p;
  EXPECT_GT(plausible_kinetic_energy(p), 0.0);
  EXPECT_DOUBLE_EQ(kinetic_energy_bound(p, p.init.speed), 100.0 * plausible_kinetic_energy(p, p.init.speed));
  p.cell.gamma = 10.0;
  Params q;
  EXPECT_GT(plausible_kinetic_energy(p), plausible_kinetic_energy(q)) << "a stronger drive allows more";
}

TEST(Stability, EnergyBlowUpStopsTheStepNamingTheBead) {
  using namespace test;
  Params p = isolated_params();
  const double z = mid_z(p);
  World w(p, make_state(p, {Bead{10e-3, 10e-3, z}, Bead{30e-3, 30e-3, z, 0.1, 0.0, 0.0}}));
  ASSERT_TRUE(w.advance(5).ok());
  // Bead 1 jumps to 200 m/s, far beyond its start and anything the (switched-off) drive gives.
  w.mutable_state().vx[1] = 200.0;
  const StepStatus st = w.step();
  ASSERT_EQ(st.error, StepError::energy) << st.message;
  EXPECT_EQ(st.bead, 1);
  EXPECT_NE(st.message.find("bead 1"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("run.dt"), std::string::npos) << "says what to change: " << st.message;
  EXPECT_NE(st.message.find("t = "), std::string::npos) << st.message;
}

TEST(Stability, PlausibleSpeedsDoNotTrip) {
  using namespace test;
  Params p = isolated_params();
  const double z = mid_z(p);
  World w(p, make_state(p, {Bead{10e-3, 10e-3, z, 0.5, 0.0, 0.0}}));
  EXPECT_TRUE(w.advance(10).ok());
}

}  // namespace
}  // namespace magbeads::sim
