// Extended-XYZ snapshots: what a run writes and what `render`/`analyze` read.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace magbeads::sim {

/// A plain copy of the beads at one instant, in the lab frame, ordered by bead id.
struct Snapshot {
  double time = 0.0;       ///< t [s]
  double b = 0.0;          ///< B(t) [T]
  double z_cell = 0.0;     ///< z_cell(t) [m], height of the cell bottom (floor without sandpaper) in the lab frame
  double lx = 0.0;         ///< Lx [m]
  double ly = 0.0;         ///< Ly [m]
  double h = 0.0;          ///< h [m]
  double diameter = 1e-3;  ///< a [m]
  bool periodic = false;   ///< periodic sides
  std::vector<std::array<double, 3>> pos;    ///< positions [m], lab frame
  std::vector<std::array<double, 3>> vel;    ///< velocities [m/s] (may be empty)
  std::vector<std::array<double, 3>> omega;  ///< angular velocities [rad/s] (may be empty)
  std::vector<std::array<double, 3>> force;  ///< total forces [N] (may be empty)
  /// Extra per-bead scalar columns (for example "domain", "chain"), written as R:1 (or I:1 for ints stored as double).
  std::map<std::string, std::vector<double>> fields;

  std::size_t size() const { return pos.size(); }
};

/// Error reading an extended-XYZ file; what() is "file:line: message".
struct XyzError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes s as one extended-XYZ frame (Lattice, Origin, Properties, Time, B, pbc), to a
/// temporary name beside path, then renames it, so no reader ever sees half a file
/// (write_file_atomic: throws IoError, leaving no temporary file).
void write_xyz(const std::string& path, const Snapshot& s);
/// Formats s as one extended-XYZ frame.
std::string format_xyz(const Snapshot& s);
/// Reads the first frame of an extended-XYZ file (species, pos required; velo, omega, force
/// and extra R:1 / I:1 columns optional).  Throws XyzError naming file and line ("file:0:
/// cannot open the snapshot: <strerror> (<errno name>)" when it cannot be read).
Snapshot read_xyz(const std::string& path);
/// Parses extended-XYZ text; name is used in error messages.
Snapshot parse_xyz(const std::string& text, const std::string& name);

}  // namespace magbeads::sim
