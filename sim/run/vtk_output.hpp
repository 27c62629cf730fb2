// Design note: a run as a VTK time series, for ParaView (output.vtk, `magbeads vtk`).
//
// For every snapshot the series holds two XML PolyData files in its folder (sim/io/vtk.hpp):
//   beads_<tag>.vtp     one point (and one vertex cell) per bead, in bead-id order, lab frame,
//                       with radius, velocity, angular velocity, height above the sandpaper,
//                       the at-lid flag, chain id, first-neighbour and wall-contact counts and
//                       herringbone domain of the analysis (analysis.hpp);
//   contacts_<tag>.vtp  one line cell per contact of the analysis' contact rule
//                       (contact_network.hpp), with its normal force, overlap and kind;
// <tag> is the snapshot's number (snap_000003.xyz -> 000003), or final / failed.  beads.pvd
// and contacts.pvd list the files with their times, so ParaView opens each as one time series;
// cell.vtp holds the cell's walls (sandpaper contact plane, lid, sides) at rest.  Every name
// carries its unit (radius_m, normal_force_N) and each file opens with a comment that says
// what its arrays are.  The collections are rewritten after every file, each through a
// temporary name, so a killed run leaves a series that opens.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "sim/analysis/analysis.hpp"
#include "sim/analysis/contact_network.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/io/vtk.hpp"
#include "sim/model/params.hpp"
#include "sim/model/state.hpp"

namespace magbeads::sim {

/// The beads file of snapshot s: s carries its analysis fields (annotate(): chain, domain),
/// st is annotate()'s result, net the contacts counted per bead, xi the sandpaper thickness [m].
vtk::PolyData beads_polydata(const Snapshot& s, const Structure& st, const ContactNetwork& net, double xi);
/// The contacts file of snapshot s: its bead centres as the first s.size() points, then one
/// point per wall contact (the wall point), and one line per contact.
vtk::PolyData contacts_polydata(const Snapshot& s, const ContactNetwork& net);
/// The cell file: the walls of model m's cell at rest (z_cell = 0) as quadrilaterals with
/// their kind (ContactKind: floor at the sandpaper's contact plane z = xi, lid at z = h, four
/// sides unless periodic).
vtk::PolyData cell_polydata(const Model& m);

/// Per bead in id order, the unit normal of its current sandpaper contact (State::floor_n*,
/// Eq. 6), e_z for a bead that touches no sandpaper.
std::vector<std::array<double, 3>> floor_normals(const State& s);

/// The tag of a snapshot's files: "snap_000003.xyz" -> "000003", "final.xyz" -> "final".
std::string vtk_tag(const std::string& xyz_name);

/// The VTK series of a run in folder dir (which must exist).
class VtkSeries {
 public:
  /// A series of model m's snapshots, contacts found with tolerance contact_tol (analysis.contact_tol).
  VtkSeries(std::string dir, const Model& m, double contact_tol);

  /// Writes cell.vtp.
  void write_cell() const;
  /// Continues the series of a resumed run: the collections' entries of the snapshots numbered
  /// below `snapshots` (the checkpoint's RunCursor::snapshots) stay, later ones go.
  void resume(int snapshots);
  /// Writes beads_<tag>.vtp and contacts_<tag>.vtp of snapshot s and rewrites the collections;
  /// they list it when its time is after the last one listed (a final snapshot at the time
  /// of the last numbered one is written but not listed twice).  floor_normals: per bead the
  /// sandpaper normal of its contact (floor_normals()), or empty for e_z.
  void add(const std::string& tag, const Snapshot& s, const std::vector<std::array<double, 3>>& floor_normals = {});

  /// The tags listed so far, in time order, and their times [s].
  const std::vector<std::string>& tags() const { return tags_; }
  const std::vector<double>& times() const { return times_; }

 private:
  void write_collections() const;

  std::string dir_;
  Model model_;
  double tol_;
  std::vector<std::string> tags_;
  std::vector<double> times_;
};

}  // namespace magbeads::sim
