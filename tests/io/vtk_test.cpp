// The hand-written VTK XML writer: the appended block's layout, refusals, collections.
// (VTK's own reader judges the files of a whole run: tests/run/vtk_series_test.py.)
#include "sim/io/vtk.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <regex>
#include <stdexcept>

namespace magbeads::sim::vtk {
namespace {

PolyData two_points_one_line() {
  PolyData d;
  d.points = {0.0, 0.0, 0.0, 1e-3, 0.0, 0.5e-3};
  d.verts = {0, 1};
  d.lines = {0, 1};
  d.point_data = {{"radius_m", Type::float64, 1, {0.5e-3, 0.25e-3}}, {"at_lid", Type::uint8, 1, {0, 1}}};
  d.cell_data = {{"kind", Type::int32, 1, {7, 8, 9}}};  // two vertices, then the line
  d.field_data = {{"TimeValue", Type::float64, 1, {0.125}}};
  d.comment = "units: radius_m [m]";
  d.compress = false;
  return d;
}

// The bytes of the appended array that the DataArray named `name` points at, the first such
// array after `section` (e.g. "<Lines>") when one is given.
std::string block_of(const std::string& file, const std::string& name, const std::string& section = "") {
  std::smatch m;
  const std::regex re("Name=\"" + name + "\"[^>]*offset=\"([0-9]+)\"");
  const std::size_t from = section.empty() ? 0 : file.find(section);
  if (from == std::string::npos) return "<no such section>";
  const std::string xml = file.substr(from, file.find("<AppendedData") - from);
  if (!std::regex_search(xml, m, re)) return "<no such array>";
  const std::size_t start = file.find("<AppendedData encoding=\"raw\">");
  const std::size_t base = file.find('_', start) + 1 + std::stoul(m[1]);
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, file.data() + base, sizeof bytes);
  return file.substr(base + sizeof bytes, bytes);
}

template <class T>
std::vector<T> values_of(const std::string& block) {
  std::vector<T> v(block.size() / sizeof(T));
  std::memcpy(v.data(), block.data(), v.size() * sizeof(T));
  return v;
}

TEST(Vtk, AppendedArraysHoldTheirValuesAtTheirOffsets) {
  const std::string f = format_vtp(two_points_one_line());
  EXPECT_NE(f.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"),
            std::string::npos);
  EXPECT_NE(f.find("NumberOfPoints=\"2\" NumberOfVerts=\"2\" NumberOfLines=\"1\""), std::string::npos);
  EXPECT_NE(f.find("<!--\nunits: radius_m [m]\n-->"), std::string::npos);
  EXPECT_EQ(values_of<double>(block_of(f, "Points")), (std::vector<double>{0.0, 0.0, 0.0, 1e-3, 0.0, 0.5e-3}));
  EXPECT_EQ(values_of<double>(block_of(f, "radius_m")), (std::vector<double>{0.5e-3, 0.25e-3}));
  EXPECT_EQ(values_of<std::uint8_t>(block_of(f, "at_lid")), (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "kind")), (std::vector<std::int32_t>{7, 8, 9}));
  EXPECT_EQ(values_of<double>(block_of(f, "TimeValue")), (std::vector<double>{0.125}));
  // Cells: connectivity, then each cell's end offset (the XML format has no leading 0).
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "connectivity", "<Verts>")), (std::vector<std::int32_t>{0, 1}));
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "offsets", "<Verts>")), (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "connectivity", "<Lines>")), (std::vector<std::int32_t>{0, 1}));
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "offsets", "<Lines>")), (std::vector<std::int32_t>{2}));
}

TEST(Vtk, RefusesArraysThatDoNotFitTheirTuples) {
  PolyData d = two_points_one_line();
  d.point_data[0].values.push_back(1.0);
  EXPECT_THROW(format_vtp(d), std::invalid_argument);
  d = two_points_one_line();
  d.cell_data[0].values.pop_back();  // two values for three cells
  EXPECT_THROW(format_vtp(d), std::invalid_argument);
  d = two_points_one_line();
  d.lines = {0, 2};  // no point 2
  EXPECT_THROW(format_vtp(d), std::invalid_argument);
  d = two_points_one_line();
  d.comment = "a -- b";
  EXPECT_THROW(format_vtp(d), std::invalid_argument);
}

TEST(Vtk, PolygonsAndFloat32Points) {
  PolyData d;
  d.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  d.point_type = Type::float32;
  d.compress = false;
  d.polys = {{0, 1, 2, 3}, {0, 1, 2}};
  const std::string f = format_vtp(d);
  EXPECT_NE(f.find("NumberOfPolys=\"2\""), std::string::npos);
  EXPECT_EQ(values_of<float>(block_of(f, "Points")), (std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "connectivity")), (std::vector<std::int32_t>{0, 1, 2, 3, 0, 1, 2}));
  EXPECT_EQ(values_of<std::int32_t>(block_of(f, "offsets")), (std::vector<std::int32_t>{4, 7}));
}

// The compressed arrays (vtkZLibDataCompressor): a header of UInt64 block count, block size,
// partial last block size and compressed sizes, then the zlib blocks, which inflate to the values.
TEST(Vtk, CompressedArraysInflateToTheirValues) {
  PolyData d;
  const std::size_t n = 20000;  // 480 kB of points: eight blocks of 64 KiB, the last partial
  for (std::size_t i = 0; i < 3 * n; ++i) d.points.push_back(1e-3 * static_cast<double>(i % 97));
  const std::string f = format_vtp(d);
  EXPECT_NE(f.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_LT(f.size(), 3 * n * sizeof(double) / 4);  // the repeating values compress

  std::smatch m;
  ASSERT_TRUE(std::regex_search(f, m, std::regex("Name=\"Points\"[^>]*offset=\"([0-9]+)\"")));
  const char* at = f.data() + f.find('_', f.find("<AppendedData")) + 1 + std::stoul(m[1]);
  auto word = [&](std::size_t k) {
    std::uint64_t v = 0;
    std::memcpy(&v, at + 8 * k, 8);
    return v;
  };
  const std::uint64_t blocks = word(0), size = word(1), last = word(2), bytes = 3 * n * sizeof(double);
  EXPECT_EQ(blocks, (bytes + size - 1) / size);
  EXPECT_EQ(last, bytes % size);
  std::string raw;
  const char* data = at + 8 * (3 + blocks);
  for (std::uint64_t k = 0; k < blocks; ++k) {
    std::string out(size, '\0');
    uLongf got = static_cast<uLongf>(size);
    ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(out.data()), &got, reinterpret_cast<const Bytef*>(data),
                         static_cast<uLong>(word(3 + k))),
              Z_OK);
    EXPECT_EQ(got, k + 1 < blocks || last == 0 ? size : last);
    raw += out.substr(0, got);
    data += word(3 + k);
  }
  EXPECT_EQ(values_of<double>(raw), d.points);
}

TEST(Vtk, CollectionsReadBackWithExactTimes) {
  const std::vector<PvdEntry> in{{0.0, "beads_000000.vtp"}, {0.1, "beads_000001.vtp"}, {1.0 / 3.0, "beads_final.vtp"}};
  const std::string text = format_pvd(in, "one file per time step");
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  const std::vector<PvdEntry> out = parse_pvd(text);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ(out[k].time, in[k].time);
    EXPECT_EQ(out[k].file, in[k].file);
  }
}

}  // namespace
}  // namespace magbeads::sim::vtk
