// Example: build a scene in code, step it, read its observables.
//
// 200 beads in a 20 mm x 20 mm cell of height h = 1.8 mm under a 300 G field:
// prints, every 10 ms of simulated time, the horizontal kinetic energy (Eq. 8),
// the magnetic energy (Eq. 7), epsilon, and how many beads touch the lid, i.e.
// how far the system has buckled into two layers (Fig. 1b).
//
//   ./build/release/examples/two_layers
#include <cstdio>

#include "sim/analysis/observables.hpp"
#include "sim/init/init.hpp"
#include "sim/physics/world.hpp"

int main() {
  using namespace magbeads::sim;
  Params p;                        // the paper's calibrated defaults (Sec. II B)
  p.cell.lx = p.cell.ly = 20e-3;   // [m]
  p.cell.h = 1.8e-3;               // [m]
  p.init.n = 200;                  // phi = N pi a^2 / (4 Lx Ly) = 0.39
  p.field.points = {{0.0, 0.03}};  // B = 300 G from the start [T]
  World world(p, make_initial_state(p));

  std::printf("%8s %12s %12s %10s %10s\n", "t [s]", "E_k [J]", "E_m [J]", "epsilon", "at lid");
  const auto every = static_cast<std::int64_t>(0.01 / p.run.dt);
  for (int row = 0; row <= 20; ++row) {
    if (row > 0) {
      const StepStatus st = world.advance(every);
      if (!st.ok()) {
        std::fprintf(stderr, "%s\n", st.message.c_str());
        return 3;
      }
    }
    const Observables o = measure(world, p.output.central_fraction);
    // Beads within 5% of a diameter of the lid's contact height.
    const State& s = world.state();
    const double z_top = world.cell(s.t).z + p.cell.h - p.bead.radius();
    int at_lid = 0;
    for (std::size_t i = 0; i < s.size(); ++i) at_lid += s.z[i] > z_top - 0.05 * p.bead.diameter;
    std::printf("%8.3f %12.4g %12.4g %10.3g %10d\n", o.t, o.e_k, o.e_m, o.epsilon, at_lid);
  }
  return 0;
}
