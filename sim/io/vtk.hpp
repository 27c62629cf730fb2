// Design note: VTK XML PolyData files (.vtp) and ParaView collections (.pvd), written by hand.
//
// The format is small, so it is written here without VTK's library: one <VTKFile
// type="PolyData"> (version 1.0, little-endian, header_type UInt64) whose data arrays all sit
// after the XML in <AppendedData encoding="raw">, each as its values' bytes compressed with
// zlib in blocks of 64 KiB behind a header of their sizes (VTK's vtkZLibDataCompressor), or
// uncompressed behind a UInt64 byte count; the XML part points at them by byte offset.  So a
// file is the arrays' bytes and a few hundred bytes of XML, and its head is readable text (with
// a comment that says what the arrays are).  A .pvd collection lists files with their times, so ParaView opens them as
// one time series.  This writer takes plain arrays and knows nothing of beads or contacts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace magbeads::sim::vtk {

/// How the values of a DataArray are stored in the file.
enum class Type { float64, float32, int32, uint8 };

/// One named data array: tuples of `components` values, stored as `type`.
struct DataArray {
  std::string name;            ///< the array's name (the writers here put its unit in it)
  Type type = Type::float64;   ///< how its values are stored (integers must be exact in `values`)
  int components = 1;          ///< values per tuple
  std::vector<double> values;  ///< tuples one after the other
};

/// One PolyData piece: points, and cells that are vertices, lines or polygons of those points.
/// VTK orders cells as vertices, then lines, then polygons; cell_data runs over them in that order.
struct PolyData {
  std::vector<double> points;                    ///< x, y, z of each point
  Type point_type = Type::float64;               ///< float64 or float32
  std::vector<std::int32_t> verts;               ///< one vertex cell per entry: its point index
  std::vector<std::int32_t> lines;               ///< one line cell per pair of entries: its two point indices
  std::vector<std::vector<std::int32_t>> polys;  ///< one polygon cell per entry: its point indices in order
  std::vector<DataArray> point_data;             ///< one tuple per point
  std::vector<DataArray> cell_data;              ///< one tuple per cell (vertices, lines, polygons)
  std::vector<DataArray> field_data;             ///< whole-file values (e.g. TimeValue)
  std::string comment;                           ///< an XML comment after the header: units, codes (no "--")
  bool compress = true;                          ///< zlib-compress the arrays (vtkZLibDataCompressor)

  std::size_t point_count() const { return points.size() / 3; }
  std::size_t cell_count() const { return verts.size() + lines.size() / 2 + polys.size(); }
};

/// The .vtp file of d.  Throws std::invalid_argument when an array's size does not fit its
/// tuples (points, cells), a cell names a point that is not there, or the comment holds "--".
std::string format_vtp(const PolyData& d);
/// Writes format_vtp(d) to path through a temporary name beside it and a rename, so that no
/// reader ever sees half a file (write_file_atomic(); IoError when the file cannot be written).
void write_vtp(const std::string& path, const PolyData& d);

/// One file of a collection and its time.
struct PvdEntry {
  double time = 0.0;  ///< simulated time [s]
  std::string file;   ///< the file, relative to the collection's folder
};

/// The .pvd collection of entries (in their order); comment as for PolyData.
std::string format_pvd(const std::vector<PvdEntry>& entries, const std::string& comment = "");
/// The entries of a collection that format_pvd wrote (its <DataSet timestep= file=> lines).
std::vector<PvdEntry> parse_pvd(const std::string& text);

}  // namespace magbeads::sim::vtk
