// The stability matrix: stiff and extreme cases, each either refused up front
// by the scene validator (sim/physics/stability.hpp) or run for a short time and measured.
// Shared by stability_matrix_test (the assertions) and stability_table (docs/stability.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/init/init.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/stability.hpp"
#include "sim/physics/world.hpp"

namespace magbeads::sim::test {

/// One case: --set overrides on the small base cell, and how many steps to run.
struct MatrixCase {
  std::string name;               ///< what is extreme
  std::vector<std::string> sets;  ///< overrides on top of base_sets()
  std::int64_t steps = 2000;      ///< steps to run when accepted
  bool refused_expected = false;  ///< the case must be refused up front
};

/// What a case did.
struct MatrixResult {
  bool refused = false;          ///< refused by the loader (exit 2 from the command)
  std::string message;           ///< the first refusal message, or the step error
  bool failed = false;           ///< a StepError stopped the run
  std::int64_t steps = 0;        ///< steps done
  int n = 0;                     ///< beads
  double dt = 0;                 ///< [s]
  double max_overlap = 0;        ///< largest overlap seen / a
  double predicted_overlap = 0;  ///< the overlap margin's prediction / a
  double max_ke = 0;             ///< largest kinetic energy of one bead seen [J]
  double ke_bound = 0;           ///< kinetic_energy_bound [J]
  bool finite = true;            ///< every value stayed finite
};

/// The base: the paper's model in a 10 mm x 10 mm cell at phi = 0.5 (64 beads), h = 1.8 mm, 300 G
/// from t = 0, one thread, output checks on.
inline std::vector<std::string> base_sets() {
  return {"cell.lx=10 mm", "cell.ly=10 mm", "init.n=64", "field.b=300 G", "run.threads=1", "run.duration=1 s"};
}

/// Every case of the matrix (k_n 200 to 1e5 N/m, B to 2000 G, e 0.1 to 1, mu 0 and 1,
/// Gamma to 10, h to 1.01 a, phi to 0.8, N = 1 and 20,000, k_t = 1e6 N s/m throughout).
inline std::vector<MatrixCase> matrix_cases() {
  return {
      {"paper defaults (k_n 200, 300 G)", {}},
      {"k_n = 1e3 N/m", {"contact.k_n=1e3"}},
      {"k_n = 1e4 N/m at dt = 1e-5 s", {"contact.k_n=1e4"}, 2000, true},
      {"k_n = 1e4 N/m, dt = 4e-6 s", {"contact.k_n=1e4", "run.dt=4e-6 s"}, 3000},
      {"k_n = 1e5 N/m at dt = 1e-5 s", {"contact.k_n=1e5"}, 2000, true},
      {"k_n = 1e5 N/m, dt = 1e-6 s", {"contact.k_n=1e5", "run.dt=1e-6 s"}, 5000},
      {"k_n = 0.05 N/m (soft)", {"contact.k_n=0.05"}, 2000, true},
      {"B = 1000 G, k_n = 200", {"field.b=1000 G"}, 2000, true},
      {"B = 600 G, k_n = 200", {"field.b=600 G"}, 2000, true},
      {"B = 1000 G, k_n = 2e3, dt = 5e-6 s", {"field.b=1000 G", "contact.k_n=2e3", "run.dt=5e-6 s"}, 3000},
      {"B = 2000 G, k_n = 200", {"field.b=2000 G"}, 2000, true},
      {"B = 2000 G, k_n = 1e5, dt = 1e-6 s", {"field.b=2000 G", "contact.k_n=1e5", "run.dt=1e-6 s"}, 5000},
      {"e = 0.1 (all contacts)",
       {"contact.e_bead=0.1", "contact.e_floor=0.1", "contact.e_lid=0.1", "contact.e_side=0.1"}},
      {"e = 1 (all contacts)", {"contact.e_bead=1", "contact.e_floor=1", "contact.e_lid=1", "contact.e_side=1"}},
      {"mu = 0", {"contact.mu=0"}},
      {"mu = 1", {"contact.mu=1"}},
      {"Gamma = 10, k_n = 200", {"cell.gamma=10"}, 2000},
      {"Gamma = 10, B = 0", {"cell.gamma=10", "field.b=0 G"}, 2000},
      {"h = 1.01 a (gap h - xi below a)", {"cell.h=1.01 mm"}, 2000, true},
      {"h - xi = 1.01 a", {"cell.h=1.095 mm"}},
      {"phi = 0.8 (101 beads)", {"init.n=101"}},
      {"N = 1", {"init.n=1"}},
      {"N = 20000, 177 mm x 177 mm, phi = 0.5", {"cell.lx=177.2 mm", "cell.ly=177.2 mm", "init.n=20000"}, 200},
      {"dt = 1e-4 s (vibration, contact)", {"run.dt=1e-4 s"}, 2000, true},
  };
}

/// Loads the case; if accepted, runs it step by step and measures.
inline MatrixResult run_case(const MatrixCase& c) {
  MatrixResult r;
  std::vector<std::string> sets = base_sets();
  sets.insert(sets.end(), c.sets.begin(), c.sets.end());
  Params p;
  try {
    p = load_scene_text("", "matrix.yaml", sets);
  } catch (const SceneError& e) {
    r.refused = true;
    r.message = e.diagnostics.empty() ? e.what() : e.diagnostics.front().key + ": " + e.diagnostics.front().message;
    return r;
  }
  const Margins mg = stability_margins(p);
  if (const Margin* o = mg.find("overlap")) r.predicted_overlap = o->tau;
  r.dt = p.run.dt;
  r.ke_bound = kinetic_energy_bound(p, p.init.speed);
  World w(p, make_initial_state(p));
  r.n = static_cast<int>(w.state().size());
  const double a = p.bead.diameter;
  const double m = w.derived().mass, inertia = w.derived().inertia;
  for (std::int64_t k = 0; k < c.steps; ++k) {
    const StepStatus st = w.step();
    ++r.steps;
    r.max_overlap = std::max(r.max_overlap, w.stats().max_overlap / a);
    const State& s = w.state();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double ke = 0.5 * m * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]) +
                        0.5 * inertia * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
      if (!std::isfinite(ke + s.x[i] + s.y[i] + s.z[i])) r.finite = false;
      r.max_ke = std::max(r.max_ke, ke);
    }
    if (!st.ok()) {
      r.failed = true;
      r.message = st.message;
      break;
    }
  }
  return r;
}

}  // namespace magbeads::sim::test
