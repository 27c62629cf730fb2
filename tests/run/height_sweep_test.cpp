// A reduced height sweep (Figs. 6-7, Sec. III): 143 beads in 15 mm x 15 mm (phi = 0.5), the field
// ramped to 300 G in 0.1 s and held, 0.4 s per height, structure sampled over the last 0.2 s.
// With the gap, d_z rises and follows Eq. 9a, and chains (N_c > 1) appear above h/a = 1.4,
// while the flattest cell stays a crystal of isolated beads (N_c ~ 1).  Runs through the
// library (load_scene_text -> World -> RunAnalysis), not through `magbeads sweep`.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/run/run_analysis.hpp"

namespace magbeads::sim {
namespace {

struct Result {
  double dz_over_a = NAN, eq9 = NAN, nc = NAN;
};

Result run_height(double h_mm) {
  const std::string scene = "cell: {lx: 15 mm, ly: 15 mm, h: " + std::to_string(h_mm) +
                            " mm}\n"
                            "init: {n: 143}\n"
                            "field: {ramp: {rate: 3000 G/s, to: 300 G}}\n"
                            "run: {duration: 0.4 s, threads: 1}\n"
                            "analysis: {window: 0.2 s, interval: 0.05 s, structure: true}\n";
  const Params p = load_scene_text(scene, "height_sweep.yaml");
  World w(p, make_initial_state(p));
  RunAnalysis ra(p);
  const std::int64_t steps = std::llround(p.run.duration / p.run.dt);
  for (std::int64_t k = 1; k <= steps; ++k) {
    const StepStatus st = w.step();
    EXPECT_TRUE(st.ok()) << st.message;
    if (!st.ok()) break;
    ra.sample(w, k);
  }
  Result r;
  double dz = 0, nc = 0;
  int n_dz = 0;
  for (const auto& row : ra.structure()) {
    if (row.d.pairs > 0) dz += row.d.dz / p.bead.diameter, ++n_dz;
    nc += row.nc;
  }
  EXPECT_EQ(ra.structure().size(), 5u);
  if (n_dz) r.dz_over_a = dz / n_dz;
  r.nc = nc / static_cast<double>(ra.structure().size());
  r.eq9 = eq9_dz_over_a(h_mm, p.cell.sandpaper_thickness / p.bead.diameter);
  return r;
}

TEST(HeightSweep, DzRisesWithHAndChainsAppearAbove1p4) {
  std::map<double, Result> res;
  for (double h : {1.2, 1.4, 1.6, 1.8}) {
    res[h] = run_height(h);
    std::printf("h/a = %.1f: d_z/a = %.3f (Eq. 9a %.3f), N_c = %.2f\n", h, res[h].dz_over_a, res[h].eq9, res[h].nc);
  }
  // The flattest cells: a crystal of isolated beads, hardly a contact.
  EXPECT_LT(res[1.2].nc, 1.1);
  EXPECT_LT(res[1.4].nc, 1.3);
  // Above h/a = 1.4, buckled chains.
  EXPECT_GT(res[1.6].nc, 2.0);
  EXPECT_GT(res[1.8].nc, 2.0);
  // d_z rises with h and follows the constrained triangle (Eq. 9a) within a few % of a.
  EXPECT_LT(res[1.4].dz_over_a, res[1.6].dz_over_a);
  EXPECT_LT(res[1.6].dz_over_a, res[1.8].dz_over_a);
  for (double h : {1.6, 1.8}) EXPECT_NEAR(res[h].dz_over_a, res[h].eq9, 0.05) << "h/a = " << h;
}

}  // namespace
}  // namespace magbeads::sim
