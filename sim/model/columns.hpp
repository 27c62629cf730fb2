// The columns of observables.csv and structure.csv, by name: what a film's strip chart may plot
// (ChartSpec::column).  The scene loader checks a chart's column against this list and the
// renderer reads the files by it; a test checks that the files a run writes have exactly these
// headers.  A column's unit is its name's suffix (_s, _T, _m, _J; none: a ratio or a count).
#pragma once

#include "sim/model/params.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace magbeads::sim {

/// The file a column belongs to.
enum class ColumnFile {
  observables,  ///< observables.csv: a row every output.observables_interval
  structure,    ///< structure.csv: a row every analysis.interval inside analysis.window (analysis.structure)
};

/// One column of observables.csv or structure.csv.
struct Column {
  std::string name;  ///< the header's name, e.g. "B_T", "lid_fraction"
  ColumnFile file;   ///< where it is
};

/// Every column of the two files, in file order (t_s and B_T once, as observables.csv's).
inline const std::vector<Column>& chart_columns() {
  static const std::vector<Column> cols = [] {
    std::vector<Column> c;
    for (const char* n : {"t_s", "B_T", "z_cell_m", "E_k_J", "E_m_J", "epsilon", "ke_trans_J", "ke_rot_J",
                          "u_magnetic_J", "central_beads", "contacts", "wall_contacts", "max_overlap_over_a"})
      c.push_back({n, ColumnFile::observables});
    for (const char* n : {"dz_m", "dz_std_m", "drho_m", "drho_std_m", "dz_over_a", "drho_over_a", "pairs", "N_c",
                          "N_c_std", "N_c_bead", "chains", "triangles", "wedges", "lid_beads", "lid_fraction", "stars",
                          "star_beads", "star_bead_fraction", "upright_fraction"})
      c.push_back({n, ColumnFile::structure});
    for (int k = 1; k < 12; ++k) c.push_back({"chain_size_" + std::to_string(k), ColumnFile::structure});
    for (const char* n : {"chain_size_12_or_more", "long_chain_beads", "g_peak1_over_a", "g_peak1_height",
                          "g_peak2_over_a", "g_peak2_height", "g_peak2_over_drho", "g_peak_ratio"})
      c.push_back({n, ColumnFile::structure});
    return c;
  }();
  return cols;
}

/// The column of that name, or nullptr.
inline const Column* find_column(const std::string& name) {
  const auto& cols = chart_columns();
  const auto it = std::find_if(cols.begin(), cols.end(), [&](const Column& c) { return c.name == name; });
  return it == cols.end() ? nullptr : &*it;
}

/// The value range [lo, hi] (SI) of a column that the scene fixes before the run: B_T from 0 to
/// the schedule's largest |B| (1 G without a field), z_cell_m within +-A, t_s within
/// run.duration, fractions (..._fraction) within [0, 1].  Other columns have none: a chart of
/// them needs its own range.
inline std::optional<std::array<double, 2>> chart_known_range(const Params& p, const std::string& column) {
  if (column == "B_T") {
    double b = 0.0;
    for (const FieldPoint& q : p.field.points) b = std::max(b, std::fabs(q.b));
    return std::array<double, 2>{0.0, b > 0.0 ? b : 1e-4};
  }
  if (column == "z_cell_m") {
    const double a = p.cell.amplitude(p.run.gravity);
    if (a > 0.0) return std::array<double, 2>{-a, a};
  }
  if (column == "t_s") return std::array<double, 2>{0.0, p.run.duration};
  const std::string suffix = "_fraction";
  if (column.size() > suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0)
    return std::array<double, 2>{0.0, 1.0};
  return std::nullopt;
}

}  // namespace magbeads::sim
