// A one-line test context: a World made of a few beads placed by hand.
//
// isolated_params() switches off everything a closed-form test does not want
// (gravity, the drive, the field, side walls) and opens a tall gap, so that a
// bead placed at mid_z() touches nothing; a test then turns back on exactly
// the physics it checks.  make_world() fills a State by hand (State::resize,
// then the fields) and builds World(p, s), which evaluates the first forces.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "sim/model/params.hpp"
#include "sim/model/state.hpp"
#include "sim/physics/world.hpp"

namespace magbeads::sim::test {

/// One bead of a hand-made state: position [m], velocity [m/s], angular velocity [rad/s].
struct Bead {
  double x = 0.0, y = 0.0, z = 0.0;
  double vx = 0.0, vy = 0.0, vz = 0.0;
  double wx = 0.0, wy = 0.0, wz = 0.0;
};

/// Defaults with no gravity, no drive (gamma = 0, so z_cell = 0), B = 0, periodic
/// sides on a 50 mm x 50 mm cell, a 10 mm gap, one thread, the dipole sum every step.
inline Params isolated_params() {
  Params p;
  p.run.gravity = 0.0;
  p.cell.gamma = 0.0;
  p.field.points = {{0.0, 0.0}};
  p.cell.periodic = true;
  p.cell.lx = 50e-3;
  p.cell.ly = 50e-3;
  p.cell.h = 10e-3;
  p.run.threads = 1;
  p.magnetic.far_every = 1;  // the paper's direct sum every step; tests of the split (mts_test) set theirs
  // The paper's truncated pair sum (r_c = 10 a, nothing beyond): closed forms and LAMMPS
  // checks are of the pair law; the mean-field tail has its own tests (tail_test).
  p.magnetic.cutoff = 10e-3;
  p.magnetic.tail = MagneticParams::Tail::none;
  return p;
}

/// Centre height [m] halfway between the floor contact plane (z_cell + xi) and the lid (z_cell + h),
/// for a cell at rest (gamma = 0).
inline double mid_z(const Params& p) { return 0.5 * (p.cell.sandpaper_thickness + p.cell.h); }

/// State holding `beads`, clock at t0 [s], generator seeded by p.run.seed.
inline State make_state(const Params& p, const std::vector<Bead>& beads, double t0 = 0.0) {
  State s;
  s.rng = Rng(p.run.seed);
  s.resize(beads.size());
  for (std::size_t i = 0; i < beads.size(); ++i) {
    const Bead& b = beads[i];
    s.x[i] = b.x;
    s.y[i] = b.y;
    s.z[i] = b.z;
    s.vx[i] = b.vx;
    s.vy[i] = b.vy;
    s.vz[i] = b.vz;
    s.wx[i] = b.wx;
    s.wy[i] = b.wy;
    s.wz[i] = b.wz;
  }
  s.t = t0;
  return s;
}

/// World(p, s) with s made of `beads` (forces of the first evaluation are in state().f*).
inline World make_world(const Params& p, const std::vector<Bead>& beads) { return World(p, make_state(p, beads)); }

/// Bitwise equality of two doubles (-0.0 != 0.0).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace magbeads::sim::test
