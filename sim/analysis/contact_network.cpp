// The contact network of a snapshot; see contact_network.hpp.
#include "sim/analysis/contact_network.hpp"

#include <cmath>

#include "sim/physics/forces.hpp"
#include "sim/physics/laws.hpp"
#include "sim/physics/neighbour.hpp"

namespace magbeads::sim {

namespace {

// A bead's velocity relative to the walls, which move vertically with the cell [m/s].
std::array<double, 3> wall_relative_velocity(const Snapshot& s, int i, double v_cell) {
  if (s.vel.empty()) return {0.0, 0.0, 0.0};
  return {s.vel[i][0], s.vel[i][1], s.vel[i][2] - v_cell};
}

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The wall contacts of one bead under the contact rule (a gap below tol a), appended to out.
struct WallRule {
  const Snapshot& s;
  const Model& m;
  const Derived& d;
  const std::vector<std::array<double, 3>>& floor_normals;
  double reach;   // tol a [m]: the largest gap that counts as a contact
  double v_cell;  // dz_cell/dt [m/s]

  // One wall with its unit normal n into the bead, gap delta [m] and dashpot rate.
  void add(int i, ContactKind kind, double gamma, double delta, double rate, std::array<double, 3> at,
           std::vector<Contact>& out) const {
    if (!(delta < reach)) return;
    Contact c;
    c.i = i;
    c.kind = kind;
    c.wall_point = at;
    c.overlap = -delta;
    const ContactLaw law{m.contact.k_n, gamma, 0.0, 0.0};
    c.normal_force = delta < 0.0 ? law.normal(delta, rate) : 0.0;
    out.push_back(c);
  }

  void bead(int i, std::vector<Contact>& out) const {
    const double radius = 0.5 * s.diameter;
    const auto& r = s.pos[i];
    const std::array<double, 3> v = wall_relative_velocity(s, i, v_cell);
    // The sandpaper: overlap measured from its flat contact plane, xi above the cell bottom
    // (Sec. II B); the dashpot's rate along the tilted normal, or vertical (contact.floor_damping).
    const double z_floor = s.z_cell + m.cell.sandpaper_thickness;
    const std::array<double, 3> n = floor_normals.empty() ? std::array<double, 3>{0.0, 0.0, 1.0} : floor_normals[i];
    const double floor_rate = m.contact.floor_damping == ContactParams::FloorDamping::vertical ? v[2] : dot(v, n);
    add(i, ContactKind::floor, d.gamma_floor, (r[2] - z_floor) - radius, floor_rate, {r[0], r[1], z_floor}, out);
    // The smooth lid at h, normal -e_z.
    const double z_lid = s.z_cell + s.h;
    add(i, ContactKind::lid, d.gamma_lid, (z_lid - r[2]) - radius, -v[2], {r[0], r[1], z_lid}, out);
    if (s.periodic) return;
    // Smooth side walls at x = 0, Lx and y = 0, Ly.
    add(i, ContactKind::side, d.gamma_side, r[0] - radius, v[0], {0.0, r[1], r[2]}, out);
    add(i, ContactKind::side, d.gamma_side, (s.lx - r[0]) - radius, -v[0], {s.lx, r[1], r[2]}, out);
    add(i, ContactKind::side, d.gamma_side, r[1] - radius, v[1], {r[0], 0.0, r[2]}, out);
    add(i, ContactKind::side, d.gamma_side, (s.ly - r[1]) - radius, -v[1], {r[0], s.ly, r[2]}, out);
  }
};

}  // namespace

ContactNetwork contact_network(const Snapshot& s, const Neighbours& nb, const Model& m, double tol,
                               const std::vector<std::array<double, 3>>& floor_normals) {
  const Derived d = derive(m);
  ContactNetwork net;
  net.dashpot = !s.vel.empty();
  net.floor_tilts = !floor_normals.empty();
  const double a = s.diameter;
  const Box box{s.lx, s.ly, s.periodic};
  const ContactLaw bead_law{m.contact.k_n, d.gamma_bead, 0.0, 0.0};
  // Bead-bead (Eq. 3-4): delta = |r_ij| - a, d(delta)/dt = (v_j - v_i) . n with n from i to j.
  for (const auto& [i, j] : nb.pairs) {
    double dx = s.pos[j][0] - s.pos[i][0], dy = s.pos[j][1] - s.pos[i][1];
    const double dz = s.pos[j][2] - s.pos[i][2];
    displacement(box, dx, dy);
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    Contact c;
    c.i = i;
    c.j = j;
    c.overlap = a - r;
    if (r < a && r > 0.0) {
      double rate = 0.0;
      if (net.dashpot)
        rate =
            ((s.vel[j][0] - s.vel[i][0]) * dx + (s.vel[j][1] - s.vel[i][1]) * dy + (s.vel[j][2] - s.vel[i][2]) * dz) /
            r;
      c.normal_force = bead_law.normal(r - a, rate);
    }
    net.contacts.push_back(c);
  }
  const WallRule walls{s, m, d, floor_normals, tol * a, cell_motion(m.cell, d, s.time).v};
  for (int i = 0; i < static_cast<int>(s.size()); ++i) walls.bead(i, net.contacts);
  return net;
}

}  // namespace magbeads::sim
