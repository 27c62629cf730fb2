// A run as a VTK time series; see vtk_output.hpp.
#include "sim/run/vtk_output.hpp"

#include "sim/io/file_io.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace magbeads::sim {

namespace fs = std::filesystem;

namespace {

using vtk::DataArray;
using vtk::Type;

// A vector quantity of every bead (empty when the snapshot has none).
DataArray vector_array(std::string name, const std::vector<std::array<double, 3>>& v) {
  DataArray a{std::move(name), Type::float64, 3, {}};
  a.values.reserve(3 * v.size());
  for (const auto& x : v) a.values.insert(a.values.end(), x.begin(), x.end());
  return a;
}

// The scalars every file of a time step carries: its time (TimeValue, the name ParaView shows).
std::vector<DataArray> time_fields(const Snapshot& s) {
  return {{"TimeValue", Type::float64, 1, {s.time}},
          {"B_T", Type::float64, 1, {s.b}},
          {"z_cell_m", Type::float64, 1, {s.z_cell}}};
}

const char* kBeadsComment =
    "magbeads beads: one point and one vertex cell per bead, in bead-id order; SI units.\n"
    "Points: bead centres [m], lab frame (the cell bottom is at z_cell(t)).\n"
    "Point data: radius_m [m]; velocity_m_per_s [m/s]; angular_velocity_rad_per_s [rad/s];\n"
    "  force_N [N] (total force, when the run writes forces); height_m [m]: centre height above\n"
    "  the sandpaper's contact plane, z - z_cell - xi (a/2 for a bead resting on it);\n"
    "  at_lid [1]: 1 when the centre is above (xi + h) / 2, halfway between floor and lid, else 0;\n"
    "  chain [1]: connected component of the first-neighbour graph, |r_ij| < a (1 + tol);\n"
    "  contacts [1]: first neighbours (bead-bead lines of the contacts file);\n"
    "  wall_contacts [1]: floor, lid and side lines of the contacts file;\n"
    "  domain [1]: herringbone domain 0, 1, 2 of the wedges (Sec. V), -1 for none.\n"
    "Field data: TimeValue [s]; B_T [T], the field B(t); z_cell_m [m], the cell bottom's height.";

const char* kContactsComment =
    "magbeads contacts: one line cell per contact of the analysis' rule (a gap below tol a:\n"
    "  |r_ij| < a (1 + tol) between beads, likewise to a wall); SI units.\n"
    "Points: the bead centres in bead-id order [m], then one point per wall contact on the wall's\n"
    "  plane under (or beside) the bead. A bead-bead line joins two centres, a wall line a centre\n"
    "  and its wall point.\n"
    "Cell data: normal_force_N [N]: Eq. 4, -k_n delta - gamma_n d(delta)/dt at the snapshot's\n"
    "  positions and velocities (delta < 0 the overlap; 0 without one; > 0 repulsive);\n"
    "  overlap_m [m]: -delta, > 0 overlapping, <= 0 a gap within the tolerance;\n"
    "  kind: 0 bead-bead, 1 floor (sandpaper), 2 lid, 3 side wall.\n"
    "Field data: TimeValue [s]; B_T [T]; z_cell_m [m]; dashpot [1]: 1 when normal_force_N holds\n"
    "  the dashpot (velocities known), 0 for the spring only; floor_tilts [1]: 1 when the\n"
    "  sandpaper's tilted normals (Eq. 6) entered the floor's dashpot rate, 0 for e_z.";

const char* kCellComment =
    "magbeads cell: its walls at rest (z_cell = 0) as quadrilaterals; SI units [m].\n"
    "The floor is the sandpaper's contact plane z = xi, the lid z = h; the side walls are absent\n"
    "for periodic sides. The cell moves as z_cell(t) (each beads file's z_cell_m field).\n"
    "Cell data: kind: 1 floor (sandpaper), 2 lid, 3 side wall (the contacts' kind codes).\n"
    "Field data: lx_m, ly_m, h_m, sandpaper_thickness_m [m].";

const char* kCollectionComment =
    "magbeads: one file per time step (timestep in s of simulated time); open this collection\n"
    "in ParaView to see the run as a time series.";

}  // namespace

vtk::PolyData beads_polydata(const Snapshot& s, const Structure& st, const ContactNetwork& net, double xi) {
  const std::size_t n = s.size();
  vtk::PolyData d;
  d.comment = kBeadsComment;
  d.points.reserve(3 * n);
  for (const auto& p : s.pos) d.points.insert(d.points.end(), p.begin(), p.end());
  d.verts.resize(n);
  for (std::size_t i = 0; i < n; ++i) d.verts[i] = static_cast<std::int32_t>(i);
  d.field_data = time_fields(s);

  d.point_data.push_back({"radius_m", Type::float64, 1, std::vector<double>(n, 0.5 * s.diameter)});
  if (!s.vel.empty()) d.point_data.push_back(vector_array("velocity_m_per_s", s.vel));
  if (!s.omega.empty()) d.point_data.push_back(vector_array("angular_velocity_rad_per_s", s.omega));
  if (!s.force.empty()) d.point_data.push_back(vector_array("force_N", s.force));
  DataArray height{"height_m", Type::float64, 1, {}}, lid{"at_lid", Type::uint8, 1, {}};
  const std::vector<char> at_lid = lid_beads(s, xi);
  for (std::size_t i = 0; i < n; ++i) {
    height.values.push_back(s.pos[i][2] - s.z_cell - xi);
    lid.values.push_back(at_lid[i] ? 1.0 : 0.0);
  }
  d.point_data.push_back(std::move(height));
  d.point_data.push_back(std::move(lid));
  DataArray chain{"chain", Type::int32, 1, {}}, domain{"domain", Type::int32, 1, {}};
  DataArray contacts{"contacts", Type::int32, 1, {}}, walls{"wall_contacts", Type::int32, 1, std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    chain.values.push_back(st.chain.id[i]);
    domain.values.push_back(st.domain[i]);
    contacts.values.push_back(static_cast<double>(st.neighbours.adjacency[i].size()));
  }
  for (const Contact& c : net.contacts)
    if (c.kind != ContactKind::bead) walls.values[static_cast<std::size_t>(c.i)] += 1.0;
  d.point_data.push_back(std::move(chain));
  d.point_data.push_back(std::move(contacts));
  d.point_data.push_back(std::move(walls));
  d.point_data.push_back(std::move(domain));
  return d;
}

vtk::PolyData contacts_polydata(const Snapshot& s, const ContactNetwork& net) {
  vtk::PolyData d;
  d.comment = kContactsComment;
  for (const auto& p : s.pos) d.points.insert(d.points.end(), p.begin(), p.end());
  DataArray force{"normal_force_N", Type::float64, 1, {}}, overlap{"overlap_m", Type::float64, 1, {}};
  DataArray kind{"kind", Type::uint8, 1, {}};
  for (const Contact& c : net.contacts) {
    std::int32_t other = c.j;
    if (c.kind != ContactKind::bead) {
      other = static_cast<std::int32_t>(d.point_count());
      d.points.insert(d.points.end(), c.wall_point.begin(), c.wall_point.end());
    }
    d.lines.push_back(c.i);
    d.lines.push_back(other);
    force.values.push_back(c.normal_force);
    overlap.values.push_back(c.overlap);
    kind.values.push_back(static_cast<double>(c.kind));
  }
  d.cell_data = {std::move(force), std::move(overlap), std::move(kind)};
  d.field_data = time_fields(s);
  d.field_data.push_back({"dashpot", Type::uint8, 1, {net.dashpot ? 1.0 : 0.0}});
  d.field_data.push_back({"floor_tilts", Type::uint8, 1, {net.floor_tilts ? 1.0 : 0.0}});
  return d;
}

vtk::PolyData cell_polydata(const Model& m) {
  const double lx = m.cell.lx, ly = m.cell.ly, h = m.cell.h, xi = m.cell.sandpaper_thickness;
  vtk::PolyData d;
  d.comment = kCellComment;
  // Corners 0-3 on the sandpaper's plane, 4-7 under the lid, counter-clockwise seen from above.
  for (const double z : {xi, h})
    for (const auto& [x, y] : {std::pair{0.0, 0.0}, {lx, 0.0}, {lx, ly}, {0.0, ly}})
      d.points.insert(d.points.end(), {x, y, z});
  DataArray kind{"kind", Type::uint8, 1, {}};
  d.polys.push_back({0, 1, 2, 3});
  kind.values.push_back(static_cast<double>(ContactKind::floor));
  d.polys.push_back({4, 5, 6, 7});
  kind.values.push_back(static_cast<double>(ContactKind::lid));
  if (!m.cell.periodic)
    for (std::int32_t k = 0; k < 4; ++k) {
      d.polys.push_back({k, (k + 1) % 4, (k + 1) % 4 + 4, k + 4});
      kind.values.push_back(static_cast<double>(ContactKind::side));
    }
  d.cell_data = {std::move(kind)};
  d.field_data = {{"lx_m", Type::float64, 1, {lx}},
                  {"ly_m", Type::float64, 1, {ly}},
                  {"h_m", Type::float64, 1, {h}},
                  {"sandpaper_thickness_m", Type::float64, 1, {xi}}};
  return d;
}

std::vector<std::array<double, 3>> floor_normals(const State& s) {
  std::vector<std::array<double, 3>> n(s.size(), {0.0, 0.0, 1.0});
  for (std::size_t i = 0; i < s.size() && i < s.floor_contact.size(); ++i)
    if (s.floor_contact[i]) n[i] = {s.floor_nx[i], s.floor_ny[i], s.floor_nz[i]};
  return n;
}

std::string vtk_tag(const std::string& xyz_name) {
  std::string t = fs::path(xyz_name).stem().string();
  if (t.rfind("snap_", 0) == 0) t = t.substr(5);
  return t;
}

VtkSeries::VtkSeries(std::string dir, const Model& m, double contact_tol)
    : dir_(std::move(dir)), model_(m), tol_(contact_tol) {}

void VtkSeries::write_cell() const { vtk::write_vtp((fs::path(dir_) / "cell.vtp").string(), cell_polydata(model_)); }

void VtkSeries::resume(int snapshots) {
  tags_.clear();
  times_.clear();
  std::ifstream f(fs::path(dir_) / "beads.pvd", std::ios::binary);
  if (!f) return;  // killed before its first file
  std::ostringstream text;
  text << f.rdbuf();
  for (const vtk::PvdEntry& e : vtk::parse_pvd(text.str())) {
    // beads_000003.vtp: snapshot 3, kept when the checkpoint had written it.
    const std::string tag = vtk_tag(e.file.substr(e.file.find('_') + 1));
    int k = -1;
    const auto [ptr, ec] = std::from_chars(tag.data(), tag.data() + tag.size(), k);
    if (ec != std::errc() || ptr != tag.data() + tag.size() || k >= snapshots) continue;
    tags_.push_back(tag);
    times_.push_back(e.time);
  }
}

void VtkSeries::add(const std::string& tag, const Snapshot& s, const std::vector<std::array<double, 3>>& normals) {
  Snapshot annotated = s;
  const Structure st = annotate(annotated, tol_);
  const ContactNetwork net = contact_network(annotated, st.neighbours, model_, tol_, normals);
  const fs::path dir(dir_);
  vtk::write_vtp((dir / ("beads_" + tag + ".vtp")).string(),
                 beads_polydata(annotated, st, net, model_.cell.sandpaper_thickness));
  vtk::write_vtp((dir / ("contacts_" + tag + ".vtp")).string(), contacts_polydata(annotated, net));
  if (!times_.empty() && !(s.time > times_.back())) return;
  tags_.push_back(tag);
  times_.push_back(s.time);
  write_collections();
}

void VtkSeries::write_collections() const {
  for (const std::string kind : {"beads", "contacts"}) {
    std::vector<vtk::PvdEntry> entries;
    for (std::size_t k = 0; k < tags_.size(); ++k) entries.push_back({times_[k], kind + "_" + tags_[k] + ".vtp"});
    write_file_atomic((fs::path(dir_) / (kind + ".pvd")).string(),
                      vtk::format_pvd(entries, std::string(kCollectionComment)));
  }
}

}  // namespace magbeads::sim
