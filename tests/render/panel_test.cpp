// Figure panels from a YAML spec (snapshots from a stub loader), and their error messages.
#include "render/image.hpp"
#include "render/panel.hpp"
#include "render_test_util.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace magbeads::render {
namespace {

namespace fs = std::filesystem;

struct PanelDir {
  fs::path dir = fs::temp_directory_path() / ("magbeads_panel_" + std::to_string(::getpid()));
  PanelDir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~PanelDir() { fs::remove_all(dir); }
  std::string write(const std::string& yaml) const {
    const fs::path p = dir / "fig.yaml";
    std::ofstream(p) << yaml;
    return p.string();
  }
};

sim::Snapshot stub_loader(const std::string& path) {
  if (path.find("missing") != std::string::npos) throw std::runtime_error("no such snapshot");
  return test::random_snapshot(40, static_cast<unsigned>(path.size()));
}

TEST(PanelTest, LaysOutLabelledPanelsInAGrid) {
  PanelDir d;
  const std::string spec = d.write(R"(output: fig.png
columns: 2
padding: 10
font_size: 16
panels:
  - {snapshot: a.xyz, view: {view: top, crop: [5 mm, 5 mm, 15 mm, 15 mm], width: 100, height: 100}, label: "h/a = 1.2"}
  - {snapshot: bb.xyz, view: {view: top, color_by: domain, width: 100, height: 100}, label: "h/a = 1.5"}
  - {snapshot: ccc.xyz, view: {view: side, width: 200, height: 40, slab: [0.5 cm, 15 mm]}, label: "side"}
)");
  std::ostringstream err;
  ASSERT_EQ(run_panel(spec, err, stub_loader), 0) << err.str();
  const Image img = read_png((d.dir / "fig.png").string());
  // 2 columns of cells 200 px wide (widest panel), 2 rows of 100 + 24 (label strip) px.
  EXPECT_EQ(img.width, 10 + 2 * (200 + 10));
  EXPECT_EQ(img.height, 10 + 2 * (100 + 24 + 10));
  // Some label ink above the first panel.
  int dark = 0;
  for (int y = 10; y < 34; ++y)
    for (int x = 10; x < 210; ++x) dark += img.at(x, y)[0] < 100;
  EXPECT_GT(dark, 20);
}

TEST(PanelTest, ErrorsNameFileLineAndKey) {
  PanelDir d;
  const std::string spec = d.write(R"(output: fig.png
panels:
  - snapshot: a.xyz
    view: {view: top, widht: 100}
)");
  std::ostringstream err;
  EXPECT_EQ(run_panel(spec, err, stub_loader), 2);
  EXPECT_NE(err.str().find(spec + ":4:"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("panels[0].view.widht"), std::string::npos) << err.str();

  const std::string spec2 = d.write(R"(output: fig.png
panels:
  - snapshot: a.xyz
    view:
      crop: [5 mm, 5 mm, 15 furlongs, 15 mm]
)");
  std::ostringstream err2;
  EXPECT_EQ(run_panel(spec2, err2, stub_loader), 2);
  EXPECT_NE(err2.str().find(":5:"), std::string::npos) << err2.str();
  EXPECT_NE(err2.str().find("panels[0].view.crop[2]"), std::string::npos) << err2.str();
  EXPECT_NE(err2.str().find("furlongs"), std::string::npos) << err2.str();

  const std::string spec3 = d.write("output: fig.png\npanels:\n  - {snapshot: missing.xyz}\n");
  std::ostringstream err3;
  EXPECT_EQ(run_panel(spec3, err3, stub_loader), 2);
  EXPECT_NE(err3.str().find("panels[0].snapshot"), std::string::npos) << err3.str();
  EXPECT_NE(err3.str().find("no such snapshot"), std::string::npos) << err3.str();
}

TEST(PanelTest, RenderCommandWritesAPngFromAnXyzSnapshot) {
  PanelDir d;
  const std::string xyz = (d.dir / "snap.xyz").string();
  sim::write_xyz(xyz, test::random_snapshot(30, 9));
  sim::ViewSpec v;
  v.width = 120;
  v.height = 90;
  std::ostringstream err;
  ASSERT_EQ(render_snapshot_command(xyz, (d.dir / "out.png").string(), v, sim::GlBackend::osmesa, err), 0) << err.str();
  const Image img = read_png((d.dir / "out.png").string());
  EXPECT_EQ(img.width, 120);
  EXPECT_EQ(img.height, 90);
  std::ostringstream err2;
  EXPECT_EQ(render_snapshot_command((d.dir / "none.xyz").string(), (d.dir / "x.png").string(), v, sim::GlBackend::osmesa, err2), 2) << "a missing snapshot is bad input";
  EXPECT_NE(err2.str().find("none.xyz"), std::string::npos) << err2.str();
}

TEST(PanelTest, ParsesQuantitiesWithUnits) {
  EXPECT_DOUBLE_EQ(parse_si_quantity("15 mm"), 15e-3);
  EXPECT_DOUBLE_EQ(parse_si_quantity("1.5cm"), 1.5e-2);
  EXPECT_DOUBLE_EQ(parse_si_quantity("2e-3"), 2e-3);
  EXPECT_DOUBLE_EQ(parse_si_quantity("10 mm/s"), 1e-2);
  EXPECT_DOUBLE_EQ(parse_si_quantity("300 G"), 0.03);
  EXPECT_THROW(parse_si_quantity("mm"), std::invalid_argument);
  EXPECT_THROW(parse_si_quantity("3 parsecs"), std::invalid_argument);
}

}  // namespace
}  // namespace magbeads::render
