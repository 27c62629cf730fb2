// VTK XML PolyData and ParaView collections; see vtk.hpp.
#include "sim/io/vtk.hpp"

#include "sim/io/file_io.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace magbeads::sim::vtk {

static_assert(std::endian::native == std::endian::little, "the files say byte_order=\"LittleEndian\"");

namespace {

const char* type_name(Type t) {
  switch (t) {
    case Type::float64: return "Float64";
    case Type::float32: return "Float32";
    case Type::int32: return "Int32";
    case Type::uint8: return "UInt8";
  }
  return "Float64";
}

// Shortest text that reads back as exactly v.
std::string number(double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void check_comment(const std::string& comment) {
  if (comment.find("--") != std::string::npos || (!comment.empty() && comment.back() == '-'))
    throw std::invalid_argument("vtk: an XML comment may not hold \"--\" or end with \"-\"");
}

// The appended block: every array in the order the XML names them.  Raw: its byte count
// (UInt64) and its bytes.  Compressed (vtkZLibDataCompressor): a header of UInt64s, the number
// of blocks, the block size, the size of a partial last block (0: none) and each block's
// compressed size, then the blocks, each the zlib stream of block-size bytes of the array.
class Appended {
 public:
  explicit Appended(bool compress) : compress_(compress) {}

  // Appends values as type t; returns the array's offset, for the XML's offset attribute.
  std::size_t add(const std::vector<double>& values, Type t) {
    std::string raw;
    for (const double v : values) {
      switch (t) {
        case Type::float64: put(raw, v); break;
        case Type::float32: put(raw, static_cast<float>(v)); break;
        case Type::int32: put(raw, static_cast<std::int32_t>(v)); break;
        case Type::uint8: put(raw, static_cast<std::uint8_t>(v)); break;
      }
    }
    return add_bytes(raw);
  }
  std::size_t add(const std::vector<std::int32_t>& values) {
    return add_bytes(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(std::int32_t)));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  static constexpr std::size_t block = 1 << 16;  // [bytes] uncompressed

  template <class T>
  static void put(std::string& out, T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  std::size_t add_bytes(const std::string& raw) {
    const std::size_t at = bytes_.size();
    if (!compress_) {
      put(bytes_, static_cast<std::uint64_t>(raw.size()));
      bytes_ += raw;
      return at;
    }
    const std::size_t blocks = (raw.size() + block - 1) / block;
    std::vector<std::string> packed(blocks);
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t n = std::min(block, raw.size() - k * block);
      uLongf size = compressBound(static_cast<uLong>(n));
      packed[k].resize(size);
      if (compress2(reinterpret_cast<Bytef*>(packed[k].data()), &size,
                    reinterpret_cast<const Bytef*>(raw.data() + k * block), static_cast<uLong>(n),
                    Z_DEFAULT_COMPRESSION) != Z_OK)
        throw std::runtime_error("vtk: zlib could not compress an array");
      packed[k].resize(size);
    }
    put(bytes_, static_cast<std::uint64_t>(blocks));
    put(bytes_, static_cast<std::uint64_t>(block));
    put(bytes_, static_cast<std::uint64_t>(raw.size() % block));
    for (const auto& p : packed) put(bytes_, static_cast<std::uint64_t>(p.size()));
    for (const auto& p : packed) bytes_ += p;
    return at;
  }

  bool compress_;
  std::string bytes_;
};

// One <DataArray> element pointing at its block.
std::string array_xml(const std::string& indent, const std::string& name, Type t, int components, std::size_t tuples,
                      std::size_t offset, bool field) {
  std::string x = indent + "<DataArray type=\"" + type_name(t) + "\" Name=\"" + escaped(name) + "\"";
  if (field)
    x += " NumberOfTuples=\"" + std::to_string(tuples) + "\"";
  else
    x += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  return x + " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
}

// A group of arrays (PointData, CellData, FieldData), each checked against its tuple count.
std::string arrays_xml(const std::string& tag, const std::string& indent, const std::vector<DataArray>& arrays,
                       std::size_t tuples, bool field, Appended& app) {
  if (arrays.empty()) return "";
  std::string x = indent + "<" + tag + ">\n";
  for (const DataArray& a : arrays) {
    if (a.components < 1) throw std::invalid_argument("vtk: array " + a.name + " has no components");
    const std::size_t n = a.values.size() / static_cast<std::size_t>(a.components);
    if (a.values.size() % static_cast<std::size_t>(a.components) != 0 || (!field && n != tuples))
      throw std::invalid_argument("vtk: array " + a.name + " holds " + std::to_string(a.values.size()) +
                                  " values, not " + std::to_string(a.components) + " for each of " +
                                  std::to_string(tuples) + " " + tag + " tuples");
    x += array_xml(indent + "  ", a.name, a.type, a.components, n, app.add(a.values, a.type), field);
  }
  return x + indent + "</" + tag + ">\n";
}

// A cell section (Verts, Lines, Polys): connectivity and the end offset of each cell.
std::string cells_xml(const std::string& tag, const std::vector<std::int32_t>& connectivity,
                      const std::vector<std::int32_t>& offsets, std::size_t points, Appended& app) {
  if (offsets.empty()) return "";
  for (const std::int32_t k : connectivity)
    if (k < 0 || static_cast<std::size_t>(k) >= points)
      throw std::invalid_argument("vtk: a cell of " + tag + " names point " + std::to_string(k) + " of " +
                                  std::to_string(points));
  const std::string in = "        ";
  return "      <" + tag + ">\n" + array_xml(in, "connectivity", Type::int32, 1, 0, app.add(connectivity), false) +
         array_xml(in, "offsets", Type::int32, 1, 0, app.add(offsets), false) + "      </" + tag + ">\n";
}

std::vector<std::int32_t> running_ends(std::size_t cells, std::int32_t per_cell) {
  std::vector<std::int32_t> ends(cells);
  for (std::size_t c = 0; c < cells; ++c) ends[c] = static_cast<std::int32_t>(c + 1) * per_cell;
  return ends;
}

}  // namespace

std::string format_vtp(const PolyData& d) {
  check_comment(d.comment);
  if (d.points.size() % 3 != 0) throw std::invalid_argument("vtk: points hold a number of values not a multiple of 3");
  if (d.lines.size() % 2 != 0) throw std::invalid_argument("vtk: lines hold an odd number of point indices");
  if (d.point_type != Type::float64 && d.point_type != Type::float32)
    throw std::invalid_argument("vtk: points are Float64 or Float32");
  const std::size_t np = d.point_count(), nl = d.lines.size() / 2;
  Appended app(d.compress);
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"";
  x += d.compress ? " compressor=\"vtkZLibDataCompressor\">\n" : ">\n";
  if (!d.comment.empty()) x += "<!--\n" + d.comment + "\n-->\n";
  x += "  <PolyData>\n";
  x += arrays_xml("FieldData", "    ", d.field_data, 0, true, app);
  x += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfVerts=\"" + std::to_string(d.verts.size()) +
       "\" NumberOfLines=\"" + std::to_string(nl) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
       std::to_string(d.polys.size()) + "\">\n";
  x += arrays_xml("PointData", "      ", d.point_data, np, false, app);
  x += arrays_xml("CellData", "      ", d.cell_data, d.cell_count(), false, app);
  x += "      <Points>\n" +
       array_xml("        ", "Points", d.point_type, 3, 0, app.add(d.points, d.point_type), false) +
       "      </Points>\n";
  x += cells_xml("Verts", d.verts, running_ends(d.verts.size(), 1), np, app);
  x += cells_xml("Lines", d.lines, running_ends(nl, 2), np, app);
  std::vector<std::int32_t> poly_points, poly_ends;
  for (const auto& p : d.polys) {
    poly_points.insert(poly_points.end(), p.begin(), p.end());
    poly_ends.push_back(static_cast<std::int32_t>(poly_points.size()));
  }
  x += cells_xml("Polys", poly_points, poly_ends, np, app);
  x += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  x += app.bytes();
  x += "\n  </AppendedData>\n</VTKFile>\n";
  return x;
}

void write_vtp(const std::string& path, const PolyData& d) { write_file_atomic(path, format_vtp(d)); }

std::string format_pvd(const std::vector<PvdEntry>& entries, const std::string& comment) {
  check_comment(comment);
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  if (!comment.empty()) x += "<!--\n" + comment + "\n-->\n";
  x += "  <Collection>\n";
  for (const PvdEntry& e : entries)
    x += "    <DataSet timestep=\"" + number(e.time) + "\" part=\"0\" file=\"" + escaped(e.file) + "\"/>\n";
  return x + "  </Collection>\n</VTKFile>\n";
}

std::vector<PvdEntry> parse_pvd(const std::string& text) {
  std::vector<PvdEntry> out;
  auto attribute = [](const std::string& line, const std::string& key, std::string& value) {
    const std::size_t b = line.find(" " + key + "=\"");
    if (b == std::string::npos) return false;
    const std::size_t v = b + key.size() + 3, e = line.find('"', v);
    if (e == std::string::npos) return false;
    value = line.substr(v, e - v);
    return true;
  };
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    const std::string line = text.substr(b, e - b);
    b = e + 1;
    std::string t, f;
    if (line.find("<DataSet ") == std::string::npos || !attribute(line, "timestep", t) || !attribute(line, "file", f))
      continue;
    PvdEntry entry;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), entry.time);
    if (ec != std::errc() || ptr != t.data() + t.size()) continue;
    entry.file = f;
    out.push_back(entry);
  }
  return out;
}

}  // namespace magbeads::sim::vtk
