// Scene loader: defaults, keys, units, overrides, the resolved round trip, and the corpus of
// bad scenes in tests/data/bad (one file per class of error, each with its line).
#include "sim/io/scene.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace magbeads::sim {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(MAGBEADS_SOURCE_DIR) + "/tests/data";

// Loads text and returns its diagnostics (none if it loads).
std::vector<Diagnostic> errors_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(text, "scene.yaml", overrides);
  } catch (const SceneError& e) {
    return e.diagnostics;
  }
  return {};
}

std::string all(const std::vector<Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += x.str() + "\n";
  return s;
}

bool has(const std::vector<Diagnostic>& d, const std::string& key, const std::string& part, int line = -1) {
  for (const auto& x : d)
    if (x.key == key && x.message.find(part) != std::string::npos && (line < 0 || x.line == line)) return true;
  return false;
}

// A Params with every field away from its default (and views with every field set).
Params everything_changed() {
  Params p;
  p.bead.diameter = 1.1e-3;
  p.bead.density = 7700.5;
  p.cell.lx = 31e-3;
  p.cell.ly = 29.5e-3;
  p.cell.h = 2.05e-3;
  p.cell.sandpaper_thickness = 90e-6;
  p.cell.periodic = true;
  p.cell.frequency = 250.0;
  p.cell.gamma = 1.6;
  p.cell.phase = 0.1;
  p.contact.k_n = 250.0;
  p.contact.e_bead = 0.85;
  p.contact.e_floor = 0.65;
  p.contact.e_lid = 0.8;
  p.contact.e_side = 0.75;
  p.contact.mu = 0.4;
  p.contact.k_t = 2e6;
  p.contact.floor_tilt_max = 0.05;
  p.field.points = {{0.0, 0.0}, {1.0 / 3.0, 0.01}, {7.0, 0.04}, {9.5, -0.01}};
  p.magnetic.chi = 3.1;
  p.magnetic.cutoff = 8e-3;
  p.run.dt = 0.7e-5;
  p.run.duration = 2.5;
  p.run.gravity = 9.80665;
  p.run.seed = 18446744073709551615ull;
  p.run.threads = 3;
  p.neighbour.skin = 0.25e-3;
  p.init.kind = InitParams::Kind::lattice;
  p.init.n = 400;
  p.init.file = "/some/where/with \"quotes\" and \\ and: colon.xyz";
  p.init.speed = 0.05;
  p.init.n_x = 7;
  p.init.n_y = 3;
  p.init.phi = 0.45;
  p.analysis.window = 1.5;
  p.analysis.interval = 0.2;
  p.analysis.velocity_pdf = true;
  p.analysis.velocity_interval = 0.002;
  p.analysis.velocity_central = true;
  p.analysis.velocity_bin = 0.001;
  p.analysis.velocity_max = 0.25;
  p.analysis.structure = true;
  p.analysis.g_rho = true;
  p.analysis.g_rho_max = 7e-3;
  p.analysis.g_rho_bin = 0.03e-3;
  p.analysis.theta = true;
  p.analysis.theta_bin = 0.1;
  p.analysis.contact_tol = 0.03;
  p.output.observables_interval = 0.02;
  p.output.snapshot_interval = 0.0;
  p.output.snapshot_forces = true;
  p.output.central_fraction = 0.6;
  p.max_overlap = 0.05;
  p.output.gl = GlBackend::egl;
  ViewSpec a;
  a.name = "side_y";
  a.view = ViewSpec::Projection::side;
  a.side_axis = 'x';
  a.width = 1280;
  a.height = 720;
  a.crop = {0.0, 1e-3, 20e-3, 21e-3};
  a.slab = {5e-3, 6e-3};
  a.color_by = ViewSpec::ColorBy::field;
  a.field = "domain";
  a.color = "#123456";
  a.color_range = {0.0, 2.0};
  a.colormap = "magma";
  a.background = "#000";
  a.antialias = 8;
  a.colorbar = true;
  a.scalebar = true;
  a.overlay = "t = {t} s, B = {B} G\nline two\ttab";
  a.interval = 0.01;
  a.png = true;
  a.mp4 = false;
  a.fps = 25.0;
  a.quality = 18;
  ViewSpec b;
  b.name = "persp";
  b.view = ViewSpec::Projection::perspective;
  b.color_by = ViewSpec::ColorBy::speed;
  p.output.views = {a, b};
  FilmSpec f;
  f.name = "both";
  f.width = 1920;
  f.height = 1080;
  f.columns = 3;
  f.padding = 5;
  f.font_size = 20;
  f.background = "#eeeeee";
  f.interval = 0.02;
  f.png = true;
  f.mp4 = false;
  f.fps = 24.0;
  f.quality = 20;
  FilmPanel fv;
  fv.label = "top \"view\"";
  fv.row_span = 2;
  fv.column_span = 2;
  fv.view = a;
  FilmPanel fc;
  fc.kind = FilmPanel::Kind::chart;
  fc.chart.column = "N_c";
  fc.chart.width = 500;
  fc.chart.height = 150;
  fc.chart.range = {1.0, 4.0};
  fc.chart.color = "red";
  f.panels = {fv, fc};
  p.output.films = {f};
  return p;
}

// ---------------------------------------------------------------------------------------

TEST(Scene, EmptyFileIsAllDefaults) {
  for (const char* text : {"", "{}", "# nothing but a comment\n", "\n\n", "cell:\n"}) {
    SCOPED_TRACE(text);
    const Params p = load_scene_text(text, "empty.yaml");
    EXPECT_TRUE(same_params(p, Params{}));
    EXPECT_EQ(resolved_yaml(p), resolved_yaml(Params{}));
  }
}

TEST(Scene, DefaultsAreValid) { EXPECT_TRUE(validate(Params{}).empty()) << all(validate(Params{})); }

TEST(Scene, SamePamsSeesEveryField) {
  // The round-trip check below relies on same_params; make sure it is not vacuous.
  const Params base;
  const Params changed = everything_changed();
  EXPECT_TRUE(same_params(base, base));
  EXPECT_FALSE(same_params(base, changed));
  Params p = base;
  p.cell.h += 1e-12;
  EXPECT_FALSE(same_params(base, p));
  p = base;
  p.run.seed = 2;
  EXPECT_FALSE(same_params(base, p));
  p = base;
  p.field.points.back().b = 0.0300001;
  EXPECT_FALSE(same_params(base, p));
  p = changed;
  p.output.views[0].overlay += "x";
  EXPECT_FALSE(same_params(changed, p));
  p = changed;
  p.output.views[1].side_axis = 'x';
  EXPECT_FALSE(same_params(changed, p));
  p = changed;
  p.init.kind = InitParams::Kind::file;
  EXPECT_FALSE(same_params(changed, p));
}

TEST(Scene, AFewKeysChangeOnlyThose) {
  const Params p = load_scene_text(
      "cell:\n  h: 2 mm\n  periodic: true\ncontact:\n  mu: 0.3\nrun:\n  seed: 42\n  threads: 4\ninit:\n  kind: "
      "lattice\n",
      "s.yaml");
  Params want;
  want.cell.h = 2e-3;
  want.cell.periodic = true;
  want.contact.mu = 0.3;
  want.run.seed = 42;
  want.run.threads = 4;
  want.init.kind = InitParams::Kind::lattice;
  EXPECT_TRUE(same_params(p, want)) << resolved_yaml(p);
}

TEST(Scene, QuantitiesWithUnits) {
  const Params p = load_scene_text(R"(
bead: {diameter: 1 mm, density: 7.8 g/cm^3}
cell: {lx: 6 cm, ly: 60mm, h: 1800 um, sandpaper_thickness: 85 µm, frequency: 0.3 kHz, phase: 90 deg}
contact: {k_n: 200 N/m, k_t: 1e6 N s/m, floor_tilt_max: 44 mrad}
magnetic: {cutoff: 1 cm}
run: {dt: 10 us, duration: 1 min, gravity: 9.81 m/s^2}
neighbour: {skin: 0.3 mm, far_skin: 2.5 mm, sort: false}
init: {speed: 10 mm/s}
output: {observables_interval: 10 ms, snapshot_interval: 0.5 s}
)",
                                   "units.yaml");
  EXPECT_EQ(p.bead.diameter, 1e-3);
  EXPECT_EQ(p.bead.density, 7800.0);
  EXPECT_EQ(p.cell.lx, 0.06);
  EXPECT_EQ(p.cell.ly, 0.06);
  EXPECT_EQ(p.cell.h, 1.8e-3);
  EXPECT_EQ(p.cell.sandpaper_thickness, 85e-6);
  EXPECT_EQ(p.cell.frequency, 300.0);
  EXPECT_DOUBLE_EQ(p.cell.phase, constants::pi / 2);
  EXPECT_EQ(p.contact.k_n, 200.0);
  EXPECT_EQ(p.contact.k_t, 1e6);
  EXPECT_EQ(p.contact.floor_tilt_max, 0.044);
  EXPECT_EQ(p.magnetic.cutoff, 0.01);
  EXPECT_EQ(p.run.dt, 1e-5);
  EXPECT_EQ(p.run.duration, 60.0);
  EXPECT_EQ(p.run.gravity, 9.81);
  EXPECT_EQ(p.neighbour.skin, 0.3e-3);
  EXPECT_EQ(p.neighbour.far_skin, 2.5e-3);
  EXPECT_FALSE(p.neighbour.sort);
  EXPECT_TRUE(Params{}.neighbour.sort);
  EXPECT_EQ(p.init.speed, 0.01);
  EXPECT_EQ(p.output.observables_interval, 0.01);
  EXPECT_EQ(p.output.snapshot_interval, 0.5);
}

TEST(Scene, PaperValuesWithUnitsAreExactlyTheDefaults) {
  const Params p = load_scene_text(R"(
cell: {lx: 60 mm, ly: 60 mm, h: 1.8 mm, sandpaper_thickness: 85 um, frequency: 300 Hz}
field: {ramp: {rate: 30 G/s, to: 300 G}}
)",
                                   "paper.yaml");
  EXPECT_TRUE(same_params(p, Params{})) << resolved_yaml(p);
}

TEST(Scene, FieldForms) {
  Params p = load_scene_text("field:\n  b: 300 G\n", "b.yaml");
  ASSERT_EQ(p.field.points.size(), 1u);
  EXPECT_EQ(p.field.points[0].t, 0.0);
  EXPECT_EQ(p.field.points[0].b, 0.03);

  p = load_scene_text("field:\n  ramp: {rate: 10 G/s, to: 200 G, start: 2 s}\n", "ramp.yaml");
  ASSERT_EQ(p.field.points.size(), 2u);
  EXPECT_EQ(p.field.points[0].t, 2.0);
  EXPECT_EQ(p.field.points[0].b, 0.0);
  EXPECT_DOUBLE_EQ(p.field.points[1].t, 22.0);
  EXPECT_EQ(p.field.points[1].b, 0.02);

  p = load_scene_text("field:\n  points: [[0 s, 0 G], [5 s, 10 mT], [6 s, 0.02]]\n", "points.yaml");
  ASSERT_EQ(p.field.points.size(), 3u);
  EXPECT_EQ(p.field.points[1].t, 5.0);
  EXPECT_EQ(p.field.points[1].b, 0.01);
  EXPECT_EQ(p.field.points[2].b, 0.02);

  EXPECT_TRUE(has(errors_of("field:\n  ramp: {rate: 30 G/s}\n"), "field.ramp", "missing `to`", 2));
  EXPECT_TRUE(has(errors_of("field:\n  ramp: {rate: 0 G/s, to: 3 G}\n"), "field.ramp.rate", "must be > 0"));
  EXPECT_TRUE(has(errors_of("field:\n  points: []\n"), "field.points", "at least one", 2));
}

TEST(Scene, NamedCalibrationSetsTheSandpaperPair) {
  // The default is the chain branch's point; `printed` is the paper's stated (0.7, 0.044).
  Params p = load_scene_text("", "default.yaml");
  EXPECT_EQ(p.contact.e_floor, calibrations::chain_branch.e_floor);
  EXPECT_EQ(p.contact.floor_tilt_max, calibrations::chain_branch.floor_tilt_max);
  p = load_scene_text("contact: {calibration: printed}\n", "printed.yaml");
  EXPECT_EQ(p.contact.e_floor, 0.7);
  EXPECT_EQ(p.contact.floor_tilt_max, 0.044);
  p = load_scene_text("", "set.yaml", {"contact.calibration=printed"});
  EXPECT_EQ(p.contact.e_floor, 0.7);
  p = load_scene_text("contact: {calibration: chain_branch}\n", "chain.yaml", {});
  EXPECT_EQ(p.contact.floor_tilt_max, calibrations::chain_branch.floor_tilt_max);
  // The resolved scene holds the numbers, so it reloads to the same pair.
  const Params q =
      load_scene_text(resolved_yaml(load_scene_text("contact: {calibration: printed}\n", "r.yaml")), "resolved.yaml");
  EXPECT_EQ(q.contact.e_floor, 0.7);
  EXPECT_EQ(q.contact.floor_tilt_max, 0.044);
  // Name and numbers together, or an unknown name, are errors at the key.
  auto d = errors_of("contact: {calibration: printed, e_floor: 0.8}\n");
  EXPECT_TRUE(has(d, "contact.calibration", "give either contact.calibration or")) << all(d);
  d = errors_of("contact: {calibration: printd}\n");
  EXPECT_TRUE(has(d, "contact.calibration", "did you mean `printed`?")) << all(d);
}

TEST(Scene, ViewsParse) {
  const Params p = load_scene_text(R"(
output:
  gl: egl
  views:
    - name: top
      crop: [0, 0, 30 mm, 30 mm]
      color_by: domain
      interval: 20 ms
    - {name: side, view: side, side_axis: x, slab: [10 mm, 12 mm], color_range: [0, 2 mm], width: 1920, height: 1080}
)",
                                   "views.yaml");
  EXPECT_EQ(p.output.gl, GlBackend::egl);
  ASSERT_EQ(p.output.views.size(), 2u);
  const ViewSpec& a = p.output.views[0];
  EXPECT_EQ(a.crop, (std::vector<double>{0, 0, 0.03, 0.03}));
  EXPECT_EQ(a.color_by, ViewSpec::ColorBy::domain);
  EXPECT_EQ(a.interval, 0.02);
  EXPECT_EQ(a.width, 800);  // default
  const ViewSpec& b = p.output.views[1];
  EXPECT_EQ(b.view, ViewSpec::Projection::side);
  EXPECT_EQ(b.side_axis, 'x');
  EXPECT_EQ(b.slab, (std::vector<double>{0.01, 0.012}));
  EXPECT_EQ(b.color_range, (std::vector<double>{0, 0.002}));
  EXPECT_EQ(b.width, 1920);
}

// A view's colours are a name of the one list the renderer draws (kColorNames), in any case,
// or #rgb/#rrggbb/#rrggbbaa; any other name is refused with the list.
TEST(Scene, ViewColoursAreTheRenderersNames) {
  for (const NamedColor& c : kColorNames) {
    std::string upper = c.name;
    for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    for (const std::string& name : {std::string(c.name), upper}) {
      const auto d =
          errors_of("output: {views: [{name: a, color_by: fixed, color: " + name + ", background: " + name + "}]}\n");
      EXPECT_TRUE(d.empty()) << name << "\n" << all(d);
    }
  }
  const auto d = errors_of("output: {views: [{name: a, color: purple}]}\n");
  EXPECT_TRUE(has(d, "output.views[0].color", "or one of white, black")) << all(d);
}

TEST(Scene, OverridesReplaceTheFile) {
  const std::string text =
      "cell:\n  h: 1.8 mm\nfield:\n  points: [[0, 0], [1, 0.01]]\noutput:\n  views:\n    - {name: a}\n";
  const Params p = load_scene_text(text, "s.yaml",
                                   {"cell.h=2 mm", "contact.mu = 0.25", "field.b=100 G", "run.seed=7",
                                    "output.views[0].width=1280", "magnetic={chi: 3}", "init.kind=lattice"});
  EXPECT_EQ(p.cell.h, 2e-3);
  EXPECT_EQ(p.contact.mu, 0.25);
  ASSERT_EQ(p.field.points.size(), 1u);  // the override of one form of the field replaces the file's form
  EXPECT_EQ(p.field.points[0].b, 0.01);
  EXPECT_EQ(p.run.seed, 7u);
  ASSERT_EQ(p.output.views.size(), 1u);
  EXPECT_EQ(p.output.views[0].width, 1280);
  EXPECT_EQ(p.magnetic.chi, 3.0);
  EXPECT_EQ(p.init.kind, InitParams::Kind::lattice);
  // Flow values.
  const Params q =
      load_scene_text("", "s.yaml", {"field.points=[[0 s, 0 G], [10 s, 300 G]]", "output.views=[{name: x}]"});
  EXPECT_EQ(q.field.points.size(), 2u);
  ASSERT_EQ(q.output.views.size(), 1u);
  EXPECT_EQ(q.output.views[0].name, "x");
}

TEST(Scene, BadOverridesNameTheOverride) {
  const auto d = errors_of("cell:\n  h: 1.8 mm\n",
                           {"cell.hh=2 mm", "cell.lx=1.8 G", "run.dt", "output.views[3].width=2", "contact.k_n=[1, 2"});
  EXPECT_EQ(d.size(), 5u) << all(d);
  for (const auto& x : d) EXPECT_EQ(x.file, "--set") << x.str();
  EXPECT_TRUE(has(d, "cell.hh", "did you mean `cell.h`?"));
  EXPECT_TRUE(has(d, "cell.lx", "has dimension field, expected length"));
  EXPECT_TRUE(has(d, "run.dt", "expected key=value"));
  EXPECT_TRUE(has(d, "output.views[3].width", "only 0 views"));
  EXPECT_TRUE(has(d, "contact.k_n", "YAML syntax error"));
}

TEST(Scene, ResolvedYamlRoundTripsExactly) {
  for (const Params& p : {Params{}, everything_changed()}) {
    const std::string text = resolved_yaml(p);
    // everything_changed() is about representation, not physics: its margins may be short.
    const Params q = load_scene_text(text, "resolved.yaml", {}, {.allow_unstable = true});
    EXPECT_TRUE(same_params(p, q)) << text << "\n---\n" << resolved_yaml(q);
    EXPECT_EQ(resolved_yaml(q), text);
  }
}

TEST(Scene, ResolvedYamlListsEveryKey) {
  const std::string text = resolved_yaml(Params{});
  for (const std::string& key : scene_keys()) {
    // The short forms are written as what they set: field.points, contact.e_floor and floor_tilt_max.
    if (key == "field.b" || key.rfind("field.ramp", 0) == 0 || key.rfind("output.views[]", 0) == 0 ||
        key.rfind("output.films[]", 0) == 0 || key == "contact.calibration")
      continue;
    const std::string field = key.substr(key.find('.') + 1);
    EXPECT_NE(text.find("\n  " + field + ": "), std::string::npos) << key;
  }
  EXPECT_NE(text.find("points: [[0, 0], [10, 0.03]]"), std::string::npos) << text;
}

// init.kind: file takes N from the file: a small cell that holds the file's two beads loads
// without init.n (the default 2291 would not fit), validation and the resolved scene see
// N = 2, and an init.n that is not the file's count is an error at that key's line.
TEST(Scene, InitFileTakesNFromTheFile) {
  const std::string file = kData + "/two_beads.xyz";
  const std::string base = "cell: {lx: 10 mm, ly: 10 mm, h: 1.8 mm}\ninit:\n  kind: file\n  file: " + file + "\n";
  const std::vector<Diagnostic> none = errors_of(base);
  EXPECT_TRUE(none.empty()) << all(none);
  const Params p = load_scene_text(base, "scene.yaml");
  EXPECT_EQ(p.init.n, 2);
  EXPECT_NE(resolved_yaml(p).find("n: 2\n"), std::string::npos) << resolved_yaml(p);
  EXPECT_TRUE(same_params(p, load_scene_text(resolved_yaml(p), "resolved.yaml"))) << "the resolved scene reloads";
  EXPECT_TRUE(errors_of(base + "  n: 2\n").empty()) << "the file's own count may be stated";
  const std::vector<Diagnostic> d = errors_of(base + "  n: 5\n");
  EXPECT_TRUE(has(d, "init.n", "holds 2 beads", 5)) << all(d);
  EXPECT_EQ(d.size(), 1u) << all(d);
  EXPECT_TRUE(has(errors_of(base, {"init.n=7"}), "init.n", "holds 2 beads")) << all(errors_of(base, {"init.n=7"}));
}

TEST(Scene, InitFileIsResolvedAgainstTheSceneDirectory) {
  const fs::path dir = fs::temp_directory_path() / ("magbeads_init_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  fs::copy_file(kData + "/two_beads.xyz", dir / "sub" / "two_beads.xyz", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "sub" / "scene.yaml")
      << "cell: {lx: 10 mm, ly: 10 mm}\ninit:\n  kind: file\n  n: 2\n  file: two_beads.xyz\n";
  const Params p = load_scene((dir / "sub" / "scene.yaml").string());
  EXPECT_EQ(p.init.kind, InitParams::Kind::file);
  EXPECT_TRUE(fs::path(p.init.file).is_absolute()) << p.init.file;
  EXPECT_TRUE(fs::equivalent(p.init.file, dir / "sub" / "two_beads.xyz")) << p.init.file;
  // ... and the resolved scene still points at it, from anywhere.
  const Params q = load_scene_text(resolved_yaml(p), "/elsewhere/resolved.yaml");
  EXPECT_TRUE(same_params(p, q));
  // Relative to the scene, not to the working directory: from another directory it is missing.
  std::ofstream(dir / "scene2.yaml") << "init:\n  kind: file\n  file: two_beads.xyz\n";
  EXPECT_TRUE(has(
      [&] {
        try {
          load_scene((dir / "scene2.yaml").string());
        } catch (const SceneError& e) {
          return e.diagnostics;
        }
        return std::vector<Diagnostic>{};
      }(),
      "init.file", "no such file", 3));
  fs::remove_all(dir);
}

TEST(Scene, LoadingWritesNoFiles) {
  const fs::path dir = fs::temp_directory_path() / ("magbeads_scene_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "s.yaml") << "cell:\n  h: 2 mm\n";
    std::ofstream(dir / "bad.yaml") << "cell:\n  h: 2 G\n";
  }
  load_scene((dir / "s.yaml").string(), {"run.seed=3"});
  EXPECT_THROW(load_scene((dir / "bad.yaml").string()), SceneError);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"bad.yaml", "s.yaml"}));
  fs::remove_all(dir);
}

TEST(Scene, MissingFileIsASceneError) {
  try {
    load_scene(kData + "/no_such_scene.yaml");
    FAIL();
  } catch (const SceneError& e) {
    ASSERT_EQ(e.diagnostics.size(), 1u);
    EXPECT_NE(e.diagnostics[0].message.find("cannot open"), std::string::npos);
  }
}

TEST(Scene, DiagnosticFormat) {
  EXPECT_EQ((Diagnostic{"a.yaml", 3, 5, "cell.h", "bad"}).str(), "a.yaml:3:5: cell.h: bad");
  EXPECT_EQ((Diagnostic{"a.yaml", 3, 0, "cell.h", "bad"}).str(), "a.yaml:3: cell.h: bad");
  EXPECT_EQ((Diagnostic{"--set", 0, 0, "cell.h", "bad"}).str(), "--set: cell.h: bad");
  EXPECT_EQ((Diagnostic{"", 0, 0, "cell.h", "bad"}).str(), "cell.h: bad");
  EXPECT_EQ((Diagnostic{"a.yaml", 1, 1, "", "bad"}).str(), "a.yaml:1:1: bad");
  const SceneError e({Diagnostic{"a", 1, 2, "k", "m"}, Diagnostic{"b", 3, 4, "l", "n"}});
  EXPECT_STREQ(e.what(), "a:1:2: k: m\nb:3:4: l: n");
}

TEST(Scene, ValidateNamesTheKeys) {
  Params p;
  p.cell.h = 0.9e-3;
  p.contact.k_t = -1;
  p.contact.e_floor = 0.0;
  p.neighbour.skin = -1e-4;
  p.neighbour.far_skin = -1e-3;
  p.magnetic.cutoff = -1;
  p.contact.floor_tilt_max = constants::pi / 2;
  p.output.observables_interval = -1;
  p.field.points = {{0, 0}, {0, 1}};
  p.init.n = 0;
  p.init.kind = InitParams::Kind::file;
  ViewSpec v;
  v.width = 0;
  v.height = 601;
  v.crop = {0, 0, 1};
  v.side_axis = 'z';
  p.output.views = {v};
  const auto d = validate(p);
  for (const auto& x : d) {
    EXPECT_TRUE(x.file.empty());
    EXPECT_EQ(x.line, 0);
  }
  EXPECT_TRUE(has(d, "cell.h", "must exceed the bead diameter")) << all(d);
  EXPECT_TRUE(has(d, "contact.k_t", "must be >= 0"));
  EXPECT_TRUE(has(d, "contact.e_floor", "must be in (0, 1]"));
  EXPECT_TRUE(has(d, "neighbour.skin", "must be >= 0"));
  EXPECT_TRUE(has(d, "neighbour.far_skin", "must be >= 0"));
  EXPECT_TRUE(has(d, "magnetic.cutoff", "must be >= 0"));
  EXPECT_TRUE(has(d, "contact.floor_tilt_max", "must be in [0, 1.571)"));
  EXPECT_TRUE(has(d, "output.observables_interval", "must be >= 0"));
  EXPECT_TRUE(has(d, "field.points[1]", "increase strictly"));
  EXPECT_TRUE(has(d, "init.n", "must be >= 1"));
  EXPECT_TRUE(has(d, "init.kind", "init.file is not given"));
  EXPECT_TRUE(has(d, "output.views[0].width", "must be in [1, 16384]"));
  EXPECT_TRUE(has(d, "output.views[0].height", "is odd"));
  EXPECT_TRUE(has(d, "output.views[0].crop", "0 or 4 values"));
  EXPECT_TRUE(has(d, "output.views[0].side_axis", "is not one of x, y"));
}

TEST(Scene, ViewColoursAndColourMaps) {
  Params p;
  ViewSpec v;
  for (const char* c : {"#fff", "#B0B0B0", "#00000080", "white", "Black", "transparent"}) {
    v.color = c;
    p.output.views = {v};
    EXPECT_TRUE(validate(p).empty()) << c << all(validate(p));
  }
  v.color = "#12345";
  v.background = "mauve";
  v.colormap = "viridi";
  p.output.views = {v};
  const auto d = validate(p);
  EXPECT_TRUE(has(d, "output.views[0].color", "expected a colour")) << all(d);
  EXPECT_TRUE(has(d, "output.views[0].background", "expected a colour"));
  EXPECT_TRUE(has(d, "output.views[0].colormap", "did you mean `viridis`?"));
}

TEST(Scene, ValidateTimeStep) {
  Params p;
  const Derived d = derive(p);
  p.run.dt = d.contact_time_bead / 10 * 1.01;
  auto diags = validate(p);
  ASSERT_TRUE(has(diags, "run.dt", "steps per bead-bead contact")) << all(diags);
  // The suggested step is accepted.
  const auto& m = std::find_if(diags.begin(), diags.end(), [](auto& x) { return x.key == "run.dt"; })->message;
  const std::string sugg = m.substr(m.find("run.dt <= ") + 10);
  p.run.dt = std::stod(sugg);
  EXPECT_TRUE(validate(p).empty()) << sugg << all(validate(p));
  // Vibration: 20 steps a period.
  p = Params{};
  p.contact.k_n = 1.0;  // long contacts, so only the vibration limits dt
  p.run.dt = 1.0 / (19.0 * p.cell.frequency);
  EXPECT_TRUE(has(validate(p), "run.dt", "steps per vibration period")) << all(validate(p));
  p.run.dt = 1.0 / (21.0 * p.cell.frequency);
  EXPECT_FALSE(has(validate(p), "run.dt", "steps per vibration period"));
}

TEST(Scene, BeadCapacity) {
  // floor(0.9 Lx Ly / (a^2 sqrt(3)/2)) per layer; the default 60 mm cell holds 3741 in one layer.
  Params p;
  p.init.n = 3741;
  EXPECT_FALSE(has(validate(p), "init.n", "do not fit"));
  p.init.n = 3742;
  EXPECT_TRUE(has(validate(p), "init.n", "at most 3741"));
  // Two layers once h - xi - a >= a sqrt(2/3).
  p.cell.h = p.cell.sandpaper_thickness + p.bead.diameter * (1 + std::sqrt(2.0 / 3.0)) + 1e-6;
  EXPECT_FALSE(has(validate(p), "init.n", "do not fit"));
  p.init.n = 2 * 3741 + 1;
  EXPECT_TRUE(has(validate(p), "init.n", "at most 7482"));
}

// A gap that holds no bead and a bead count that needs more than one layer are two problems,
// reported together: the count's message names the height that would hold its layers.
TEST(Scene, ALowCellAndTooManyBeadsAreBothReported) {
  const auto d = errors_of("cell.h: 0.9 mm\ninit.n: 5000\n");
  EXPECT_TRUE(has(d, "cell.h", "must exceed the bead diameter", 1)) << all(d);
  // 5000 beads need two layers of 3741: h >= xi + a (1 + sqrt(2/3)) = 0.085 + 1.816 mm.
  EXPECT_TRUE(has(d, "init.n", "5000 beads do not fit in one layer (3741 per layer", 2)) << all(d);
  EXPECT_TRUE(has(d, "init.n", "2 layers need h >= 1.901 mm", 2)) << all(d);
  // A count that fits one layer is no second problem.
  EXPECT_FALSE(has(errors_of("cell.h: 0.9 mm\ninit.n: 3000\n"), "init.n", "do not fit"));
  // And that height holds them.
  EXPECT_TRUE(errors_of("cell.h: 1.902 mm\ninit.n: 5000\n").empty())
      << all(errors_of("cell.h: 1.902 mm\ninit.n: 5000\n"));
}

TEST(Scene, UnknownKeysSuggest) {
  const auto d = errors_of("cel:\n  h: 1\ncell:\n  mu: 0.3\n  hh: 2 mm\noutput:\n  views:\n    - {nmae: a}\n");
  EXPECT_TRUE(has(d, "cel", "did you mean `cell`?", 1)) << all(d);
  EXPECT_TRUE(has(d, "cell.mu", "did you mean `contact.mu`?", 4));
  EXPECT_TRUE(has(d, "cell.hh", "did you mean `cell.h`?", 5));
  EXPECT_TRUE(has(d, "output.views[0].nmae", "did you mean `output.views[0].name`?", 8));
  EXPECT_TRUE(has(errors_of("init:\n  kind: lattise\n"), "init.kind", "did you mean `lattice`?", 2));
  EXPECT_TRUE(
      has(errors_of("output:\n  views:\n    - {view: tpo}\n"), "output.views[0].view", "did you mean `top`?", 3));
  EXPECT_TRUE(has(errors_of("h: 2 mm\n"), "h", "did you mean `cell.h`?", 1));
  EXPECT_TRUE(has(errors_of("contact:\n  k_nn: 3\n"), "contact.k_nn", "did you mean `contact.k_n`?", 2));
  EXPECT_TRUE(has(errors_of("field:\n  ramp: {rat: 3 G/s, to: 3 G}\n"), "field.ramp.rat",
                  "did you mean `field.ramp.rate`?", 2));
  // Nothing close: no suggestion rather than a wrong one.
  const auto far = errors_of("cell:\n  frobnicate: 3\n");
  ASSERT_EQ(far.size(), 1u);
  EXPECT_EQ(far[0].message, "unknown key");
}

TEST(Scene, TopLevelDottedKeys) {
  const Params p = load_scene_text("cell.h: 2 mm\nrun.seed: 5\n", "dotted.yaml");
  EXPECT_EQ(p.cell.h, 2e-3);
  EXPECT_EQ(p.run.seed, 5u);
  EXPECT_TRUE(has(errors_of("cell.h: 2 mm\ncell:\n  h: 3 mm\n"), "cell.h", "duplicate key", 3));
}

// ---------------------------------------------------------------------------------------
// The corpus: every file of tests/data/bad, the substring its first diagnostic must hold
// and the line that diagnostic must point at.

struct Bad {
  const char* file;
  const char* key;
  const char* part;
  int line;
};

const Bad kBad[] = {
    {"unknown_key.yaml", "cell.frobnicate", "unknown key", 4},
    {"misspelt_key.yaml", "bead.diamter", "did you mean `bead.diameter`?", 3},
    {"wrong_type.yaml", "cell.ly", "expected a length such as 1.5 mm, got a list", 4},
    {"wrong_type_string.yaml", "run.duration", "\"twenty\" is not a number", 3},
    {"wrong_dimension.yaml", "cell.h", "\"1.8 G\" has dimension field, expected length", 3},
    {"nan.yaml", "contact.mu", "not a finite number", 3},
    {"duplicate_key.yaml", "cell.h", "duplicate key (first given on line 3)", 5},
    {"syntax_error.yaml", "", "YAML syntax error", 4},
    {"binary_garbage.yaml", "", "not a UTF-8 text file", 1},
    {"h_le_a.yaml", "cell.h", "must exceed the bead diameter a = 1 mm", 3},
    {"too_many_beads.yaml", "init.n", "500 beads do not fit: at most 103", 6},
    {"negative_stiffness.yaml", "contact.k_n", "must be > 0 N/m, got -200 N/m", 3},
    {"unstable_dt.yaml", "run.dt", "steps per bead-bead contact", 3},
    {"bad_field_points.yaml", "field.points[2]", "times must increase strictly", 6},
    {"two_field_forms.yaml", "field.ramp", "exactly one of field.points, field.b, field.ramp", 4},
    {"top_level_list.yaml", "", "the top level of a scene must be a map", 2},
    {"init_file_missing.yaml", "init.file", "no such file", 4},
    {"bad_view.yaml", "output.views[0].width", "is odd", 5},
    {"several_errors.yaml", "cel", "did you mean `cell`?", 2},
    {"periodic_cutoff.yaml", "cell.periodic", "must be below half the smaller side", 2},
    {"empty.yaml", "", "the scene file is empty", 0},
    {"inf.yaml", "run.duration", "not a finite number", 3},
    {"huge_n.yaml", "init.n", "out of range", 3},
    {"deeply_nested.yaml", "", "YAML syntax error", 2},
    {"near_every_not_divisor.yaml", "magnetic.near_every", "does not divide magnetic.far_every = 20", 4},
    {"tail_cutoff_below_a.yaml", "magnetic.cutoff", "is below one bead diameter", 3},
};

class BadScene : public ::testing::TestWithParam<Bad> {};

TEST_P(BadScene, IsReportedAtItsLine) {
  const Bad& b = GetParam();
  const std::string path = kData + "/bad/" + b.file;
  try {
    load_scene(path);
    FAIL() << b.file << " loaded without error";
  } catch (const SceneError& e) {
    ASSERT_FALSE(e.diagnostics.empty());
    bool found = false;
    for (const auto& d : e.diagnostics) {
      EXPECT_EQ(d.file, path);
      if (d.key == b.key && d.message.find(b.part) != std::string::npos && d.line == b.line) found = true;
    }
    EXPECT_TRUE(found) << "want line " << b.line << " key `" << b.key << "` with \"" << b.part << "\"; got\n"
                       << e.what();
    EXPECT_EQ(e.diagnostics.front().line, b.line) << e.what();  // the first problem comes first
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadScene, ::testing::ValuesIn(kBad), [](const auto& ti) {
  std::string n = ti.param.file;
  n = n.substr(0, n.find('.'));
  return n;
});

TEST(BadSceneCorpus, EveryFileHasAnExpectation) {
  std::set<std::string> listed;
  for (const auto& b : kBad) listed.insert(b.file);
  std::set<std::string> present;
  for (const auto& e : fs::directory_iterator(kData + "/bad")) present.insert(e.path().filename().string());
  EXPECT_EQ(listed, present);
}

TEST(BadSceneCorpus, SeveralErrorsAreAllReported) {
  const std::string path = kData + "/bad/several_errors.yaml";
  try {
    load_scene(path);
    FAIL();
  } catch (const SceneError& e) {
    const auto& d = e.diagnostics;
    EXPECT_EQ(d.size(), 6u) << e.what();
    EXPECT_TRUE(has(d, "cel", "unknown section", 2)) << e.what();
    EXPECT_TRUE(has(d, "bead.density", "\"heavy\" is not a number", 6));
    EXPECT_TRUE(has(d, "contact.e_bead", "must be in (0, 1], got 1.5", 8));
    EXPECT_TRUE(has(d, "run.dt", "got a map", 10));
    EXPECT_TRUE(has(d, "run.seed", "non-negative integer", 11));
    EXPECT_TRUE(has(d, "magnetic.chi", "duplicate key", 14));
    // In line order, and what() holds them all.
    for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LE(d[i - 1].line, d[i].line);
    const std::string what = e.what();
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 5);
  }
}

TEST(BadSceneCorpus, BadViewReportsEveryProblem) {
  try {
    load_scene(kData + "/bad/bad_view.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_TRUE(has(e.diagnostics, "output.views[0].width", "is odd", 5)) << e.what();
    EXPECT_TRUE(has(e.diagnostics, "output.views[0].color_by", "did you mean `height`?", 6)) << e.what();
    EXPECT_TRUE(has(e.diagnostics, "output.views[1].crop", "0 or 4 values", 9)) << e.what();
  }
}

TEST(Scene, WrongTypesOfEveryKind) {
  const auto d = errors_of(R"(cell:
  periodic: maybe
  h: {a: 1}
run:
  threads: 2.5
  seed: 1e3
init:
  n: many
output:
  views: {name: a}
  gl: [egl]
)");
  EXPECT_TRUE(has(d, "cell.periodic", "expected true or false", 2)) << all(d);
  EXPECT_TRUE(has(d, "cell.h", "got a map", 3));
  EXPECT_TRUE(has(d, "run.threads", "expected an integer", 5));
  EXPECT_TRUE(has(d, "run.seed", "expected an integer", 6));
  EXPECT_TRUE(has(d, "init.n", "expected an integer", 8));
  EXPECT_TRUE(has(d, "output.views", "expected a list of views", 10));
  EXPECT_TRUE(has(d, "output.gl", "got a list", 11));
  EXPECT_EQ(d.size(), 7u) << all(d);
}

TEST(Scene, MoreThanOneDocumentIsAnError) {
  EXPECT_TRUE(has(errors_of("cell: {h: 2 mm}\n---\ncell: {h: 3 mm}\n"), "", "more than one YAML document", 2));
  EXPECT_TRUE(has(errors_of("cell: {h: 2 mm}\n...\n# fine\ncell: {h: 3 mm}\n"), "", "more than one YAML document", 4));
  // One document with its markers is fine.
  EXPECT_TRUE(errors_of("%YAML 1.2\n---\ncell: {h: 2 mm}\n...\n").empty());
  EXPECT_TRUE(errors_of("--- # a scene\ncell:\n  h: 2 mm\n").empty());
  EXPECT_TRUE(errors_of("--- {cell: {h: 2 mm}}\n").empty());
}

TEST(Scene, InputsThatHangYamlCppLoadAllAreFine) {
  // yaml-cpp 0.7's LoadAll never returns on these, and Load silently reads an empty document.
  EXPECT_TRUE(has(errors_of(","), "", "YAML syntax error", 1));
  EXPECT_TRUE(has(errors_of("# comment\n,ell:\n  h: 1.8 mm\n"), "", "YAML syntax error", 2));
  EXPECT_TRUE(has(errors_of("]"), "", "YAML syntax error", 1));
  EXPECT_TRUE(errors_of("~\n").empty());
  EXPECT_TRUE(errors_of("--- # nothing\n...\n").empty());
}

// Every scene the repository ships (scenes/ and its folders: figure scenes, reduced forms,
// height sweeps, the fidelity study's sweeps) loads and validates as it stands, with the
// stability margins enforced: a scene a user is told to run must not be refused.
// A sweep with an unknown swept key and bad values of another reports both in one pass, each
// at its own line and column, with the problems of the rest of the file.
TEST(SweepScene, AnUnknownKeyAndBadValuesAreReportedTogether) {
  const fs::path dir = fs::temp_directory_path() / ("magbeads_sweep_scene_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "sweep.yaml").string();
  std::ofstream(path) << "cell: {lx: 12 mm, ly: 12 mm}\ninit: {n: 60}\ncontact: {mu: -1}\nsweep:\n"
                         "  cell.h: [1.8 mm, 0.5 mm, 3 kg]\n  contact.k_nn: [100, 200]\n  run.seed: [1, 2]\n";
  try {
    load_sweep(path);
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    const auto& d = e.diagnostics;
    EXPECT_TRUE(has(d, "sweep.contact.k_nn", "unknown key; did you mean `contact.k_n`?", 6)) << all(d);
    EXPECT_TRUE(has(d, "cell.h", "the gap", 5)) << all(d);
    EXPECT_TRUE(has(d, "cell.h", "\"3 kg\" has dimension mass", 5)) << all(d);
    EXPECT_TRUE(has(d, "contact.mu", "must be >= 0", 3)) << all(d);
    EXPECT_TRUE(std::is_sorted(d.begin(), d.end(), [](auto& x, auto& y) { return x.line < y.line; })) << all(d);
  }
  // With every swept key unknown, the file's own problems still come out.
  std::ofstream(path) << "contact: {mu: -1}\nsweep:\n  contact.k_nn: [100, 200]\n";
  try {
    load_sweep(path);
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_TRUE(has(e.diagnostics, "sweep.contact.k_nn", "unknown key", 3)) << all(e.diagnostics);
    EXPECT_TRUE(has(e.diagnostics, "contact.mu", "must be >= 0", 1)) << all(e.diagnostics);
  }
  fs::remove_all(dir);
}

TEST(ShippedScenes, EveryFileUnderScenesLoads) {
  const fs::path root = fs::path(MAGBEADS_SOURCE_DIR) / "scenes";
  int plain = 0, sweeps = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    const std::string path = e.path().string();
    try {
      if (is_sweep_scene(path)) {
        const Sweep sw = load_sweep(path);
        EXPECT_FALSE(sw.variants.empty()) << path;
        ++sweeps;
      } else {
        load_scene(path);
        ++plain;
      }
    } catch (const SceneError& err) {
      ADD_FAILURE() << path << ":\n" << err.what();
    }
  }
  EXPECT_GE(plain, 10);
  EXPECT_GE(sweeps, 4);
}

// ---------------------------------------------------------------------------------------
// Panel specs (magbeads panel): read by the scene's tables.

// A panel spec loads into PanelSpec: defaults, paths against the spec's directory, views with
// units and the view table's keys, the place of each panel's snapshot and view.
TEST(PanelSpec, LoadsKeysDefaultsAndViews) {
  const PanelSpec s = load_panel_spec_text(R"Y(output: figs/fig.png
panels:
  - snapshot: a.xyz
    view: {view: side, side_axis: x, crop: [1 mm, 2 mm, 1.5 cm, 16 mm], slab: [0.5 mm, 1 mm], width: 320,
           color_range: [0, 20 mm/s], color_by: speed, colorbar: yes}
    label: "(a)"
  - {snapshot: /abs/b.xyz}
)Y",
                                           "/data/spec/panel.yaml");
  EXPECT_EQ(s.output, "/data/spec/figs/fig.png");
  EXPECT_EQ(s.columns, 2) << "the number of panels when not given";
  EXPECT_EQ(s.padding, 8);
  EXPECT_EQ(s.font_size, 18);
  EXPECT_EQ(s.background, "#ffffff");
  EXPECT_EQ(s.gl, GlBackend::osmesa);
  ASSERT_EQ(s.panels.size(), 2u);
  const PanelItem& a = s.panels[0];
  EXPECT_EQ(a.snapshot, "/data/spec/a.xyz");
  EXPECT_EQ(a.label, "(a)");
  EXPECT_EQ(a.view.view, ViewSpec::Projection::side);
  EXPECT_EQ(a.view.side_axis, 'x');
  EXPECT_EQ(a.view.crop, (std::vector<double>{1e-3, 2e-3, 1.5e-2, 16e-3}));
  EXPECT_EQ(a.view.slab, (std::vector<double>{0.5e-3, 1e-3}));
  EXPECT_EQ(a.view.color_range, (std::vector<double>{0, 20e-3}));
  EXPECT_EQ(a.view.width, 320);
  EXPECT_EQ(a.view.height, ViewSpec{}.height);
  EXPECT_EQ(a.view.color_by, ViewSpec::ColorBy::speed);
  EXPECT_TRUE(a.view.colorbar);
  EXPECT_EQ(a.snapshot_at.str(), "/data/spec/panel.yaml:3:15: panels[0].snapshot: ");
  EXPECT_EQ(a.view_at.str(), "/data/spec/panel.yaml:4:11: panels[0].view: ");
  EXPECT_EQ(s.panels[1].snapshot, "/abs/b.xyz");
  EXPECT_EQ(s.panels[1].view_at.str(), "/data/spec/panel.yaml:7:5: panels[1].view: ") << "the panel, as it has no view";
}

std::vector<Diagnostic> panel_errors(const std::string& text) {
  try {
    load_panel_spec_text(text, "panel.yaml");
  } catch (const SceneError& e) {
    return e.diagnostics;
  }
  return {};
}

// Every problem at once, in line order: unknown keys with suggestions, bad values, ranges
// (a view's with the scene's message for that key), missing keys.
TEST(PanelSpec, ReportsEveryProblemAtItsLine) {
  const auto d = panel_errors(R"(font_sise: 16
padding: -1
panels:
  - view: {width: 0, crop: [1 mm, 2 furlong, 3 mm, 4 mm], colorbar: maybe}
  - 3
  - {snapshot: b.xyz, view: [1]}
)");
  EXPECT_TRUE(has(d, "font_sise", "did you mean `font_size`?", 1)) << all(d);
  EXPECT_TRUE(has(d, "output", "missing (the PNG to write)", 1)) << all(d);
  EXPECT_TRUE(has(d, "padding", "must be in [0, 1000], got -1", 2)) << all(d);
  EXPECT_TRUE(has(d, "panels[0].snapshot", "missing", 4)) << all(d);
  EXPECT_TRUE(has(d, "panels[0].view.width", "must be in [1, 16384], got 0", 4)) << all(d);
  EXPECT_TRUE(has(d, "panels[0].view.crop[1]", "unknown unit \"furlong\"", 4)) << all(d);
  EXPECT_TRUE(has(d, "panels[0].view.colorbar", "expected true or false", 4)) << all(d);
  EXPECT_TRUE(has(d, "panels[1]", "expected a map with snapshot, view, label, got a scalar", 5)) << all(d);
  EXPECT_TRUE(has(d, "panels[2].view", "expected a map of view keys", 6)) << all(d);
  EXPECT_EQ(d.size(), 9u) << all(d);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LE(d[i - 1].line, d[i].line) << all(d);
  // The scene's message for the same view key.
  EXPECT_TRUE(
      has(errors_of("output:\n  views:\n    - {width: 0}\n"), "output.views[0].width", "must be in [1, 16384], got 0"));

  EXPECT_TRUE(has(panel_errors("output: a.png\npanels: []\n"), "panels", "got an empty list", 2));
  EXPECT_TRUE(has(panel_errors("output: a.png\n"), "panels", "missing", 1));
  EXPECT_TRUE(has(panel_errors("[1, 2]\n"), "", "the top level of a panel spec must be a map", 1));
  EXPECT_TRUE(has(panel_errors("output: a.png\n---\npanels: []\n"), "", "a panel spec is one document", 2));
}

// read_panel_spec() gives the spec as far as it reads and every problem, without throwing, so
// that `magbeads panel` can add the problems of the snapshots it names.
TEST(PanelSpec, ReadPanelSpecKeepsWhatItReadAndListsEveryProblem) {
  const fs::path dir = fs::temp_directory_path() / ("magbeads_read_panel_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "spec.yaml").string();
  std::ofstream(path) << "output: fig.png\nfont_sise: 3\npanels:\n  - {snapshot: a.xyz, view: {width: 0}}\n  - {view: "
                         "{view: side}}\n";
  std::vector<Diagnostic> problems;
  const PanelSpec s = read_panel_spec(path, problems);
  EXPECT_TRUE(has(problems, "font_sise", "unknown key", 2)) << all(problems);
  EXPECT_TRUE(has(problems, "panels[0].view.width", "must be in [1, 16384]", 4)) << all(problems);
  EXPECT_TRUE(has(problems, "panels[1].snapshot", "missing", 5)) << all(problems);
  EXPECT_TRUE(std::is_sorted(problems.begin(), problems.end(), [](auto& x, auto& y) { return x.line < y.line; }));
  ASSERT_EQ(s.panels.size(), 2u);
  EXPECT_EQ(s.panels[0].snapshot, (dir / "a.xyz").string());
  EXPECT_EQ(s.panels[1].snapshot, "") << "a missing snapshot stays empty";
  EXPECT_EQ(s.panels[1].view.view, ViewSpec::Projection::side);
  std::vector<Diagnostic> none;
  read_panel_spec((dir / "no_such.yaml").string(), none);
  EXPECT_TRUE(has(none, "", "cannot open the panel spec")) << all(none);
  fs::remove_all(dir);
}

// A view key is one entry of the view table, for scenes and panels alike.
TEST(PanelSpec, TakesEveryViewKeyOfScenes) {
  const auto panel = panel_spec_keys();
  const auto scene = scene_keys();
  // Both lists are made from the view table: check that they hold view keys at all, and the same
  // number of them, so that a list that lost its view keys cannot pass.
  for (const char* k : {"output.views[].width", "output.views[].colormap", "output.views[].overlay"})
    EXPECT_NE(std::find(scene.begin(), scene.end(), k), scene.end()) << k;
  int scene_views = 0;
  for (const std::string& key : scene) {
    if (key.rfind("output.views[].", 0) != 0) continue;
    ++scene_views;
    const std::string field = key.substr(std::string("output.views[].").size());
    EXPECT_NE(std::find(panel.begin(), panel.end(), "panels[].view." + field), panel.end()) << field;
  }
  const auto panel_views =
      std::count_if(panel.begin(), panel.end(), [](const std::string& k) { return k.rfind("panels[].view.", 0) == 0; });
  EXPECT_EQ(panel_views, scene_views);
  EXPECT_NE(std::find(panel.begin(), panel.end(), "font_size"), panel.end());
  EXPECT_NE(std::find(panel.begin(), panel.end(), "panels[].snapshot"), panel.end());
}

// ---------------------------------------------------------------------------------------
// Films

const char* kFilm = R"(analysis: {structure: true}
output:
  films:
    - name: film
      width: 1280
      height: 720
      panels:
        - {view: {view: top, width: 640, height: 640}, label: top, row_span: 3}
        - {chart: {column: B_T}, label: field}
        - {chart: {column: N_c, range: [1, 4]}}
)";

TEST(Films, AFilmOfViewsAndChartsLoads) {
  const Params p = load_scene_text(kFilm, "film.yaml");
  ASSERT_EQ(p.output.films.size(), 1u);
  const FilmSpec& f = p.output.films[0];
  EXPECT_EQ(f.width, 1280);
  ASSERT_EQ(f.panels.size(), 3u);
  EXPECT_EQ(f.panels[0].kind, FilmPanel::Kind::view);
  EXPECT_EQ(f.panels[0].row_span, 3);
  EXPECT_EQ(f.panels[0].view.width, 640);
  EXPECT_EQ(f.panels[1].kind, FilmPanel::Kind::chart);
  EXPECT_EQ(f.panels[1].chart.column, "B_T");
  EXPECT_EQ(f.panels[2].chart.range, (std::vector<double>{1.0, 4.0}));
  EXPECT_TRUE(same_params(p, load_scene_text(resolved_yaml(p), "resolved.yaml"))) << resolved_yaml(p);
}

TEST(Films, BadFilmsAreReportedAtTheirKeys) {
  const auto d = errors_of(R"(output:
  views: [{name: film}]
  films:
    - name: film
      width: 641
      colums: 2
      panels:
        - {view: {view: top, widht: 10}, chart: {column: B_T}}
        - {chart: {column: lid_fracton}}
        - {chart: {column: lid_fraction}}
        - {chart: {column: contacts}}
        - {chart: {column: B_T, range: [2 G, 1 G]}, column_span: 3}
        - {label: nothing}
)");
  EXPECT_TRUE(has(d, "output.films[0].name", "also the name of output.views[0]", 4)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].width", "is odd", 5)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].colums", "did you mean `output.films[0].columns`?", 6)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[0].view.widht", "did you mean", 8)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[0].chart", "a view or a chart, not both", 8)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[1].chart.column", "did you mean `lid_fraction`?", 9)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[2].chart.column", "set analysis.structure: true", 10)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[3].chart.range", "not known before the run", 11)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[4].chart.range", "lo < hi", 12)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[4].column_span", "more than the film's 2 columns", 12)) << all(d);
  EXPECT_TRUE(has(d, "output.films[0].panels[5]", "missing view: or chart:", 13)) << all(d);
}

// The README's "Views" and "Films" sections name every key of a view, a film, its panels and its
// charts, so a key added to a table and not documented fails here.
TEST(Films, TheReadmeNamesEveryViewAndFilmKey) {
  std::ifstream in(std::string(MAGBEADS_SOURCE_DIR) + "/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const auto section = [&](const std::string& title) {
    const std::size_t a = readme.find("\n## " + title + "\n");
    if (a == std::string::npos) return std::string();
    return readme.substr(a, readme.find("\n## ", a + 1) - a);
  };
  const std::string views = section("Views"), films = section("Films");
  ASSERT_FALSE(views.empty()) << "README has no section \"Views\"";
  ASSERT_FALSE(films.empty()) << "README has no section \"Films\"";
  int n = 0;
  for (const std::string& key : scene_keys()) {
    for (const auto& [prefix, text] : {std::pair{std::string("output.views[]."), &views},
                                       std::pair{std::string("output.films[].panels[].chart."), &films},
                                       std::pair{std::string("output.films[].panels[]."), &films},
                                       std::pair{std::string("output.films[]."), &films}}) {
      if (key.rfind(prefix, 0) != 0 || key.find("].view.") != std::string::npos) continue;
      const std::string field = key.substr(prefix.size());
      if (field.find('.') != std::string::npos) continue;  // a chart key, under its own prefix
      ++n;
      EXPECT_NE(text->find("`" + field + "`"), std::string::npos) << key;
    }
  }
  EXPECT_GT(n, 30) << "scene_keys() lists no view or film keys";
}

}  // namespace
}  // namespace magbeads::sim
