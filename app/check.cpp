#include "app/check.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>

#include "sim/physics/forces.hpp"
#include "sim/physics/stability.hpp"

namespace magbeads::app {

void print_check(const sim::Params& p, std::ostream& out) {
  using namespace sim;
  const Derived d = derive(p);
  const double dt = p.run.dt;
  const double a = p.bead.diameter;
  const DipoleLaw law = DipoleLaw::make(d.b_max, d.moment_per_tesla, p.magnetic.cutoff);
  const double fmax = 2.0 * law.k / std::pow(a, 4);
  out << std::setprecision(6);
  out << "beads                 N = " << p.init.n << " (init."
      << (p.init.kind == InitParams::Kind::random    ? "random"
          : p.init.kind == InitParams::Kind::lattice ? "lattice"
          : p.init.kind == InitParams::Kind::file    ? "file"
                                                     : "idealized")
      << ")\n";
  out << "area fraction         phi = N pi a^2 / (4 Lx Ly) = "
      << p.init.n * constants::pi * a * a / (4.0 * p.cell.lx * p.cell.ly) << "\n";
  out << "bead mass             m = " << d.mass << " kg, I = " << d.inertia << " kg m^2\n";
  out << "drive                 A = " << d.amplitude << " m (Gamma = " << p.cell.gamma << ", f = " << p.cell.frequency
      << " Hz)\n";
  out << "effective gap         h - xi = " << p.cell.h - p.cell.sandpaper_thickness
      << " m = " << (p.cell.h - p.cell.sandpaper_thickness) / a << " a\n";
  out << "gamma_n               bead-bead " << d.gamma_bead << " kg/s, floor " << d.gamma_floor << ", lid "
      << d.gamma_lid << ", side " << d.gamma_side << " kg/s (Eq. 4)\n";
  out << "contact time          bead-bead " << d.contact_time_bead << " s, bead-wall " << d.contact_time_wall << " s\n";
  out << "dipole moment         m(B_max = " << d.b_max * 1e4 << " G) = " << d.moment_per_tesla * d.b_max
      << " A m^2 (Eq. 1)\n";
  out << "stacked-pair force    2K/a^4 = " << fmax << " N at B_max (Eq. 2); static overlap "
      << (fmax + d.mass * p.run.gravity) / p.contact.k_n / a << " a\n";
  const Margins mg = stability_margins(p);
  out << "stability margins (dt = " << dt << " s; sim/physics/stability.hpp, docs/stability.md):\n"
      << format_margins(mg);
  out << "energy bound          " << kinetic_energy_bound(p, p.init.speed) << " J per bead (100 x the plausible "
      << plausible_kinetic_energy(p, p.init.speed) << " J): a run stops beyond it (exit 3)\n";
  if (!mg.stable()) out << "UNSTABLE              the margins above marked TOO are not met (--allow-unstable)\n";
  out << "steps                 " << std::llround(p.run.duration / dt) << " for " << p.run.duration << " s\n";
}

}  // namespace magbeads::app
