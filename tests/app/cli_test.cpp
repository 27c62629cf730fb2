// The `magbeads` command end to end: exit codes, files written (or not), reproducibility.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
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

using magbeads::test::in_use;
using magbeads::test::kBin;
using magbeads::test::killed_by_sigkill;
using magbeads::test::kSrc;
using magbeads::test::lock_pid;
using magbeads::test::scene;
using magbeads::test::signal_when;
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

// Every file under dir with its size and modification time: equal listings, untouched files.
std::string listing(const fs::path& dir) {
  std::string out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    out += e.path().string();
    if (e.is_regular_file()) {
      std::ostringstream size_and_time;
      size_and_time << ' ' << e.file_size() << ' ' << fs::last_write_time(e.path()).time_since_epoch().count();
      out += size_and_time.str();
    }
    out += "\n";
  }
  return out;
}

// The temporary files (*.tmp) under dir.
std::string temporary_files(const fs::path& dir) {
  std::string out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().extension() == ".tmp") out += e.path().string() + "\n";
  return out;
}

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
  std::string log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + a.string(), &log), 0);
  EXPECT_NE(log.find("on 1 thread(s)"), std::string::npos) << "a 60-bead scene runs on one thread: " << log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + b.string() + " --threads 2", &log), 0);
  EXPECT_NE(log.find("on 2 thread(s)"), std::string::npos) << log;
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
      EXPECT_EQ(out.find("magbeads: "), std::string::npos) << "no error message: " << line << "\n" << out;
    }
  }
  // Each command's help lists its own options, and only those.
  const std::vector<std::pair<std::string, std::vector<std::string>>> options = {
      {"run", {"-o,--output", "--set", "--threads", "--gl", "--force", "--resume", "--allow-unstable"}},
      {"sweep", {"-o,--output", "--set", "--threads", "--gl", "--force", "--resume", "--allow-unstable"}},
      {"check", {"--set", "--allow-unstable"}},
      {"render",
       {"-o,--output", "--scene", "--film", "--interval", "--view", "--color", "--width", "--height", "--crop",
        "--slab", "--gl"}},
      {"panel", {"SPEC.yaml", "-h,--help"}},
      {"analyze", {"-o,--output", "--contact-tol", "--scene"}},
  };
  for (const auto& [cmd, opts] : options) {
    std::string out;
    EXPECT_EQ(magbeads::test::run_command("cli_help", "(" + kBin + " " + cmd + " --help 2>/dev/null)", &out), 0);
    for (const std::string& o : opts)
      EXPECT_NE(out.find("  " + o + " "), std::string::npos) << cmd << " " << o << "\n" << out;
    EXPECT_NE(out.find("exit codes: 0 ok, 1 internal error, 2 bad input"), std::string::npos) << out;
  }
  std::string out;
  EXPECT_EQ(magbeads::test::run_command("cli_help", "(" + kBin + " analyze --help 2>/dev/null)", &out), 0);
  EXPECT_EQ(out.find("sweep SCENE"), std::string::npos) << "analyze's usage only:\n" << out;
  EXPECT_EQ(out.find("--threads"), std::string::npos) << "analyze's options only:\n" << out;
  EXPECT_EQ(sh(kBin + " frobnicate --help"), 2);
}

// Every command refuses an option it does not have, before it touches anything: exit 2, the
// option named (with the closest one it has, when one is close), no output folder made and no
// file written; an unknown option without a value is still an unknown option.
TEST(Cli, EveryCommandRefusesAnUnknownOptionBeforeDoingAnything) {
  const fs::path d = fresh_dir("unknown_option");
  const fs::path pd = fresh_dir("unknown_option_panel");
  fs::create_directories(pd);
  for (const char* f : {"top_and_side.yaml", "snapshot.xyz"}) fs::copy_file(kSrc + "/examples/panel/" + f, pd / f);
  const std::string tiny = scene("tiny.yaml"), sweep = scene("tiny_sweep.yaml");
  const std::string xyz = kSrc + "/tests/data/two_beads.xyz", out = " -o " + d.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" run " + tiny + " --sett run.duration=0.01s" + out, "magbeads run: unknown option --sett; did you mean --set?"},
      {" run " + tiny + out + " --frobnicate", "magbeads run: unknown option --frobnicate"},
      {" sweep " + sweep + " --thread 1" + out, "magbeads sweep: unknown option --thread; did you mean --threads?"},
      {" check " + tiny + " --frobnicate 3", "magbeads check: unknown option --frobnicate"},
      {" check " + tiny + " --frobnicate", "magbeads check: unknown option --frobnicate"},
      {" check " + tiny + " --threads 1", "magbeads check: unknown option --threads"},
      {" render " + xyz + " --widht 100 -o " + (d / "x.png").string(),
       "magbeads render: unknown option --widht; did you mean --width?"},
      {" panel " + (pd / "top_and_side.yaml").string() + " --forse", "magbeads panel: unknown option --forse"},
      {" analyze " + xyz + " --contact-toll 0.1 -o " + (d / "x.xyz").string(),
       "magbeads analyze: unknown option --contact-toll; did you mean --contact-tol?"},
      {" --frobnicate", "magbeads: unknown option --frobnicate"},
  };
  for (const auto& [line, says] : cases) {
    std::string log;
    EXPECT_EQ(sh(kBin + line, &log), 2) << line << "\n" << log;
    EXPECT_NE(log.find(says), std::string::npos) << line << "\n" << log;
    EXPECT_EQ(log.find("needs a value"), std::string::npos) << line << "\n" << log;
    EXPECT_FALSE(fs::exists(d)) << "wrote its output: " << line;
    EXPECT_FALSE(fs::exists(pd / "top_and_side.png")) << "wrote its output: " << line;
  }
  fs::remove_all(pd);
}

// An option's value is checked as that option's own, with its name: --threads and --width want
// integers (not a --set message), --contact-tol a number in [0, 1), --gl a back end; a known
// option without its value says so.  Nothing is written.
TEST(Cli, OptionValuesAreCheckedUnderTheOptionsName) {
  const fs::path d = fresh_dir("option_values");
  const std::string tiny = scene("tiny.yaml"), xyz = kSrc + "/tests/data/two_beads.xyz";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" run " + tiny + " --threads x -o " + d.string(), "magbeads run: --threads: expected an integer"},
      {" sweep " + scene("tiny_sweep.yaml") + " --threads 1.5 -o " + d.string(),
       "magbeads sweep: --threads: expected an integer"},
      {" render " + xyz + " --width abc -o " + (d / "x.png").string(), "magbeads render: --width: expected an integer"},
      {" render " + xyz + " --gl eggl -o " + (d / "x.png").string(),
       "magbeads render: --gl: expected one of osmesa, egl, got 'eggl'; did you mean egl?"},
      {" analyze " + xyz + " --contact-tol 3", "magbeads analyze: --contact-tol: expected a number in [0, 1)"},
      {" run " + tiny + " -o " + d.string() + " --set", "magbeads run: option --set needs a value"},
  };
  for (const auto& [line, says] : cases) {
    std::string log;
    EXPECT_EQ(sh(kBin + line, &log), 2) << line << "\n" << log;
    EXPECT_NE(log.find(says), std::string::npos) << line << "\n" << log;
    EXPECT_EQ(log.find("--set: run.threads"), std::string::npos) << line << "\n" << log;
    EXPECT_FALSE(fs::exists(d)) << "wrote its output: " << line;
  }
  // --set is repeated, and takes the --set=KEY=VALUE form too.
  std::string log;
  EXPECT_EQ(sh(kBin + " check " + tiny + " --set init.n=20 --set=cell.h=2mm", &log), 0) << log;
  EXPECT_NE(log.find("N = 20"), std::string::npos) << log;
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
  const int rc = sh(signal_when("INT", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " +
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

// kill -9 while the run holds its folder's lock, keyed on files the run writes (its first
// checkpoint, then two snapshots far from its end), then --resume: the kernel dropped the lock
// with the process, so the lock file left behind blocks nothing, and the outputs are those of
// an uninterrupted run.
TEST(Cli, KillNineThenResumeIsBitIdenticalAndLeavesNoStaleLock) {
  const fs::path ref = fresh_dir("resume_ref");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kLong), 0);
  EXPECT_FALSE(fs::exists(ref / "checkpoint.bin")) << "a finished run keeps no checkpoint";
  for (const char* when : {"checkpoint.bin", "snapshots/snap_000001.xyz", "snapshots/snap_000002.xyz"}) {
    const fs::path d = fresh_dir(std::string("resume_kill_") + fs::path(when).stem().string());
    std::string log;
    ASSERT_EQ(
        sh(signal_when("KILL", d / when) + kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong, &log),
        killed_by_sigkill)
        << "killed when " << when << " appeared: " << log;
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << "killed when " << when << " appeared";
    ASSERT_NE(slurp(d / ".magbeads.lock").find("pid "), std::string::npos) << "the killed run's lock file stays";
    ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --resume", &log), 0) << log;
    EXPECT_NE(log.find("from step"), std::string::npos) << log;
    EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv")) << "killed when " << when << " appeared";
    for (const char* f : {"final.xyz", "snap_000001.xyz", "snap_000004.xyz"})
      EXPECT_EQ(slurp(ref / "snapshots" / f), slurp(d / "snapshots" / f)) << f << ", killed when " << when;
  }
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
  // The window opens at t = 0.5 s, as snap_000002.xyz is written; the first checkpoint is at
  // 1 ms, snap_000001.xyz at 0.25 s and snap_000003.xyz, inside the window, at 0.75 s.
  const std::vector<std::string> kills = {"checkpoint.bin", "snapshots/snap_000001.xyz", "snapshots/snap_000002.xyz",
                                          "snapshots/snap_000003.xyz"};
  for (std::size_t k = 0; k < kills.size(); ++k) {
    const std::string& file = kills[k];
    const fs::path d = fresh_dir("analysis_kill_" + std::to_string(k));
    std::string log;
    ASSERT_EQ(sh(signal_when("KILL", d / file) + kBin + " run " + sc + " -o " + d.string(), &log), killed_by_sigkill)
        << "killed when " << file << " appeared: " << log;
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << "killed when " << file << " appeared";
    ASSERT_EQ(sh(kBin + " run " + sc + " -o " + d.string() + " --resume", &log), 0) << log;
    EXPECT_NE(log.find("from step"), std::string::npos) << log;
    for (const std::string& f : files) EXPECT_EQ(slurp(ref / f), slurp(d / f)) << f << ", killed when " << file;
    EXPECT_EQ(without_performance(slurp(ref / "summary.json")), without_performance(slurp(d / "summary.json")))
        << "killed when " << file << " appeared";
    EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
  }
}

TEST(Cli, InterruptThenResumeIsBitIdentical) {
  const fs::path ref = fresh_dir("resume_int_ref"), d = fresh_dir("resume_int");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kLong), 0);
  std::string log;
  const int rc =
      sh(signal_when("INT", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong,
         &log);
  ASSERT_EQ(rc, 4) << "the 2 s run should still be going at its first checkpoint: " << log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --resume", &log), 0) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
}

// The thread count is not physics: a run started on 2 threads and killed resumes on 1 (and the
// other way round), bit-identical to an uninterrupted run.
TEST(Cli, ResumeAcceptsAnyThreadCount) {
  const std::string kShort =
      " --set run.duration=0.2s --set output.checkpoint_interval=1ms --set output.snapshot_interval=0.05s";
  const fs::path ref = fresh_dir("resume_threads_ref");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kShort + " --threads 1"), 0);
  for (const auto& [first, second] : {std::pair{"2", "1"}, std::pair{"1", "2"}}) {
    const fs::path d = fresh_dir(std::string("resume_threads_") + first);
    std::string log;
    // Killed as the snapshot at t = 0.05 s appears, with three quarters of the run still to go.
    ASSERT_EQ(sh(signal_when("KILL", d / "snapshots" / "snap_000001.xyz") + kBin + " run " + scene("tiny.yaml") +
                     " -o " + d.string() + kShort + " --threads " + first,
                 &log),
              killed_by_sigkill)
        << log;
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << log;
    ASSERT_EQ(
        sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kShort + " --resume --threads " + second, &log),
        0)
        << "started on " << first << " thread(s), resumed on " << second << ":\n"
        << log;
    EXPECT_NE(log.find(std::string("on ") + second + " thread(s), from step"), std::string::npos) << log;
    EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv")) << first << " -> " << second;
    EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"))
        << first << " -> " << second;
  }
}

TEST(Cli, ResumeRefusesWhatItCannotContinue) {
  const fs::path d = fresh_dir("resume_bad");
  std::string log;
  ASSERT_EQ(
      sh(signal_when("KILL", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong),
      killed_by_sigkill);
  ASSERT_TRUE(fs::exists(d / "checkpoint.bin"));
  const std::string csv_before = slurp(d / "observables.csv.part");
  // Another scene than the one the folder was run with.
  EXPECT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --set run.seed=8 --resume", &log),
            2);
  EXPECT_NE(log.find("scene differs"), std::string::npos) << log;
  EXPECT_NE(log.find("run.seed is 8 here, 7 in the run"), std::string::npos) << "the message names the key\n" << log;
  // A damaged checkpoint: one byte inverted (writing a fixed value would leave the file intact
  // whenever that byte already held it, which depends on the step the kill met).
  {
    std::fstream f(d / "checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(100);
    const int byte = f.get();
    ASSERT_NE(byte, std::char_traits<char>::eof()) << "the checkpoint is shorter than 100 bytes";
    f.seekp(100);
    f.put(static_cast<char>(~byte));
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
  // Killed as its first checkpoint, taken on the wall clock, appears.
  ASSERT_EQ(
      sh(signal_when("KILL", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + opts),
      killed_by_sigkill);
  ASSERT_TRUE(fs::exists(d / "checkpoint.bin"));
  std::string log;
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + opts + " --resume", &log), 0) << log;
  EXPECT_NE(log.find("from step"), std::string::npos) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
}

// A shorter run for the tests of faults: 300 rows of observables (about 41 kB), a checkpoint
// every 100 steps, snapshots every 0.1 s.
const std::string kMid =
    " --set run.duration=0.3s --set output.checkpoint_interval=1ms --set output.snapshot_interval=0.1s";

// Two processes on one folder.  A run is stopped (SIGSTOP: alive, holding its lock, writing
// nothing) at its first checkpoint; a second run, a second --force run and a --resume of that
// folder are each refused at once with exit 2, naming the folder and the live run's pid and
// host, and touch nothing.  The live run is then killed with -9 while it holds the lock and
// resumed; a second --resume of the resuming run is refused the same way, naming the new
// holder; the resumed run ends bit for bit as an uninterrupted run.
TEST(Cli, ASecondProcessOnALiveRunsFolderExitsTwoAndTouchesNothing) {
  const fs::path ref = fresh_dir("lock_ref"), d = fresh_dir("lock_live");
  const std::string run = kBin + " run " + scene("tiny.yaml") + " -o ";
  ASSERT_EQ(sh(run + ref.string() + kMid), 0);
  std::string first_pid;
  {
    magbeads::test::Background live("cli", run + d.string() + kMid);
    ASSERT_TRUE(magbeads::test::wait_for_file(d / "checkpoint.bin")) << "the run wrote no checkpoint";
    live.signal(SIGSTOP);
    first_pid = lock_pid(d);
    ASSERT_FALSE(first_pid.empty()) << slurp(d / ".magbeads.lock");
    ASSERT_NE(slurp("/proc/" + first_pid + "/cmdline").find(d.string()), std::string::npos)
        << "the lock file names the live run";
    const std::string before = listing(d);
    for (const std::string extra : {" --resume", " --force", ""}) {
      std::string log;
      EXPECT_EQ(sh(run + d.string() + kMid + extra, &log), 2) << extra << ": " << log;
      EXPECT_NE(log.find(in_use(d, first_pid)), std::string::npos) << extra << ": " << log;
    }
    EXPECT_EQ(before, listing(d)) << "a refused process touched the folder";
    live.signal(SIGKILL);  // kill -9 while it holds the lock
    EXPECT_EQ(live.wait(), -1);
  }
  magbeads::test::Background resumed("cli", run + d.string() + kMid + " --resume");
  // The resumed run names itself in the lock file as soon as it holds it.
  for (int k = 0; k < 24000 && (lock_pid(d).empty() || lock_pid(d) == first_pid); ++k) ::usleep(5000);
  resumed.signal(SIGSTOP);
  const std::string second_pid = lock_pid(d);
  ASSERT_NE(second_pid, first_pid) << "the killed run's lock blocked the resume";
  std::string log;
  EXPECT_EQ(sh(run + d.string() + kMid + " --resume", &log), 2) << log;
  EXPECT_NE(log.find(in_use(d, second_pid)), std::string::npos) << log;
  resumed.signal(SIGCONT);
  ASSERT_EQ(resumed.wait(&log), 0) << log;
  EXPECT_NE(log.find("from step"), std::string::npos) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  for (const char* f : {"final.xyz", "snap_000001.xyz", "snap_000002.xyz"})
    EXPECT_EQ(slurp(ref / "snapshots" / f), slurp(d / "snapshots" / f)) << f;
}

// A file-size limit (EFBIG, the fault of a full disk without its privileges) stops the run
// with exit 5 and a message that names the file, the operation and the cause, and which
// checkpoint is intact; no temporary file stays, and --resume without the limit ends bit for
// bit as an uninterrupted run.  First the growing observables.csv.part crosses the limit,
// then, in a run whose observables are sparse, the checkpoint itself.
TEST(Cli, AFileSizeLimitStopsTheRunWithExitFiveAndResumeIsBitIdentical) {
  const std::string run = kBin + " run " + scene("tiny.yaml") + " -o ";
  const fs::path ref = fresh_dir("efbig_ref"), d = fresh_dir("efbig_csv");
  ASSERT_EQ(sh(run + ref.string() + kMid), 0);
  std::string log;
  int rc = 0;
  {
    const magbeads::test::FileSizeLimit limit(24 * 1024);
    rc = sh(run + d.string() + kMid, &log);
  }
  ASSERT_EQ(rc, 5) << log;
  EXPECT_NE(log.find("cannot write " + (d / "observables.csv.part").string() + ": File too large (EFBIG); "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("the last checkpoint, t = "), std::string::npos) << log;
  EXPECT_NE(log.find(" s, is intact (" + (d / "checkpoint.bin").string() +
                     "); resume with --resume once the file-size limit (ulimit -f) allows larger files"),
            std::string::npos)
      << log;
  EXPECT_EQ(temporary_files(d), "");
  ASSERT_EQ(sh(run + d.string() + kMid + " --resume", &log), 0) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  for (const char* f : {"final.xyz", "snap_000001.xyz", "snap_000002.xyz"})
    EXPECT_EQ(slurp(ref / "snapshots" / f), slurp(d / "snapshots" / f)) << f;

  // The checkpoint crosses the limit: it grows by the times and energies of every row (24 bytes
  // a row), the observables file by about 200, so with a row every 10 ms and a checkpoint
  // every 5 ms, a limit 100 bytes above the checkpoint the kill left is met by a later checkpoint
  // first, five rows on.  The run is long enough for that however late the kill lands after the
  // first checkpoint.
  const std::string sparse =
      " --set run.duration=0.5s --set output.observables_interval=10ms --set output.checkpoint_interval=5ms"
      " --set output.snapshot_interval=0.1s";
  const fs::path sref = fresh_dir("efbig_ckpt_ref"), c = fresh_dir("efbig_ckpt");
  ASSERT_EQ(sh(run + sref.string() + sparse), 0);
  ASSERT_EQ(sh(signal_when("KILL", c / "checkpoint.bin") + run + c.string() + sparse), killed_by_sigkill);
  const auto first = fs::file_size(c / "checkpoint.bin");
  {
    const magbeads::test::FileSizeLimit limit(first + 100);
    rc = sh(run + c.string() + sparse + " --resume", &log);
  }
  ASSERT_EQ(rc, 5) << log;
  EXPECT_NE(log.find("cannot write " + (c / "checkpoint.bin.tmp").string() +
                     ": File too large (EFBIG); the last "
                     "checkpoint, t = "),
            std::string::npos)
      << log;
  EXPECT_EQ(temporary_files(c), "") << "the partial checkpoint stayed behind";
  ASSERT_EQ(sh(run + c.string() + sparse + " --resume", &log), 0) << log;
  EXPECT_EQ(slurp(sref / "observables.csv"), slurp(c / "observables.csv"));
  for (const char* f : {"final.xyz", "snap_000001.xyz"})
    EXPECT_EQ(slurp(sref / "snapshots" / f), slurp(c / "snapshots" / f)) << f;
}

// A folder made read-only under a run stops it with exit 5 (EACCES), the last checkpoint
// intact; made writable again, --resume ends bit for bit as an uninterrupted run.  A run into a
// read-only folder writes nothing.  Root writes into read-only folders anyway: as root, the runs
// of this test are those of the unprivileged user nobody (setpriv).
TEST(Cli, AFolderMadeReadOnlyUnderARunStopsItWithExitFiveAndResumeIsBitIdentical) {
  std::string as_user;
  if (::geteuid() == 0) {
    if (sh("setpriv --version") != 0)
      GTEST_SKIP() << "running as root without setpriv: no read-only folder can be made";
    as_user = "setpriv --reuid=nobody --regid=nogroup --clear-groups ";
  }
  const std::string run = kBin + " run " + scene("tiny.yaml") + " -o ";
  const fs::path ref = fresh_dir("ro_ref"), base = fresh_dir("ro");
  ASSERT_EQ(sh(run + ref.string() + kMid), 0);
  fs::create_directories(base);
  fs::permissions(base, fs::perms::all);  // the user's folder
  const fs::path d = base / "run";
  std::string log;
  {
    magbeads::test::Background live("cli", as_user + run + d.string() + kMid);
    ASSERT_TRUE(magbeads::test::wait_for_file(d / "checkpoint.bin")) << "the run wrote no checkpoint";
    live.signal(SIGSTOP);
    fs::permissions(d, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                    fs::perm_options::remove);
    live.signal(SIGCONT);
    ASSERT_EQ(live.wait(&log), 5) << log;
  }
  // The stop may fall between a checkpoint's temporary file and its rename: the fault is then
  // met at the rename instead of the creation, with the same cause and the same intact checkpoint.
  const std::string tmp = (d / "checkpoint.bin.tmp").string();
  const std::string tail = ": Permission denied (EACCES); the last checkpoint, t = ";
  EXPECT_TRUE(log.find("cannot create " + tmp + tail) != std::string::npos ||
              log.find("cannot rename " + tmp + " to " + (d / "checkpoint.bin").string() + tail) != std::string::npos)
      << log;
  EXPECT_NE(log.find("resume with --resume once the folder is writable again"), std::string::npos) << log;
  fs::permissions(d, fs::perms::owner_write, fs::perm_options::add);
  ASSERT_EQ(sh(as_user + run + d.string() + kMid + " --resume", &log), 0) << log;
  EXPECT_EQ(slurp(ref / "observables.csv"), slurp(d / "observables.csv"));
  EXPECT_EQ(slurp(ref / "snapshots" / "final.xyz"), slurp(d / "snapshots" / "final.xyz"));
  // A new run inside a read-only folder: refused before anything is written.
  fs::permissions(base, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  EXPECT_EQ(sh(as_user + run + (base / "new").string() + kMid, &log), 5) << log;
  EXPECT_NE(log.find("Permission denied (EACCES); nothing was written"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(base / "new"));
  fs::permissions(base, fs::perms::owner_write, fs::perm_options::add);
}

// The output folder removed under a live run: the run stops with exit 5 at its next write,
// says that the folder and its checkpoint are gone and that the scene must run again, and
// makes nothing again in its place.
TEST(Cli, AFolderRemovedUnderARunStopsItWithExitFiveSayingNothingIsLeft) {
  const fs::path d = fresh_dir("removed");
  std::string log;
  magbeads::test::Background live("cli", kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kMid);
  ASSERT_TRUE(magbeads::test::wait_for_file(d / "checkpoint.bin")) << "the run wrote no checkpoint";
  live.signal(SIGSTOP);
  fs::remove_all(d);
  live.signal(SIGCONT);
  ASSERT_EQ(live.wait(&log), 5) << log;
  EXPECT_NE(log.find("No such file or directory (ENOENT); the output folder " + d.string() +
                     " is gone, and its checkpoint with it: nothing is left to resume; run the scene again"),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(d)) << "the stopped run made its folder again";
}
