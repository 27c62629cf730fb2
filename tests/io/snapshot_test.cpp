// Extended-XYZ snapshots: exact round trip, optional columns, and malformed files.
#include "sim/io/snapshot.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace magbeads::sim {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(MAGBEADS_SOURCE_DIR) + "/tests/data";

// Bitwise equality, so -0.0 != 0.0 and every last bit counts.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const Snapshot& a, const Snapshot& b) {
  EXPECT_TRUE(same_bits(a.time, b.time));
  EXPECT_TRUE(same_bits(a.b, b.b));
  EXPECT_TRUE(same_bits(a.z_cell, b.z_cell));
  EXPECT_TRUE(same_bits(a.lx, b.lx));
  EXPECT_TRUE(same_bits(a.ly, b.ly));
  EXPECT_TRUE(same_bits(a.h, b.h));
  EXPECT_TRUE(same_bits(a.diameter, b.diameter));
  EXPECT_EQ(a.periodic, b.periodic);
  auto vecs = [](const std::vector<std::array<double, 3>>& x, const std::vector<std::array<double, 3>>& y,
                 const char* what) {
    ASSERT_EQ(x.size(), y.size()) << what;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (int k = 0; k < 3; ++k)
        EXPECT_TRUE(same_bits(x[i][k], y[i][k]))
            << what << "[" << i << "][" << k << "] " << x[i][k] << " vs " << y[i][k];
  };
  vecs(a.pos, b.pos, "pos");
  vecs(a.vel, b.vel, "vel");
  vecs(a.omega, b.omega, "omega");
  vecs(a.force, b.force, "force");
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (const auto& [name, col] : a.fields) {
    ASSERT_TRUE(b.fields.count(name)) << name;
    const auto& other = b.fields.at(name);
    ASSERT_EQ(col.size(), other.size()) << name;
    for (std::size_t i = 0; i < col.size(); ++i) EXPECT_TRUE(same_bits(col[i], other[i])) << name << "[" << i << "]";
  }
}

// Awkward doubles: 17 significant digits, subnormal, huge, tiny, negative zero.
Snapshot awkward(std::size_t n, bool periodic, bool forces) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Snapshot s;
  s.time = 1.0 / 3.0;
  s.b = 0.030000000000000002;
  s.z_cell = -2.0e-5 / 7.0;
  s.lx = 0.06;
  s.ly = 0.059999999999999998 + 1e-18;
  s.h = 1.8e-3;
  s.diameter = 1e-3;
  s.periodic = periodic;
  for (std::size_t i = 0; i < n; ++i) {
    s.pos.push_back({u(rng) * 0.03, u(rng) * 0.03, u(rng) * 1e-3});
    s.vel.push_back({u(rng), u(rng) * 1e-300, std::numeric_limits<double>::denorm_min()});
    s.omega.push_back({u(rng) * 1e4, -0.0, 1e300 * u(rng)});
    if (forces) s.force.push_back({u(rng) * 1e-5, u(rng), std::nextafter(1.0, 2.0)});
  }
  s.fields["domain"] = {};
  s.fields["phi6"] = {};
  for (std::size_t i = 0; i < n; ++i) {
    s.fields["domain"].push_back(static_cast<double>(static_cast<int>(i % 3) - 1));
    s.fields["phi6"].push_back(u(rng));
  }
  return s;
}

TEST(Snapshot, RoundTripIsExact) {
  for (bool periodic : {false, true})
    for (bool forces : {false, true}) {
      SCOPED_TRACE(std::to_string(periodic) + std::to_string(forces));
      const Snapshot s = awkward(50, periodic, forces);
      const Snapshot r = parse_xyz(format_xyz(s), "mem");
      expect_same(s, r);
      EXPECT_EQ(format_xyz(r), format_xyz(s));
    }
}

TEST(Snapshot, HeaderIsExtendedXyz) {
  const Snapshot s = awkward(2, true, true);
  const std::string text = format_xyz(s);
  std::istringstream in(text);
  std::string l1, l2, l3;
  std::getline(in, l1);
  std::getline(in, l2);
  std::getline(in, l3);
  EXPECT_EQ(l1, "2");
  EXPECT_NE(l2.find("Lattice=\"0.06 0 0 0 "), std::string::npos) << l2;
  EXPECT_NE(l2.find(" 0 0 0 0.0018\""), std::string::npos) << l2;
  EXPECT_NE(l2.find("Origin=\"0 0 "), std::string::npos) << l2;
  EXPECT_NE(l2.find("Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3:force:R:3:domain:I:1:phi6:R:1"),
            std::string::npos)
      << l2;
  EXPECT_NE(l2.find("Time=0.3333333333333333"), std::string::npos) << l2;
  EXPECT_NE(l2.find("B=0.030000000000000002"), std::string::npos) << l2;
  EXPECT_NE(l2.find("diameter=0.001"), std::string::npos) << l2;
  EXPECT_NE(l2.find("pbc=\"T T F\""), std::string::npos) << l2;
  EXPECT_EQ(l3.rfind("Fe ", 0), 0u) << l3;
  EXPECT_NE(format_xyz(awkward(1, false, false)).find("pbc=\"F F F\""), std::string::npos);
}

TEST(Snapshot, EmptySnapshot) {
  Snapshot s;
  s.lx = s.ly = 0.01;
  s.h = 2e-3;
  const Snapshot r = parse_xyz(format_xyz(s), "empty");
  expect_same(s, r);
  EXPECT_EQ(r.size(), 0u);
}

TEST(Snapshot, MissingColumnsAreLeftEmpty) {
  const Snapshot s = parse_xyz("2\nProperties=species:S:1:pos:R:3 Time=1.5\nFe 1 2 3\nFe 4 5 6\n", "minimal.xyz");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.pos[1], (std::array<double, 3>{4, 5, 6}));
  EXPECT_TRUE(s.vel.empty());
  EXPECT_TRUE(s.omega.empty());
  EXPECT_TRUE(s.force.empty());
  EXPECT_TRUE(s.fields.empty());
  EXPECT_EQ(s.time, 1.5);
  EXPECT_EQ(s.lx, 0.0);  // no Lattice
  EXPECT_EQ(s.ly, 0.0);
  EXPECT_EQ(s.h, 0.0);
  EXPECT_FALSE(s.periodic);
}

TEST(Snapshot, NoPropertiesMeansSpeciesAndPos) {
  const Snapshot s = parse_xyz("1\nplain xyz comment\nFe 1 2 3\n", "plain.xyz");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s.pos[0], (std::array<double, 3>{1, 2, 3}));
}

TEST(Snapshot, PropertiesInAnyOrderAndForeignColumns) {
  // As ASE writes it (forces, pbc as one word each, a string column, keys in another order, CRLF).
  const Snapshot s = parse_xyz(
      "2\r\npbc=\"T T F\" Properties=pos:R:3:tag:S:1:chain:I:1:forces:R:3:velo:R:3:species:S:1 "
      "energy=-1.5 Lattice=\"10 0 0 0 20 0 0 0 3\" time=2\r\n"
      "1 2 3 a 7 0.1 0.2 0.3 -1 -2 -3 Fe\r\n"
      "4 5 6 b 8 0.4 0.5 0.6 -4 -5 -6 Fe\r\n",
      "ase.xyz");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.pos[1], (std::array<double, 3>{4, 5, 6}));
  ASSERT_EQ(s.force.size(), 2u);
  EXPECT_EQ(s.force[0], (std::array<double, 3>{0.1, 0.2, 0.3}));
  ASSERT_EQ(s.vel.size(), 2u);
  EXPECT_EQ(s.vel[1], (std::array<double, 3>{-4, -5, -6}));
  EXPECT_TRUE(s.omega.empty());
  ASSERT_TRUE(s.fields.count("chain"));
  EXPECT_EQ(s.fields.at("chain"), (std::vector<double>{7, 8}));
  EXPECT_FALSE(s.fields.count("tag"));
  EXPECT_EQ(s.lx, 10.0);
  EXPECT_EQ(s.ly, 20.0);
  EXPECT_EQ(s.h, 3.0);
  EXPECT_EQ(s.time, 2.0);
  EXPECT_TRUE(s.periodic);
}

TEST(Snapshot, ReadsTheDataFile) {
  const Snapshot s = read_xyz(kData + "/two_beads.xyz");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.pos[1][0], 0.004);
  EXPECT_EQ(s.lx, 0.01);
  EXPECT_EQ(s.h, 0.0018);
}

// Each malformed file gives XyzError "name:line: ..." with the line of the problem.
struct Bad {
  const char* what;
  const char* text;
  int line;
  const char* part;
};

const Bad kBad[] = {
    {"empty", "", 1, "empty file"},
    {"count not a number", "two\nProperties=species:S:1:pos:R:3\n", 1, "number of beads"},
    {"negative count", "-1\nProperties=species:S:1:pos:R:3\n", 1, "number of beads"},
    {"no comment line", "1\n", 2, "truncated"},
    {"truncated", "3\nProperties=species:S:1:pos:R:3\nFe 1 2 3\nFe 4 5 6\n", 5,
     "truncated: expected 3 bead lines, got 2"},
    {"blank bead line", "2\nProperties=species:S:1:pos:R:3\nFe 1 2 3\n\n", 4, "blank line"},
    {"too few columns", "2\nProperties=species:S:1:pos:R:3:velo:R:3\nFe 1 2 3 4 5 6\nFe 1 2 3 4 5\n", 4,
     "expected 7 columns, got 6"},
    {"too many columns", "1\nProperties=species:S:1:pos:R:3\nFe 1 2 3 4\n", 3, "expected 4 columns, got 5"},
    {"not a number", "2\nProperties=species:S:1:pos:R:3\nFe 1 2 3\nFe 1 x 3\n", 4,
     "column 3 (pos): \"x\" is not a number"},
    {"NaN", "2\nProperties=species:S:1:pos:R:3:velo:R:3\nFe 1 2 3 0 0 0\nFe 1 2 3 0 nan 0\n", 4,
     "(velo) is not finite"},
    {"Inf", "1\nProperties=species:S:1:pos:R:3\nFe 1 inf 3\n", 3, "is not finite"},
    {"no pos", "1\nProperties=species:S:1:velo:R:3\nFe 1 2 3\n", 2, "no pos:R:3"},
    {"bad properties", "1\nProperties=species:S:1:pos:R\nFe 1 2 3\n", 2, "triples"},
    {"bad type", "1\nProperties=species:S:1:pos:X:3\nFe 1 2 3\n", 2, "unknown type"},
    {"pos not 3", "1\nProperties=species:S:1:pos:R:2\nFe 1 2\n", 2, "pos must be R:3"},
    {"bad lattice", "1\nLattice=\"1 0 0 0 1 0 0 0\" Properties=species:S:1:pos:R:3\nFe 1 2 3\n", 2,
     "Lattice: expected 9"},
    {"lattice NaN", "1\nLattice=\"1 0 0 0 nan 0 0 0 1\" Properties=species:S:1:pos:R:3\nFe 1 2 3\n", 2, "Lattice"},
    {"bad time", "1\nTime=soon Properties=species:S:1:pos:R:3\nFe 1 2 3\n", 2, "Time"},
    {"unterminated quote", "1\nLattice=\"1 0 0 0 1 0 0 0 1 Properties=species:S:1:pos:R:3\nFe 1 2 3\n", 2,
     "unterminated"},
    {"integer column not integer", "1\nProperties=species:S:1:pos:R:3:chain:I:1\nFe 1 2 3 1.5\n", 3, "not an integer"},
};

TEST(Snapshot, MalformedFilesNameTheLine) {
  for (const auto& b : kBad) {
    SCOPED_TRACE(b.what);
    try {
      parse_xyz(b.text, "bad.xyz");
      ADD_FAILURE() << "no XyzError";
    } catch (const XyzError& e) {
      const std::string msg = e.what();
      const std::string want = "bad.xyz:" + std::to_string(b.line) + ": ";
      EXPECT_EQ(msg.rfind(want, 0), 0u) << msg;
      EXPECT_NE(msg.find(b.part), std::string::npos) << msg;
    }
  }
}

TEST(Snapshot, WriteIsAtomicAndReadsBack) {
  const fs::path dir = fs::temp_directory_path() / ("magbeads_snapshot_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "frame.xyz").string();
  { std::ofstream(path) << "old contents\n"; }
  const Snapshot s = awkward(20, true, true);
  write_xyz(path, s);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  expect_same(s, read_xyz(path));
  // Overwrites in place, leaving only the file itself.
  Snapshot t = s;
  t.time = 2.0;
  write_xyz(path, t);
  EXPECT_EQ(read_xyz(path).time, 2.0);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  // A directory that does not exist: an error, and nothing written.
  EXPECT_THROW(write_xyz((dir / "no" / "such" / "frame.xyz").string(), s), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Snapshot, ReadMissingFileIsAnXyzError) { EXPECT_THROW(read_xyz(kData + "/no_such_file.xyz"), XyzError); }

TEST(Snapshot, InconsistentSnapshotIsRefused) {
  Snapshot s = awkward(3, false, false);
  s.vel.pop_back();
  EXPECT_THROW(format_xyz(s), std::invalid_argument);
  s = awkward(3, false, false);
  s.fields["bad name"] = {1, 2, 3};
  EXPECT_THROW(format_xyz(s), std::invalid_argument);
  s = awkward(3, false, false);
  s.fields["pos"] = {1, 2, 3};
  EXPECT_THROW(format_xyz(s), std::invalid_argument);
  s = awkward(3, false, false);
  s.fields["short"] = {1, 2};
  EXPECT_THROW(format_xyz(s), std::invalid_argument);
}

TEST(Snapshot, NegativeZeroInAFieldStaysReal) {
  Snapshot s;
  s.pos = {{0, 0, 0}, {1, 1, 1}};
  s.fields["flag"] = {-0.0, 1.0};
  const std::string text = format_xyz(s);
  EXPECT_NE(text.find("flag:R:1"), std::string::npos);
  expect_same(s, parse_xyz(text, "m"));
}

}  // namespace
}  // namespace magbeads::sim
