// The contact network: the analysis' contact rule, and Eq. 4's normal force of each contact.
#include "sim/analysis/contact_network.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/analysis/analysis.hpp"

namespace magbeads::sim {
namespace {

// A still cell (Gamma = 0: the walls do not move) with the calibrated contact law.
Model still_cell() {
  Model m;
  m.cell.gamma = 0.0;
  return m;
}

Snapshot cell_snapshot(const Model& m) {
  Snapshot s;
  s.lx = m.cell.lx;
  s.ly = m.cell.ly;
  s.h = m.cell.h;
  s.diameter = m.bead.diameter;
  return s;
}

void add_bead(Snapshot& s, std::array<double, 3> r, std::array<double, 3> v) {
  s.pos.push_back(r);
  s.vel.push_back(v);
  s.omega.push_back({0.0, 0.0, 0.0});
}

const Contact* find(const ContactNetwork& net, int i, int j, ContactKind kind) {
  for (const Contact& c : net.contacts)
    if (c.i == i && c.j == j && c.kind == kind) return &c;
  return nullptr;
}

TEST(ContactNetwork, BeadPairsFollowTheRuleAndEq4) {
  const Model m = still_cell();
  const Derived d = derive(m);
  const double a = m.bead.diameter, z = 0.9e-3;  // mid-cell: no wall within reach
  Snapshot s = cell_snapshot(m);
  add_bead(s, {5e-3, 6e-3, z}, {0.01, 0.0, 0.0});
  add_bead(s, {5e-3 + 0.99 * a, 6e-3, z}, {-0.01, 0.0, 0.0});  // 10 um overlap, approaching at 0.02 m/s
  add_bead(s, {5e-3 + 2.0 * a, 6e-3, z}, {0.0, 0.0, 0.0});     // 1.01 a from bead 1: a contact, no force
  add_bead(s, {5e-3 + 3.03 * a, 6e-3, z}, {0.0, 0.0, 0.0});    // 1.03 a from bead 2: none
  const Neighbours nb = first_neighbours(s, 0.02);
  const ContactNetwork net = contact_network(s, nb, m, 0.02);
  ASSERT_EQ(net.contacts.size(), 2u);
  const Contact* c = find(net, 0, 1, ContactKind::bead);
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->overlap, 0.01 * a, 1e-15);
  // F_n = -k_n delta - gamma_n d(delta)/dt, delta = -10 um, d(delta)/dt = -0.02 m/s.
  EXPECT_NEAR(c->normal_force, m.contact.k_n * 0.01 * a + d.gamma_bead * 0.02, 1e-12);
  EXPECT_GT(d.gamma_bead * 0.02, 1e-6);  // the dashpot part is there to be seen
  const Contact* near = find(net, 1, 2, ContactKind::bead);
  ASSERT_NE(near, nullptr);
  EXPECT_NEAR(near->overlap, -0.01 * a, 1e-15);
  EXPECT_EQ(near->normal_force, 0.0);
  EXPECT_TRUE(net.dashpot);
  EXPECT_FALSE(net.floor_tilts);
}

TEST(ContactNetwork, WallsFloorLidAndSides) {
  const Model m = still_cell();
  const Derived d = derive(m);
  const double R = m.bead.radius(), xi = m.cell.sandpaper_thickness, h = m.cell.h;
  Snapshot s = cell_snapshot(m);
  add_bead(s, {3e-3, 3e-3, xi + R - 2e-6}, {0.0, 0.0, -0.05});       // 2 um into the sandpaper, falling
  add_bead(s, {6e-3, 6e-3, h - R - 1e-6}, {0.0, 0.0, 0.0});          // 1 um short of the lid: within reach
  add_bead(s, {R - 3e-6, 9e-3, xi + R + 0.1e-3}, {-0.1, 0.0, 0.0});  // 3 um into the side x = 0
  const ContactNetwork net = contact_network(s, first_neighbours(s), m, 0.02);
  ASSERT_EQ(net.contacts.size(), 3u);
  const Contact* floor = find(net, 0, -1, ContactKind::floor);
  ASSERT_NE(floor, nullptr);
  EXPECT_NEAR(floor->overlap, 2e-6, 1e-15);
  EXPECT_NEAR(floor->normal_force, m.contact.k_n * 2e-6 + d.gamma_floor * 0.05, 1e-12);
  EXPECT_EQ(floor->wall_point, (std::array<double, 3>{3e-3, 3e-3, xi}));
  const Contact* lid = find(net, 1, -1, ContactKind::lid);
  ASSERT_NE(lid, nullptr);
  EXPECT_NEAR(lid->overlap, -1e-6, 1e-15);
  EXPECT_EQ(lid->normal_force, 0.0);
  EXPECT_EQ(lid->wall_point[2], h);
  const Contact* side = find(net, 2, -1, ContactKind::side);
  ASSERT_NE(side, nullptr);
  EXPECT_NEAR(side->normal_force, m.contact.k_n * 3e-6 + d.gamma_side * 0.1, 1e-12);
  EXPECT_EQ(side->wall_point, (std::array<double, 3>{0.0, 9e-3, xi + R + 0.1e-3}));

  // Periodic sides have no walls.
  s.periodic = true;
  const ContactNetwork periodic = contact_network(s, first_neighbours(s), m, 0.02);
  EXPECT_EQ(periodic.contacts.size(), 2u);
  EXPECT_EQ(find(periodic, 2, -1, ContactKind::side), nullptr);
}

TEST(ContactNetwork, TiltedSandpaperAndMovingCell) {
  Model m;  // the calibrated drive: the walls move at v_cell = A omega cos(omega t)
  const Derived d = derive(m);
  const double R = m.bead.radius(), xi = m.cell.sandpaper_thickness;
  Snapshot s = cell_snapshot(m);
  s.time = 0.0;
  add_bead(s, {3e-3, 3e-3, xi + R - 2e-6}, {0.02, 0.0, -0.05});
  const double v_cell = d.amplitude * d.omega;  // cos(0) = 1
  ASSERT_GT(v_cell, 1e-3);
  const double t = 0.04, nx = std::sin(t), nz = std::cos(t);
  const ContactNetwork net = contact_network(s, first_neighbours(s), m, 0.02, {{nx, 0.0, nz}});
  ASSERT_EQ(net.contacts.size(), 1u);
  EXPECT_TRUE(net.floor_tilts);
  // d(delta)/dt along the tilted normal, the bead's velocity relative to the moving floor.
  const double rate = 0.02 * nx + (-0.05 - v_cell) * nz;
  EXPECT_NEAR(net.contacts[0].normal_force, m.contact.k_n * 2e-6 - d.gamma_floor * rate, 1e-12);

  // Without velocities the force is the spring's, and the network says so.
  s.vel.clear();
  const ContactNetwork spring = contact_network(s, first_neighbours(s), m, 0.02);
  EXPECT_FALSE(spring.dashpot);
  EXPECT_NEAR(spring.contacts[0].normal_force, m.contact.k_n * 2e-6, 1e-15);
}

}  // namespace
}  // namespace magbeads::sim
