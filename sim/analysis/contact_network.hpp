// Design note: the contact network of a snapshot, with each contact's overlap and normal force.
//
// The contacts are those of the analysis' contact rule (analysis.hpp, Fig. 6): beads i, j are in
// contact when |r_ij| < a (1 + tol), and, by the same rule, a bead touches a wall (the
// sandpaper's contact plane, the lid, a side wall) when the gap between its surface and the wall
// is below tol a.  Each contact carries its overlap (> 0 for beads that press into each other or
// into the wall; <= 0 for a gap within the tolerance) and the normal force of Eq. 4,
// F_n = -k_n delta - gamma_n d(delta)/dt (delta < 0 the overlap; 0 without an overlap), with the
// gamma_n of its kind (derive()) and the rate from the snapshot's velocities, the walls moving
// with the cell.  The step evaluates the same law with the mid-step velocities (world.hpp), so
// the dashpot part here, at the snapshot's synchronised velocities, differs from the step's by
// O(dt).  The sandpaper's normal is tilted by up to alpha (Eq. 6); a snapshot does not hold
// the tilts, so without them (floor_normals) the flat normal e_z is taken.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sim/analysis/analysis.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/params.hpp"

namespace magbeads::sim {

/// What a contact touches; the codes are the VTK output's `kind` values.
enum class ContactKind : std::uint8_t { bead = 0, floor = 1, lid = 2, side = 3 };

/// One contact.
struct Contact {
  int i = -1;                            ///< the bead
  int j = -1;                            ///< the other bead (i < j); -1 for a wall
  ContactKind kind = ContactKind::bead;  ///< bead-bead or the wall touched
  std::array<double, 3> wall_point{};    ///< for a wall: the point of its plane nearest to bead i's centre [m]
  double overlap = 0.0;                  ///< -delta [m]: > 0 overlapping, <= 0 a gap within the tolerance
  double normal_force = 0.0;             ///< F_n [N] of Eq. 4 (> 0 repulsive); 0 without an overlap
};

/// Contacts of a snapshot and how they were found.
struct ContactNetwork {
  std::vector<Contact> contacts;  ///< bead-bead contacts in nb's order, then the wall contacts by bead
  bool dashpot = true;            ///< false: the snapshot holds no velocities, F_n is the spring -k_n delta only
  bool floor_tilts = false;       ///< the sandpaper's tilted normals were known (else e_z)
};

/// The contacts of s (first neighbours nb, found with tolerance tol) under model m's contact
/// law (its k_n, the gamma_n of derive(m), floor_damping, the sandpaper thickness), the cell
/// moving as cell_motion(m.cell, d, s.time).  floor_normals: per bead the unit normal of its
/// current sandpaper contact (Eq. 6), or empty for e_z.
ContactNetwork contact_network(const Snapshot& s, const Neighbours& nb, const Model& m, double tol,
                               const std::vector<std::array<double, 3>>& floor_normals = {});

}  // namespace magbeads::sim
