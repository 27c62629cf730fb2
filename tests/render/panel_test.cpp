// Figure panels from a YAML spec (snapshots from a stub loader), and their error messages.
#include "render/panel.hpp"
#include "render/image.hpp"
#include "render_test_util.hpp"
#include "sim/io/scene.hpp"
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
  // 2 columns, each as wide as its widest panel (200: the side view under the first; 100), and
  // 2 rows, each as tall as its tallest panel under a label strip of 24 px (100, then 40): no
  // blank band under the short side view.
  EXPECT_EQ(img.width, 10 + 200 + 10 + 100 + 10);
  EXPECT_EQ(img.height, 10 + (24 + 100) + 10 + (24 + 40) + 10);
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

// Every problem of a spec comes out at once, each at its own line, and nothing is written.
TEST(PanelTest, ReportsEveryBadKeyWithItsLine) {
  PanelDir d;
  const std::string spec = d.write(R"(output: fig.png
font_sise: 16
panels:
  - snapshot: a.xyz
    view: {view: top, widht: 100}
)");
  std::ostringstream err;
  EXPECT_EQ(run_panel(spec, err, stub_loader), 2);
  EXPECT_NE(err.str().find(spec + ":2:1: font_sise: unknown key"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find(spec + ":5:23: panels[0].view.widht: unknown view key"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(d.dir / "fig.png"));

  // Snapshots that cannot be read, and views that cannot be drawn, are all reported too.
  const std::string spec2 = d.write(R"(output: fig.png
panels:
  - {snapshot: missing_a.xyz}
  - {snapshot: b.xyz, view: {color_by: field, field: nosuch}}
  - {snapshot: missing_c.xyz}
)");
  std::ostringstream err2;
  EXPECT_EQ(run_panel(spec2, err2, stub_loader), 2);
  EXPECT_NE(err2.str().find(spec2 + ":3:16: panels[0].snapshot: no such snapshot"), std::string::npos) << err2.str();
  EXPECT_NE(err2.str().find(spec2 + ":4:29: panels[1].view: view 'top': snapshot has no per-bead field 'nosuch'"),
            std::string::npos)
      << err2.str();
  EXPECT_NE(err2.str().find(spec2 + ":5:16: panels[2].snapshot: no such snapshot"), std::string::npos) << err2.str();
  EXPECT_FALSE(fs::exists(d.dir / "fig.png"));

  // A spec with problems of its own still has its snapshots read: a missing one comes out in
  // the same pass, in line order, and nothing is written.
  const std::string spec3 = d.write(R"(output: fig.png
font_sise: 16
padding: -3
panels:
  - {snapshot: missing_a.xyz, view: {widht: 100}}
  - {snapshot: b.xyz, label: 7, colour: red}
)");
  std::ostringstream err3;
  EXPECT_EQ(run_panel(spec3, err3, stub_loader), 2);
  const std::string e3 = err3.str();
  for (const std::string& want :
       {spec3 + ":2:1: font_sise: unknown key", spec3 + ":3:10: padding: must be in [0, 1000]",
        spec3 + ":5:16: panels[0].snapshot: no such snapshot", spec3 + ":5:38: panels[0].view.widht: unknown view key",
        spec3 + ":6:33: panels[1].colour: unknown panel key"})
    EXPECT_NE(e3.find(want), std::string::npos) << want << "\n" << e3;
  EXPECT_LT(e3.find("font_sise"), e3.find("no such snapshot")) << "in line order:\n" << e3;
  EXPECT_LT(e3.find("no such snapshot"), e3.find("colour")) << "in line order:\n" << e3;
  EXPECT_FALSE(fs::exists(d.dir / "fig.png"));
}

// A view key out of range gets the message a scene's view gets for it.
TEST(PanelTest, ViewRangesAreTheScenes) {
  for (const std::string& kv : {std::string("width: 0"), std::string("antialias: 65"), std::string("colormap: virdis"),
                                std::string("crop: [2 mm, 0, 1 mm, 5 mm]"), std::string("color: purple")}) {
    std::string scene_message;
    try {
      sim::load_scene_text("output:\n  views:\n    - {" + kv + "}\n", "scene.yaml");
    } catch (const sim::SceneError& e) {
      for (const sim::Diagnostic& x : e.diagnostics)
        if (x.key == "output.views[0]." + kv.substr(0, kv.find(':'))) scene_message = x.message;
    }
    ASSERT_FALSE(scene_message.empty()) << kv;
    PanelDir d;
    const std::string spec = d.write("output: fig.png\npanels:\n  - snapshot: a.xyz\n    view: {" + kv + "}\n");
    std::ostringstream err;
    EXPECT_EQ(run_panel(spec, err, stub_loader), 2) << kv;
    EXPECT_NE(err.str().find(": panels[0].view." + kv.substr(0, kv.find(':')) + ": " + scene_message + "\n"),
              std::string::npos)
        << kv << "\n"
        << err.str() << "scene: " << scene_message;
    EXPECT_EQ(err.str().rfind(spec + ":4:", 0), 0u) << err.str();
  }
}

// The panel's own keys are range-checked too, and a filming rule of scenes (H.264 needs even
// sizes) does not apply to a picture.
TEST(PanelTest, ChecksItsOwnKeysAndNotTheFilmingRules) {
  PanelDir d;
  const std::string spec = d.write(
      "output: fig.png\npadding: 2000\ncolumns: 0\ngl: osmeza\nbackground: bluish\n"
      "panels:\n  - {snapshot: a.xyz, view: {width: 101, height: 51}}\n");
  std::ostringstream err;
  EXPECT_EQ(run_panel(spec, err, stub_loader), 2);
  const std::string e = err.str();
  EXPECT_NE(e.find(spec + ":2:10: padding: must be in [0, 1000], got 2000"), std::string::npos) << e;
  EXPECT_NE(e.find(spec + ":3:10: columns: must be >= 1, got 0"), std::string::npos) << e;
  EXPECT_NE(e.find(spec + ":4:5: gl: unknown value \"osmeza\", expected one of osmesa, egl; did you mean `osmesa`?"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(spec + ":5:13: background: expected a colour"), std::string::npos) << e;
  EXPECT_EQ(e.find("is odd"), std::string::npos) << e;

  const std::string ok =
      d.write("output: fig.png\npanels:\n  - {snapshot: a.xyz, view: {width: 101, height: 51, name: \"top view\"}}\n");
  std::ostringstream err2;
  EXPECT_EQ(run_panel(ok, err2, stub_loader), 0) << err2.str();
  EXPECT_EQ(read_png((d.dir / "fig.png").string()).width, 8 + 101 + 8);
}

// Unknown keys get a did-you-mean suggestion at every level, as in scenes.
TEST(PanelTest, UnknownKeysGetSuggestions) {
  PanelDir d;
  const std::string spec = d.write(R"Y(outptu: fig.png
panels:
  - snapshot: a.xyz
    labl: "(a)"
    view: {veiw: top}
)Y");
  std::ostringstream err;
  EXPECT_EQ(run_panel(spec, err, stub_loader), 2);
  const std::string e = err.str();
  EXPECT_NE(e.find(spec + ":1:1: outptu: unknown key (output, columns, padding, font_size, background, gl, panels); "
                          "did you mean `output`?"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(spec + ":1:1: output: missing (the PNG to write)"), std::string::npos) << e;
  EXPECT_NE(
      e.find(spec + ":4:5: panels[0].labl: unknown panel key (snapshot, label, view); did you mean `panels[0].label`?"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find(spec + ":5:12: panels[0].view.veiw: unknown view key; did you mean `panels[0].view.view`?"),
            std::string::npos)
      << e;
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
  EXPECT_EQ(render_snapshot_command((d.dir / "none.xyz").string(), (d.dir / "x.png").string(), v,
                                    sim::GlBackend::osmesa, err2),
            2)
      << "a missing snapshot is bad input";
  EXPECT_NE(err2.str().find("none.xyz"), std::string::npos) << err2.str();
}

}  // namespace
}  // namespace magbeads::render
