// The `magbeads` command end to end: exit codes, files written (or not), reproducibility.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "sim/io/snapshot.hpp"
#include "tests/command_test_util.hpp"
#ifdef MAGBEADS_HAVE_RENDER_TESTS
#include "render/image.hpp"
#endif

namespace fs = std::filesystem;

namespace {

using magbeads::test::kBin;
using magbeads::test::kSrc;
using magbeads::test::scene;
using magbeads::test::signal_after;
using magbeads::test::slurp;

int sh(const std::string& cmd, std::string* log = nullptr) { return magbeads::test::run_command("cli", cmd, log); }

// summary.json without its "performance" object, the one part that describes the machine and the wall clock
// (wall time, steps/s, steps and list rebuilds since the start or the resume) and not the run.
std::string without_performance(const std::string& json) {
  const std::size_t a = json.find("  \"performance\": {");
  if (a == std::string::npos) return json;
  const std::size_t b = json.find("\n  }", a);
  if (b == std::string::npos) return json;
  const std::size_t e = json.find('\n', b + 1);
  return json.substr(0, a) + json.substr(e == std::string::npos ? json.size() : e + 1);
}
fs::path fresh_dir(const std::string& name) { return magbeads::test::fresh_dir("cli", name); }

}  // namespace

TEST(Cli, RunWritesEveryOutput) {
  const fs::path d = fresh_dir("run");
  std::string log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string(), &log), 0) << log;
  EXPECT_TRUE(fs::exists(d / "scene.resolved.yaml"));
  EXPECT_TRUE(fs::exists(d / "observables.csv"));
  EXPECT_TRUE(fs::exists(d / "summary.json"));
  EXPECT_TRUE(fs::exists(d / "snapshots" / "final.xyz"));
  EXPECT_TRUE(fs::exists(d / "snapshots" / "snap_000003.xyz"));
  EXPECT_FALSE(fs::exists(d / "observables.csv.part"));
  // One row per millisecond from t = 0 to 30 ms, plus the header.
  const std::string csv = slurp(d / "observables.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 31);
  EXPECT_NE(log.find(d.string()), std::string::npos) << "the run says where its outputs are";
  const std::string summary = slurp(d / "summary.json");
  EXPECT_NE(summary.find("\"steps_per_s\""), std::string::npos);
  EXPECT_NE(summary.find("\"gamma_n_bead_kg_per_s\""), std::string::npos);
}

TEST(Cli, SameSceneTwiceIsBitIdenticalAndResolvedSceneReproducesTheRun) {
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b"), c = fresh_dir("det_c");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + a.string()), 0);
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + b.string() + " --threads 1"), 0);
  ASSERT_EQ(sh(kBin + " run " + (a / "scene.resolved.yaml").string() + " -o " + c.string()), 0);
  const std::string fa = slurp(a / "snapshots" / "final.xyz");
  ASSERT_FALSE(fa.empty());
  EXPECT_EQ(fa, slurp(b / "snapshots" / "final.xyz")) << "thread count changed the result";
  EXPECT_EQ(fa, slurp(c / "snapshots" / "final.xyz")) << "resolved scene does not reproduce the run";
  EXPECT_EQ(slurp(a / "observables.csv"), slurp(b / "observables.csv"));
  EXPECT_EQ(slurp(a / "observables.csv"), slurp(c / "observables.csv"));
}

TEST(Cli, SetOverridesAKey) {
  const fs::path d = fresh_dir("set");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + " --set init.n=25"), 0);
  const std::string xyz = slurp(d / "snapshots" / "final.xyz");
  EXPECT_EQ(xyz.substr(0, xyz.find('\n')), "25");
}

TEST(Cli, BadSceneExitsTwoAndWritesNothing) {
  const fs::path d = fresh_dir("bad");
  std::string log;
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + " --set cell.hh=2mm", &log), 2);
  EXPECT_NE(log.find("cell.hh"), std::string::npos) << log;
  EXPECT_NE(log.find("did you mean"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d)) << "a rejected scene must not create its output folder";
  EXPECT_EQ(sh(kBin + " run " + scene("no_such_scene.yaml") + " -o " + d.string(), &log), 2);
  EXPECT_FALSE(fs::exists(d));
  EXPECT_EQ(sh(kBin + " check " + scene("tiny.yaml") + " --set run.dt=1e-3", &log), 2);
  EXPECT_NE(log.find("run.dt"), std::string::npos) << log;
}

TEST(Cli, EveryBadSceneInTheCorpusExitsTwo) {
  const fs::path bad = kSrc + "/tests/data/bad";
  if (!fs::exists(bad)) GTEST_SKIP() << "no bad-scene corpus";
  int n = 0;
  for (const auto& e : fs::directory_iterator(bad)) {
    if (e.path().extension() != ".yaml") continue;
    const fs::path d = fresh_dir("corpus");
    std::string log;
    EXPECT_EQ(sh(kBin + " run " + e.path().string() + " -o " + d.string(), &log), 2) << e.path() << "\n" << log;
    EXPECT_FALSE(fs::exists(d)) << e.path();
    ++n;
  }
  EXPECT_GT(n, 5);
}

TEST(Cli, RefusesToOverwriteAnEarlierRun) {
  const fs::path d = fresh_dir("keep");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string()), 0);
  const std::string before = slurp(d / "observables.csv");
  std::string log;
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + " --set run.seed=99", &log), 2);
  EXPECT_NE(log.find("--force"), std::string::npos) << log;
  EXPECT_EQ(before, slurp(d / "observables.csv")) << "the earlier run's results were touched";
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + " --set run.seed=99 --force"), 0);
  EXPECT_NE(before, slurp(d / "observables.csv"));
}

TEST(Cli, NumericalFailureExitsThreeNamingTheBeadAndKeepsOutputs) {
  const fs::path d = fresh_dir("blowup");
  std::string log;
  // The margins refuse it up front (predicted overlap); --allow-unstable runs it into the failure.
  EXPECT_EQ(sh(kBin + " run " + scene("soft_blowup.yaml") + " -o " + d.string(), &log), 2) << log;
  EXPECT_NE(log.find("--allow-unstable"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d)) << "a refused scene writes nothing";
  EXPECT_EQ(sh(kBin + " run " + scene("soft_blowup.yaml") + " -o " + d.string() + " --allow-unstable", &log), 3) << log;
  EXPECT_NE(log.find("bead "), std::string::npos) << log;
  EXPECT_NE(log.find("contact.k_n"), std::string::npos) << "says what to change: " << log;
  EXPECT_TRUE(fs::exists(d / "observables.csv"));
  EXPECT_TRUE(fs::exists(d / "snapshots" / "failed.xyz"));
  EXPECT_NE(slurp(d / "summary.json").find("numerical failure"), std::string::npos);
}

TEST(Cli, CheckPrintsDerivedQuantitiesAndMargins) {
  std::string log;
  ASSERT_EQ(sh(kBin + " check " + kSrc + "/scenes/demo.yaml", &log), 0) << log;
  EXPECT_NE(log.find("steps per bead-bead contact"), std::string::npos) << log;
  EXPECT_NE(log.find("gamma_n"), std::string::npos) << log;
}

TEST(Cli, CheckAndRunRefuseAnUnstableDtUnlessAllowed) {
  const fs::path d = fresh_dir("unstable");
  std::string log;
  EXPECT_EQ(sh(kBin + " check " + scene("tiny.yaml") + " --set contact.k_n=1e5", &log), 2) << log;
  EXPECT_NE(log.find("use run.dt <= 1.4e-06 s"), std::string::npos) << "suggests a dt: " << log;
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " --set contact.k_n=1e5 -o " + d.string(), &log), 2) << log;
  EXPECT_FALSE(fs::exists(d));
  ASSERT_EQ(sh(kBin + " check " + scene("tiny.yaml") + " --set contact.k_n=1e5 --allow-unstable", &log), 0) << log;
  EXPECT_NE(log.find("TOO SHORT"), std::string::npos) << log;
  EXPECT_NE(log.find("tangential"), std::string::npos) << log;
  EXPECT_NE(log.find("magnetic"), std::string::npos) << log;
  EXPECT_NE(log.find("implicit"), std::string::npos) << log;
}

TEST(Cli, UnknownCommandAndHelp) {
  EXPECT_EQ(sh(kBin + " frobnicate"), 2);
  EXPECT_EQ(sh(kBin + " --help"), 0);
}

// `magbeads COMMAND --help` (or -h) prints that command's usage on stdout and exits 0, for
// every command, wherever the option stands; an unknown command stays an error.
TEST(Cli, EveryCommandsHelpPrintsItsUsageAndExitsZero) {
  for (const char* cmd : {"run", "sweep", "check", "render", "panel", "analyze"}) {
    for (const std::string& line : {std::string(" ") + cmd + " --help", std::string(" ") + cmd + " -h",
                                    std::string(" ") + cmd + " SOMETHING.yaml --help"}) {
      std::string out;
      const int rc = magbeads::test::run_command("cli_help", "(" + kBin + line + " 2>/dev/null)", &out);
      EXPECT_EQ(rc, 0) << line << "\n" << out;
      EXPECT_NE(out.find(std::string("usage: magbeads ") + cmd), std::string::npos) << line << "\n" << out;
      EXPECT_NE(out.find(std::string("  ") + cmd + " "), std::string::npos) << line << "\n" << out;
      EXPECT_EQ(out.find("magbeads: "), std::string::npos) << "no error message: " << line << "\n" << out;
    }
  }
  std::string out;
  EXPECT_EQ(magbeads::test::run_command("cli_help", "(" + kBin + " analyze --help 2>/dev/null)", &out), 0);
  EXPECT_NE(out.find("--contact-tol"), std::string::npos) << out;
  EXPECT_EQ(out.find("sweep SCENE"), std::string::npos) << "analyze's usage only:\n" << out;
  EXPECT_EQ(sh(kBin + " frobnicate --help"), 2);
}

// Two beads 2 mm apart (a = 1 mm) have no first neighbours: d_z and d_rho are averages over
// no pair, so analyze reports them as null, not as a 0 that reads as a measurement.
TEST(Cli, AnalyzeWritesNullDistancesWithoutFirstNeighbours) {
  std::string out;
  ASSERT_EQ(magbeads::test::run_command(
                "cli_null", "(" + kBin + " analyze " + kSrc + "/tests/data/two_beads.xyz 2>/dev/null)", &out),
            0)
      << out;
  EXPECT_NE(out.find("\"contact_pairs\": 0,"), std::string::npos) << out;
  for (const char* key : {"d_z_over_a", "d_z_std_over_a", "d_rho_over_a", "d_rho_std_over_a"})
    EXPECT_NE(out.find(std::string("\"") + key + "\": null,"), std::string::npos) << key << "\n" << out;
}

// A scene that reads two beads from a file runs without init.n; one whose init.n is not the
// file's count is refused at that key (file:line:col, exit 2) and writes nothing.
TEST(Cli, InitFileRunsWithTheFilesBeadCount) {
  const fs::path d = fresh_dir("init_file"), bad = fresh_dir("init_file_bad");
  const fs::path scene_dir = fresh_dir("init_file_scene");
  fs::create_directories(scene_dir);
  const std::string body =
      "cell: {lx: 10 mm, ly: 10 mm, h: 1.8 mm}\nrun: {duration: 2 ms}\ninit:\n  kind: file\n  file: " + kSrc +
      "/tests/data/two_beads.xyz\n";
  std::ofstream(scene_dir / "two.yaml") << body;
  std::ofstream(scene_dir / "two_n5.yaml") << body << "  n: 5\n";
  std::string log;
  ASSERT_EQ(sh(kBin + " run " + (scene_dir / "two.yaml").string() + " -o " + d.string(), &log), 0) << log;
  EXPECT_NE(slurp(d / "summary.json").find("\"N\": 2,"), std::string::npos) << slurp(d / "summary.json");
  EXPECT_EQ(sh(kBin + " run " + (scene_dir / "two_n5.yaml").string() + " -o " + bad.string(), &log), 2) << log;
  EXPECT_NE(log.find((scene_dir / "two_n5.yaml").string() + ":6:"), std::string::npos) << log;
  EXPECT_NE(log.find("init.n"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(bad)) << "a refused scene wrote its folder";
  fs::remove_all(scene_dir);
}

TEST(Cli, AnalyzeReportsStructureAndWritesAnnotatedSnapshot) {
  const fs::path d = fresh_dir("analyze");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string()), 0);
  std::string log;
  const fs::path out = d / "annotated.xyz";
  ASSERT_EQ(sh(kBin + " analyze " + (d / "snapshots" / "final.xyz").string() + " -o " + out.string(), &log), 0) << log;
  for (const char* key : {"\"d_z_over_a\"", "\"d_rho_over_a\"", "\"N_c\"", "\"upright_triangles\""})
    EXPECT_NE(log.find(key), std::string::npos) << key << "\n" << log;
  // The stars-and-chains measures (Sec. III-IV), and the output is JSON (null, not nan).
  for (const char* key :
       {"\"lid_fraction\": ", "\"lid_beads\": ", "\"stars\": ", "\"star_beads\": ", "\"star_bead_fraction\": ",
        "\"upright_fraction\": ", "\"chain_size_counts\": [", "\"long_chain_beads\": ", "\"g_peak1_over_a\": ",
        "\"g_peak1_height\": ", "\"g_peak2_over_a\": ", "\"g_peak2_height\": ", "\"g_peak2_over_drho\": ",
        "\"g_peak_ratio\": ", "\"lid_threshold_over_a\": ", "\"sandpaper_thickness_m\": 8.5e-05",
        "\"sandpaper_thickness_from\": \"default\""})
    EXPECT_NE(log.find(key), std::string::npos) << key << "\n" << log;
  EXPECT_EQ(log.find("nan"), std::string::npos) << log;
  const std::string xyz = slurp(out);
  EXPECT_NE(xyz.find("chain:"), std::string::npos);
  EXPECT_NE(xyz.find("domain:"), std::string::npos);
  EXPECT_EQ(sh(kBin + " analyze " + (d / "nothing.xyz").string()), 2);
  // --contact-tol: a looser tolerance finds at least as many first-neighbour pairs; a bad one is refused.
  const auto pairs = [](const std::string& json) {
    const std::size_t k = json.find("\"contact_pairs\": ");
    return k == std::string::npos ? -1 : std::stoi(json.substr(k + 17));
  };
  const std::string snap = (d / "snapshots" / "final.xyz").string();
  std::string strict, loose;
  ASSERT_EQ(sh(kBin + " analyze " + snap + " --contact-tol 0", &strict), 0) << strict;
  ASSERT_EQ(sh(kBin + " analyze " + snap + " --contact-tol 0.5", &loose), 0) << loose;
  EXPECT_NE(strict.find("\"contact_tol\": 0,"), std::string::npos) << strict;
  EXPECT_GE(pairs(strict), 0);
  EXPECT_GT(pairs(loose), pairs(strict)) << "half a diameter of tolerance finds more neighbours";
  EXPECT_EQ(sh(kBin + " analyze " + snap + " --contact-tol 1.5", &log), 2);
  EXPECT_NE(log.find("--contact-tol"), std::string::npos) << log;
}

// Four ideal stars at h/a = 1.8 (Sec. III): a lid bead above three floor beads at Eq. 9's d_rho.
TEST(Cli, AnalyzeCountsStarsAndTakesTheSandpaperFromAScene) {
  const fs::path d = fresh_dir("analyze_stars");
  const double a = 1e-3, xi = 85e-6, h = 1.8e-3, pi = std::acos(-1.0);
  const double zlo = xi + a / 2, zhi = h - a / 2, drho = std::sqrt(1.0 - (zhi - zlo) * (zhi - zlo) / (a * a)) * a;
  magbeads::sim::Snapshot s;
  s.lx = s.ly = 12e-3, s.h = h, s.z_cell = 2e-6;
  for (const double x : {3e-3, 9e-3})
    for (const double y : {3e-3, 9e-3}) {
      s.pos.push_back({x, y, s.z_cell + zhi});
      for (int k = 0; k < 3; ++k)
        s.pos.push_back({x + drho * std::cos(2 * pi * k / 3), y + drho * std::sin(2 * pi * k / 3), s.z_cell + zlo});
    }
  fs::create_directories(d);
  const std::string snap = (d / "stars.xyz").string();
  magbeads::sim::write_xyz(snap, s);
  std::string log;
  ASSERT_EQ(sh(kBin + " analyze " + snap, &log), 0) << log;
  EXPECT_NE(log.find("\"stars\": 4,"), std::string::npos) << log;
  EXPECT_NE(log.find("\"lid_fraction\": 0.25,"), std::string::npos) << log;
  EXPECT_NE(log.find("\"star_bead_fraction\": 1,"), std::string::npos) << log;
  EXPECT_NE(log.find("\"chain_size_counts\": [0, 0, 0, 4, 0, 0, 0, 0, 0, 0, 0, 0],"), std::string::npos) << log;
  // Four stars alone in a closed cell: no second neighbour beyond sqrt(3) d_rho within 2.5 a.
  const std::size_t k = log.find("\"g_peak2_over_drho\": ");
  ASSERT_NE(k, std::string::npos) << log;
  EXPECT_NEAR(std::stod(log.substr(k + 21)), std::sqrt(3.0), 0.05) << log;
  EXPECT_NE(log.find("\"lid_threshold_over_a\": 0.9425,"), std::string::npos) << log;  // (xi + h) / 2a
  // --scene: the sandpaper thickness of the scene moves the threshold to (0 + h) / 2.
  const fs::path bare = d / "bare.yaml";
  std::ofstream(bare) << "cell: {lx: 12 mm, ly: 12 mm, h: 1.8 mm, sandpaper_thickness: 0 mm}\ninit: {n: 16}\n";
  ASSERT_EQ(sh(kBin + " analyze " + snap + " --scene " + bare.string(), &log), 0) << log;
  EXPECT_NE(log.find("\"sandpaper_thickness_m\": 0,"), std::string::npos) << log;
  EXPECT_NE(log.find("\"sandpaper_thickness_from\": \"" + bare.string() + "\""), std::string::npos) << log;
  EXPECT_NE(log.find("\"lid_threshold_over_a\": 0.9,"), std::string::npos) << log;
  EXPECT_NE(log.find("\"stars\": 4,"), std::string::npos) << log;
  EXPECT_EQ(sh(kBin + " analyze " + snap + " --scene " + (d / "missing.yaml").string(), &log), 2) << log;
}

TEST(Cli, InterruptFinishesTheStepFinalisesOutputsAndExitsFour) {
  const fs::path d = fresh_dir("interrupt");
  std::string log;
  // A run far longer than the 1.5 s before SIGINT; with the renderer it films a view, so the
  // movie must be finalised too.
#ifdef MAGBEADS_HAVE_RENDER_TESTS
  const std::string view = " --set 'output.views=[{name: top, width: 64, height: 64}]'";
#else
  const std::string view;  // a build without the renderer refuses views (exit 2)
#endif
  const int rc = sh(signal_after("INT", "0.5", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
                        d.string() + " --set run.duration=100s" + view,
                    &log);
  EXPECT_EQ(rc, 4) << log;
  EXPECT_TRUE(fs::exists(d / "observables.csv")) << log;
  EXPECT_FALSE(fs::exists(d / "observables.csv.part"));
  EXPECT_TRUE(fs::exists(d / "snapshots" / "final.xyz"));
  EXPECT_NE(slurp(d / "summary.json").find("interrupted"), std::string::npos);
#ifdef MAGBEADS_HAVE_RENDER_TESTS
  ASSERT_TRUE(fs::exists(d / "top.mp4")) << "the movie was not finalised";
  EXPECT_GT(fs::file_size(d / "top.mp4"), 0u);
  EXPECT_FALSE(fs::exists(d / "top.mp4.part"));
#endif
}

#ifdef MAGBEADS_HAVE_RENDER_TESTS
TEST(Cli, RenderDrawsASnapshotAndRejectsBadInput) {
  const fs::path d = fresh_dir("render");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string()), 0);
  const std::string xyz = (d / "snapshots" / "final.xyz").string();
  std::string log;
  EXPECT_EQ(sh(kBin + " render " + xyz + " -o " + (d / "top.png").string() + " --width 120 --height 90", &log), 0)
      << log;
  EXPECT_GT(fs::file_size(d / "top.png"), 100u);
  EXPECT_EQ(sh(kBin + " render " + xyz + " -o " + (d / "side.png").string() + " --view side --color speed", &log), 0)
      << log;
  EXPECT_TRUE(fs::exists(d / "side.png"));
  EXPECT_EQ(sh(kBin + " render " + xyz + " -o " + (d / "bad.png").string() + " --view topp", &log), 2);
  EXPECT_NE(log.find("did you mean"), std::string::npos) << log;
  EXPECT_EQ(sh(kBin + " render " + (d / "none.xyz").string() + " -o " + (d / "bad.png").string(), &log), 2);
  EXPECT_FALSE(fs::exists(d / "bad.png"));
}

// The panel example of examples/panel runs as shipped (copied elsewhere, so that the source
// tree stays clean): one PNG with the top view above the side view, both labelled; a spec with
// a misspelt key exits 2 naming file, line and key, and writes nothing.
TEST(Cli, PanelExampleRendersAndABadSpecExitsTwo) {
  const fs::path d = fresh_dir("panel_example");
  fs::create_directories(d);
  for (const char* f : {"top_and_side.yaml", "snapshot.xyz"}) fs::copy_file(kSrc + "/examples/panel/" + f, d / f);
  std::string log;
  ASSERT_EQ(sh(kBin + " panel " + (d / "top_and_side.yaml").string(), &log), 0) << log;
  const magbeads::render::Image img = magbeads::render::read_png((d / "top_and_side.png").string());
  EXPECT_EQ(img.width, 8 + 480 + 8) << "one column of 480 px panels with 8 px padding";
  EXPECT_EQ(img.height, 8 + (24 + 420) + 8 + (24 + 120) + 8)
      << "two rows, each as tall as its panel and label strip (16 px font): nothing blank below the side view";
  // The same spec with font_size misspelt.
  std::string spec = slurp(d / "top_and_side.yaml");
  const std::size_t at = spec.find("font_size:");
  ASSERT_NE(at, std::string::npos);
  spec.replace(at, 10, "font_sise:");
  spec.replace(spec.find("output: top_and_side.png"), 24, "output: bad.png");
  const int line = 1 + static_cast<int>(std::count(spec.begin(), spec.begin() + static_cast<long>(at), '\n'));
  std::ofstream(d / "bad.yaml") << spec;
  EXPECT_EQ(sh(kBin + " panel " + (d / "bad.yaml").string(), &log), 2) << log;
  EXPECT_NE(log.find((d / "bad.yaml").string() + ":" + std::to_string(line) + ":"), std::string::npos) << log;
  EXPECT_NE(log.find("font_sise: unknown key"), std::string::npos) << log;
  EXPECT_NE(log.find("did you mean `font_size`?"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d / "bad.png"));
  EXPECT_EQ(sh(kBin + " panel " + (d / "missing.yaml").string(), &log), 2) << log;
}

// --crop draws a window of the cell (the paper's 30 mm x 30 mm panels of a 60 mm cell): the
// quarter [0, 6 mm]^2 of the 12 mm cell, drawn at the same size, shows its beads twice as wide,
// so it is a different picture with foreground where that quarter has beads; a crop that is not
// four lengths is refused and writes nothing.
TEST(Cli, RenderCropsAWindowSlabsASideViewAndRefusesABadCrop) {
  const fs::path d = fresh_dir("render_crop");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string()), 0);
  const std::string xyz = (d / "snapshots" / "final.xyz").string();
  std::string log;
  const std::string size = " --width 120 --height 120";
  ASSERT_EQ(sh(kBin + " render " + xyz + " -o " + (d / "whole.png").string() + size, &log), 0) << log;
  ASSERT_EQ(
      sh(kBin + " render " + xyz + " -o " + (d / "crop.png").string() + size + " --crop '[0 mm, 0 mm, 6 mm, 6 mm]'",
         &log),
      0)
      << log;
  const magbeads::render::Image whole = magbeads::render::read_png((d / "whole.png").string());
  const magbeads::render::Image crop = magbeads::render::read_png((d / "crop.png").string());
  ASSERT_EQ(crop.width, 120);
  ASSERT_EQ(crop.height, 120);
  // Background: the corner pixel of the whole-cell picture (the cell outline is inside it).
  const std::array<std::uint8_t, 3> bg{whole.rgba[0], whole.rgba[1], whole.rgba[2]};
  const magbeads::render::ImageDiff diff = magbeads::render::compare_images(whole, crop, bg);
  EXPECT_GT(diff.coverage_b, 0.05) << "the window has beads";
  EXPECT_GT(diff.mse, 100.0) << "the window is not the whole cell";
  // --slab keeps a side view's beads within a band along the viewing axis: a 1 mm band of the
  // 12 mm cell shows fewer beads than the whole depth.
  ASSERT_EQ(sh(kBin + " render " + xyz + " -o " + (d / "side.png").string() + size + " --view side", &log), 0) << log;
  ASSERT_EQ(
      sh(kBin + " render " + xyz + " -o " + (d / "slab.png").string() + size + " --view side --slab '[5.5 mm, 6.5 mm]'",
         &log),
      0)
      << log;
  const magbeads::render::ImageDiff sd = magbeads::render::compare_images(
      magbeads::render::read_png((d / "side.png").string()), magbeads::render::read_png((d / "slab.png").string()), bg);
  EXPECT_GT(sd.coverage_b, 0.0) << "the band has beads";
  EXPECT_LT(sd.coverage_b, 0.8 * sd.coverage_a) << "the band hides the beads outside it";
  EXPECT_EQ(sh(kBin + " render " + xyz + " -o " + (d / "bad.png").string() + " --crop '[0 mm, 6 mm]'", &log), 2);
  EXPECT_NE(log.find("crop"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d / "bad.png"));
}
#endif

// A run long enough to be killed mid-way on any machine, checkpointing every 100 steps.
const std::string kLong =
    " --set run.duration=2s --set output.checkpoint_interval=1ms --set output.snapshot_interval=0.5s";

TEST(Cli, KillNineAtRandomMomentsThenResumeIsBitIdentical) {
  const fs::path ref = fresh_dir("resume_ref");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kLong), 0);
  EXPECT_FALSE(fs::exists(ref / "checkpoint.bin")) << "a finished run keeps no checkpoint";
  int resumed = 0;
  for (const char* when : {"0", "0.3", "0.9"}) {  // seconds after the first checkpoint
    const fs::path d = fresh_dir(std::string("resume_kill_") + when);
    std::string log;
    const int rc = sh(signal_after("KILL", when, d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
                          d.string() + kLong,
                      &log);
    if (rc == 0) continue;  // this machine finished first: nothing to resume
    ++resumed;
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << "killed at " << when << " s before any checkpoint";
    ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --resume", &log), 0) << log;
    EXPECT_NE(log.find("from step"), std::string::npos) << log;
    EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv")) << "killed at " << when << " s";
    for (const char* f : {"final.xyz", "snap_000001.xyz", "snap_000004.xyz"})
      EXPECT_EQ(slurp(ref / "snapshots" / f), slurp(d / "snapshots" / f)) << f << ", killed at " << when << " s";
  }
  EXPECT_GT(resumed, 0) << "every run finished before its kill: nothing was tested";
}

// A run with analysis: (velocity PDFs, structure samples, g(rho), wedge angles) killed before
// and inside its averaging window resumes bit for bit: every CSV it writes, and summary.json
// but for the wall-clock performance figures, are those of an uninterrupted run.
TEST(Cli, KillNineBeforeAndInsideTheAnalysisWindowThenResumeIsBitIdentical) {
  const std::string sc = scene("tiny_analysis.yaml");
  const fs::path ref = fresh_dir("analysis_ref");
  ASSERT_EQ(sh(kBin + " run " + sc + " -o " + ref.string()), 0);
  const std::vector<std::string> files = {"observables.csv", "velocity_pdf.csv", "structure.csv",
                                          "g_rho.csv",       "theta.csv",        "wedges.csv"};
  const std::string structure = slurp(ref / "structure.csv");
  ASSERT_GT(std::count(structure.begin(), structure.end(), '\n'), 2) << "the window holds samples";
  // The window opens at t = 0.5 s, as snap_000002.xyz is written; the first checkpoint is at 1 ms.
  const std::vector<std::pair<std::string, std::string>> kills = {{"checkpoint.bin", "0"},
                                                                  {"snapshots/snap_000001.xyz", "0"},
                                                                  {"snapshots/snap_000002.xyz", "0"},
                                                                  {"snapshots/snap_000002.xyz", "0.3"},
                                                                  {"snapshots/snap_000003.xyz", "0"}};
  int resumed = 0;
  for (std::size_t k = 0; k < kills.size(); ++k) {
    const auto& [file, when] = kills[k];
    const fs::path d = fresh_dir("analysis_kill_" + std::to_string(k));
    std::string log;
    const int rc = sh(signal_after("KILL", when, d / file) + kBin + " run " + sc + " -o " + d.string(), &log);
    if (rc == 0) continue;  // this machine finished first: nothing to resume
    ++resumed;
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << "killed " << when << " s after " << file;
    ASSERT_EQ(sh(kBin + " run " + sc + " -o " + d.string() + " --resume", &log), 0) << log;
    EXPECT_NE(log.find("from step"), std::string::npos) << log;
    for (const std::string& f : files)
      EXPECT_EQ(slurp(ref / f), slurp(d / f)) << f << ", killed " << when << " s after " << file;
    EXPECT_EQ(without_performance(slurp(ref / "summary.json")), without_performance(slurp(d / "summary.json")))
        << "killed " << when << " s after " << file;
    EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
  }
  EXPECT_GT(resumed, 0) << "every run finished before its kill: nothing was tested";
}

TEST(Cli, InterruptThenResumeIsBitIdentical) {
  const fs::path ref = fresh_dir("resume_int_ref"), d = fresh_dir("resume_int");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kLong), 0);
  std::string log;
  const int rc = sh(signal_after("INT", "0.3", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
                        d.string() + kLong,
                    &log);
  ASSERT_EQ(rc, 4) << "the 2 s run should still be going 0.3 s after its first checkpoint: " << log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --resume", &log), 0) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
}

// The thread count is not physics: a run started on 2 threads and killed resumes on 1 (and the
// other way round), bit-identical to an uninterrupted run.
TEST(Cli, ResumeAcceptsAnyThreadCount) {
  const std::string kShort =
      " --set run.duration=0.4s --set output.checkpoint_interval=1ms --set output.snapshot_interval=0.1s";
  const fs::path ref = fresh_dir("resume_threads_ref");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kShort + " --threads 1"), 0);
  for (const auto& [first, second] : {std::pair{"2", "1"}, std::pair{"1", "2"}}) {
    const fs::path d = fresh_dir(std::string("resume_threads_") + first);
    std::string log;
    const int rc = sh(signal_after("KILL", "0.1", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
                          d.string() + kShort + " --threads " + first,
                      &log);
    if (rc == 0) continue;  // finished before the kill: nothing to resume
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << log;
    ASSERT_EQ(
        sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kShort + " --resume --threads " + second, &log),
        0)
        << "started on " << first << " thread(s), resumed on " << second << ":\n"
        << log;
    EXPECT_NE(log.find("from step"), std::string::npos) << log;
    EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv")) << first << " -> " << second;
    EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"))
        << first << " -> " << second;
  }
}

TEST(Cli, ResumeRefusesWhatItCannotContinue) {
  const fs::path d = fresh_dir("resume_bad");
  std::string log;
  ASSERT_NE(sh(signal_after("KILL", "0.1", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
               d.string() + kLong),
            0);
  ASSERT_TRUE(fs::exists(d / "checkpoint.bin"));
  const std::string csv_before = slurp(d / "observables.csv.part");
  // Another scene than the one the folder was run with.
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --set run.seed=8 --resume", &log),
            2);
  EXPECT_NE(log.find("scene differs"), std::string::npos) << log;
  EXPECT_NE(log.find("run.seed is 8 here, 7 in the run"), std::string::npos) << "the message names the key\n" << log;
  // A damaged checkpoint.
  {
    std::fstream f(d / "checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x7f');
  }
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --resume", &log), 2);
  EXPECT_NE(log.find("checksum"), std::string::npos) << log;
  EXPECT_EQ(csv_before, slurp(d / "observables.csv.part")) << "a refused resume touched the outputs";
  // A finished run.
  const fs::path done = fresh_dir("resume_done");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + done.string()), 0);
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + done.string() + " --resume", &log), 2);
  EXPECT_NE(log.find("complete"), std::string::npos) << log;
}

TEST(Cli, WallClockCheckpointsResumeBitIdentically) {
  const std::string opts =
      " --set run.duration=2s --set output.checkpoint_interval=0 --set output.checkpoint_wall_interval=0.1s";
  const fs::path ref = fresh_dir("wall_ref"), d = fresh_dir("wall_kill");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + opts), 0);
  ASSERT_NE(sh(signal_after("KILL", "0.15", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
               d.string() + opts),
            0);
  ASSERT_TRUE(fs::exists(d / "checkpoint.bin"));
  std::string log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + opts + " --resume", &log), 0) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
}
