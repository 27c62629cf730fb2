// `magbeads sweep` end to end: the table's rows and values, a failing variant, bad values
// refused up front, --resume, and mpirun -np 2 giving the serial table bit for bit.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/exit_code.hpp"
#include "sim/run/sweep.hpp"
#include "tests/command_test_util.hpp"

namespace fs = std::filesystem;

namespace {

using magbeads::test::in_use;
using magbeads::test::kBin;
using magbeads::test::kSrc;
using magbeads::test::lock_pid;
using magbeads::test::scene;
using magbeads::test::slurp;
const std::string kMpiexec = MAGBEADS_MPIEXEC;

int sh(const std::string& cmd, std::string* log = nullptr) { return magbeads::test::run_command("sweep", cmd, log); }
fs::path fresh_dir(const std::string& name) { return magbeads::test::fresh_dir("sweep", name); }

// sweep.csv as rows of cells (no quoted commas in these tables' numbers).
using Table = std::vector<std::vector<std::string>>;
Table read_csv(const fs::path& p) {
  Table t;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cell;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted) {
        row.push_back(cell);
        cell.clear();
      } else
        cell += c;
    }
    row.push_back(cell);
    t.push_back(row);
  }
  return t;
}
std::size_t column(const Table& t, const std::string& name) {
  const auto it = std::find(t.at(0).begin(), t.at(0).end(), name);
  EXPECT_NE(it, t.at(0).end()) << "no column " << name;
  return static_cast<std::size_t>(it - t.at(0).begin());
}

// The options of mpirun for K ranks on this machine (as root too, and beyond its cores).
std::string mpirun(int ranks) {
  // Under AddressSanitizer, Open MPI's own allocations at MPI_Finalize (some from plugins it
  // has unloaded, so no suppression can name them) would fail the ranks' leak check: the
  // ranks run without it; every other test keeps it.
  const bool asan = std::getenv("ASAN_OPTIONS") != nullptr;
  return std::string(asan ? "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" " : "") + kMpiexec +
         (asan ? " -x ASAN_OPTIONS" : "") + " --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " ";
}

// The table without its wall times, which are the only cells allowed to differ between runs.
Table without_wall(Table t) {
  const std::size_t w = column(t, "wall_s");
  for (auto& row : t) row.erase(row.begin() + static_cast<long>(w));
  return t;
}

}  // namespace

TEST(Sweep, OneRowPerVariantWithItsValuesAndObservables) {
  const fs::path d = fresh_dir("rows");
  std::string log;
  ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string(), &log), 0) << log;
  const Table t = read_csv(d / "sweep.csv");
  ASSERT_EQ(t.size(), 1u + 4u) << slurp(d / "sweep.csv");
  EXPECT_TRUE(fs::exists(d / "sweep.json"));
  EXPECT_FALSE(fs::exists(d / "sweep.csv.tmp"));
  const std::size_t ch = column(t, "cell.h"), cs = column(t, "run.seed"), cst = column(t, "status");
  // Cartesian product, first key slowest: (1.6, 1), (1.6, 2), (1.8, 1), (1.8, 2).
  const std::vector<std::pair<std::string, std::string>> want = {
      {"0.0016", "1"}, {"0.0016", "2"}, {"0.0018", "1"}, {"0.0018", "2"}};
  for (std::size_t i = 0; i < want.size(); ++i) {
    const auto& row = t[i + 1];
    EXPECT_EQ(row[ch], want[i].first);
    EXPECT_EQ(row[cs], want[i].second);
    EXPECT_EQ(row[cst], "ok");
    const fs::path v = d / row[0];
    EXPECT_EQ(row[0], "cell.h=" + std::string(i < 2 ? "1.6mm" : "1.8mm") + "_run.seed=" + want[i].second);
    ASSERT_TRUE(fs::exists(v / "summary.json")) << v;
    EXPECT_TRUE(fs::exists(v / "snapshots" / "final.xyz"));
    EXPECT_NE(slurp(v / "scene.resolved.yaml").find("h: " + want[i].first), std::string::npos)
        << "the swept value did not reach the run";
    for (const char* c :
         {"epsilon", "epsilon_err", "d_z_over_a", "d_z_std_over_a", "d_rho_over_a", "N_c", "N_c_std", "contacts"})
      EXPECT_FALSE(row[column(t, c)].empty()) << c << " of " << row[0];
    EXPECT_GE(std::stod(row[column(t, "N_c")]), 1.0);
  }
  // The stars-and-chains columns follow the older ones, in this order; without an analysis
  // section they are the final snapshot's, as `analyze` reports them.
  const std::vector<std::string> added = {"lid_fraction",      "stars",          "star_bead_fraction",
                                          "upright_fraction",  "g_peak1_over_a", "g_peak2_over_a",
                                          "g_peak2_over_drho", "g_peak_ratio",   "measures_samples"};
  ASSERT_GE(t[0].size(), added.size());
  EXPECT_EQ(t[0][column(t, "N_c_std") + 1], added.front());
  EXPECT_EQ(std::vector<std::string>(t[0].end() - static_cast<long>(added.size()), t[0].end()), added);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const auto& row = t[i];
    EXPECT_EQ(row[column(t, "measures_samples")], "0") << row[0];
    const double lid = std::stod(row[column(t, "lid_fraction")]);
    EXPECT_GT(lid, 0.0) << row[0];
    EXPECT_LT(lid, 1.0) << row[0];
    std::string json;
    ASSERT_EQ(sh(kBin + " analyze " + (d / row[0] / "snapshots" / "final.xyz").string(), &json), 0) << json;
    const std::size_t k = json.find("\"lid_fraction\": ");
    ASSERT_NE(k, std::string::npos) << json;
    EXPECT_NEAR(std::stod(json.substr(k + 16)), lid, 1e-9) << row[0];
  }
  // A taller gap lets first neighbours stack higher: d_z grows with h at each seed.
  const std::size_t dz = column(t, "d_z_over_a");
  EXPECT_GT(std::stod(t[3][dz]), std::stod(t[1][dz]));
  EXPECT_GT(std::stod(t[4][dz]), std::stod(t[2][dz]));
  // A variant is the plain run of its resolved scene, bit for bit.
  const fs::path again = fresh_dir("rows_again");
  const fs::path v = d / t[2][0];
  ASSERT_EQ(sh(kBin + " run " + (v / "scene.resolved.yaml").string() + " -o " + again.string()), 0);
  EXPECT_EQ(slurp(v / "snapshots" / "final.xyz"), slurp(again / "snapshots" / "final.xyz"));
  // The folder now holds a sweep: a second one is refused without --force.
  EXPECT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string(), &log), 2);
  EXPECT_NE(log.find("--force"), std::string::npos) << log;
}

// With an analysis section the stars-and-chains columns are the window means of summary.json.
TEST(Sweep, StarsAndChainsColumnsAreTheWindowMeansWhenTheRunsHaveThem) {
  const fs::path d = fresh_dir("window");
  std::string log;
  ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string() +
                   " --set analysis.structure=true --set analysis.g_rho=true --set analysis.interval=10ms",
               &log),
            0)
      << log;
  const Table t = read_csv(d / "sweep.csv");
  ASSERT_EQ(t.size(), 1u + 4u);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const auto& row = t[i];
    const auto j = nlohmann::json::parse(slurp(d / row[0] / "summary.json"));
    const auto& st = j.at("analysis").at("structure");
    const auto& g = j.at("analysis").at("g_rho");
    EXPECT_EQ(std::stod(row[column(t, "measures_samples")]), st.at("samples").get<double>()) << row[0];
    EXPECT_GE(std::stod(row[column(t, "measures_samples")]), 2.0) << row[0];
    EXPECT_DOUBLE_EQ(std::stod(row[column(t, "lid_fraction")]), st.at("lid_fraction").get<double>()) << row[0];
    EXPECT_DOUBLE_EQ(std::stod(row[column(t, "upright_fraction")]), st.at("upright_fraction").get<double>());
    EXPECT_DOUBLE_EQ(std::stod(row[column(t, "stars")]), st.at("stars").get<double>());
    ASSERT_TRUE(g.at("g_peak1_over_a").is_number()) << g.dump();
    EXPECT_DOUBLE_EQ(std::stod(row[column(t, "g_peak1_over_a")]), g.at("g_peak1_over_a").get<double>());
  }
}

// The table's exit_code column records, for each outcome, the exit code `magbeads run` gives it:
// both read kOutcomes, whose codes are distinct and read back to their outcomes; the command's
// named codes are the documented ones.
TEST(Sweep, TheTableRecordsTheCommandsExitCodes) {
  std::set<int> codes;
  for (const magbeads::sim::OutcomeCode& c : magbeads::sim::kOutcomes) {
    EXPECT_EQ(magbeads::sim::recorded_exit_code(c.outcome), c.exit_code) << c.meaning;
    EXPECT_EQ(magbeads::sim::outcome_of_exit_code(c.exit_code), c.outcome) << c.meaning;
    EXPECT_TRUE(codes.insert(c.exit_code).second) << "exit code " << c.exit_code << " given twice";
  }
  EXPECT_EQ(magbeads::sim::recorded_exit_code(std::nullopt), -1) << "not run";
  EXPECT_EQ(magbeads::sim::outcome_of_exit_code(-1), std::nullopt);
  EXPECT_EQ(magbeads::app::exit_ok, 0);
  EXPECT_EQ(magbeads::app::exit_internal, 1);
  EXPECT_EQ(magbeads::app::exit_bad_input, 2);
  EXPECT_EQ(magbeads::app::exit_numerical, 3);
  EXPECT_EQ(magbeads::app::exit_interrupted, 4);
  EXPECT_EQ(magbeads::app::exit_io, 5);
}

TEST(Sweep, AFailingVariantIsReportedAndTheOthersComplete) {
  const fs::path d = fresh_dir("fail");
  std::string log;
  // A bound of 1e-4 a on the overlap is crossed by the first magnetised contacts: exit 3.
  const int rc = sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string() +
                        " --set 'sweep={output.max_overlap: [0.1, 0.0001], run.seed: [1, 2]}' --set cell.h=1.8mm",
                    &log);
  EXPECT_EQ(rc, 3) << log;
  const Table t = read_csv(d / "sweep.csv");
  ASSERT_EQ(t.size(), 1u + 4u) << log;
  const std::size_t st = column(t, "status"), ec = column(t, "exit_code"), er = column(t, "error");
  for (std::size_t i = 1; i <= 4; ++i) {
    const bool bad = i > 2;
    EXPECT_EQ(t[i][st], bad ? "failed" : "ok") << t[i][0];
    EXPECT_EQ(t[i][ec], bad ? "3" : "0") << t[i][0];
    if (bad) {
      EXPECT_NE(t[i][er].find("max_overlap"), std::string::npos) << t[i][er];
      EXPECT_TRUE(t[i][column(t, "d_z_over_a")].empty()) << "a failed state's observables would mislead";
      EXPECT_TRUE(fs::exists(d / t[i][0] / "snapshots" / "failed.xyz"));
    } else {
      EXPECT_FALSE(t[i][column(t, "epsilon")].empty());
    }
  }
}

TEST(Sweep, BadValuesAreRefusedAtTheirLineAndNothingIsWritten) {
  const fs::path d = fresh_dir("bad");
  std::string log;
  EXPECT_EQ(sh(kBin + " sweep " + scene("bad_sweep.yaml") + " -o " + d.string(), &log), 2);
  EXPECT_FALSE(fs::exists(d)) << "a refused sweep must not create its folder";
  // The unknown swept key and every bad value of the other swept keys, each at its own line and
  // column, in one pass.
  EXPECT_NE(log.find("bad_sweep.yaml:8:3: sweep.contact.k_nn: unknown key; did you mean `contact.k_n`?"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("bad_sweep.yaml:6:20: cell.h: the gap"), std::string::npos) << log;
  EXPECT_NE(log.find("bad_sweep.yaml:6:28: cell.h: \"3 kg\" has dimension mass"), std::string::npos) << log;
  // Values given with --set sweep.KEY=[...] are checked the same way.
  EXPECT_EQ(
      sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string() + " --set 'sweep.cell.h=[1.8 mm, 0.5 mm]'",
         &log),
      2);
  EXPECT_NE(log.find("--set: cell.h: the gap"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d));
  // A plain run of a sweep scene points to `magbeads sweep`.
  EXPECT_EQ(sh(kBin + " run " + scene("tiny_sweep.yaml") + " -o " + d.string(), &log), 2);
  EXPECT_NE(log.find("magbeads sweep"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(d));
}

// A sweep killed with -9 as the first variant's first checkpoint appears resumes that variant
// and runs the second; one killed as the second variant's first checkpoint appears keeps the
// finished first variant as it was and resumes the second.  Both end with the table and the
// final states of an uninterrupted sweep.
TEST(Sweep, ResumeContinuesUnfinishedVariantsAndKeepsFinishedOnes) {
  const std::string opts =
      " --set run.duration=1s --set output.checkpoint_interval=1ms --set 'sweep={run.seed: [1, 2]}'"
      " --set cell.h=1.8mm";
  const fs::path ref = fresh_dir("resume_ref");
  ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + ref.string() + opts), 0);
  for (const char* killed : {"run.seed=1", "run.seed=2"}) {  // the variant whose first checkpoint ends the sweep
    const fs::path d = fresh_dir(std::string("resume_") + killed);
    ASSERT_EQ(sh(magbeads::test::signal_when("KILL", d / killed / "checkpoint.bin") + kBin + " sweep " +
                 scene("tiny_sweep.yaml") + " -o " + d.string() + opts),
              magbeads::test::killed_by_sigkill)
        << "killed at the first checkpoint of " << killed;
    const fs::path first = d / "run.seed=1", second = d / "run.seed=2";
    ASSERT_TRUE(fs::exists(d / killed / "checkpoint.bin"));
    const bool keep_first = std::string(killed) == "run.seed=2";
    if (keep_first) {
      ASSERT_TRUE(fs::exists(first / "summary.json")) << "the first variant had finished";
      ASSERT_FALSE(fs::exists(first / "checkpoint.bin"));
    } else {
      ASSERT_FALSE(fs::exists(second)) << "the second variant had not started";
    }
    const std::string first_summary = slurp(first / "summary.json");
    std::string log;
    ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string() + opts + " --resume", &log), 0)
        << log;
    EXPECT_NE(slurp(d / "logs" / (std::string(killed) + ".log")).find("from step"), std::string::npos)
        << "the killed variant was not resumed";
    EXPECT_EQ(without_wall(read_csv(ref / "sweep.csv")), without_wall(read_csv(d / "sweep.csv")))
        << "killed at the first checkpoint of " << killed;
    for (const char* v : {"run.seed=1", "run.seed=2"})
      EXPECT_EQ(slurp(ref / v / "snapshots" / "final.xyz"), slurp(d / v / "snapshots" / "final.xyz")) << v;
    if (keep_first) {
      EXPECT_EQ(first_summary, slurp(first / "summary.json")) << "a finished variant was run again";
    }
  }
}

// A sweep of a scene with analysis: resumes too, every variant's analysis files bit for bit,
// killed at the first checkpoint of either variant.
TEST(Sweep, ResumeContinuesVariantsWithAnalysis) {
  const std::string opts =
      " --set run.duration=0.6s --set output.checkpoint_interval=1ms --set 'sweep={run.seed: [1, 2]}'"
      " --set cell.h=1.8mm --set analysis.window=0.3s --set analysis.interval=20ms"
      " --set analysis.structure=true --set analysis.velocity_pdf=true --set analysis.g_rho=true"
      " --set analysis.theta=true";
  const fs::path ref = fresh_dir("analysis_ref");
  ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + ref.string() + opts), 0);
  for (const char* killed : {"run.seed=1", "run.seed=2"}) {
    const fs::path d = fresh_dir(std::string("analysis_") + killed);
    ASSERT_EQ(sh(magbeads::test::signal_when("KILL", d / killed / "checkpoint.bin") + kBin + " sweep " +
                 scene("tiny_sweep.yaml") + " -o " + d.string() + opts),
              magbeads::test::killed_by_sigkill)
        << "killed at the first checkpoint of " << killed;
    std::string log;
    ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + d.string() + opts + " --resume", &log), 0)
        << log;
    EXPECT_NE(slurp(d / "logs" / (std::string(killed) + ".log")).find("from step"), std::string::npos)
        << "the killed variant was not resumed";
    EXPECT_EQ(without_wall(read_csv(ref / "sweep.csv")), without_wall(read_csv(d / "sweep.csv")))
        << "killed at the first checkpoint of " << killed;
    for (const char* v : {"run.seed=1", "run.seed=2"})
      for (const char* f :
           {"structure.csv", "velocity_pdf.csv", "g_rho.csv", "theta.csv", "wedges.csv", "observables.csv"}) {
        ASSERT_TRUE(fs::exists(ref / v / f)) << v << "/" << f;
        EXPECT_EQ(slurp(ref / v / f), slurp(d / v / f)) << v << "/" << f << ", killed in " << killed;
      }
  }
}

TEST(Sweep, MpirunTwoRanksGivesTheSerialTable) {
  if (kMpiexec.empty() || !fs::exists(kMpiexec)) GTEST_SKIP() << "built without MPI, or no mpirun";
  const fs::path serial = fresh_dir("serial"), mpi = fresh_dir("mpi");
  std::string log;
  ASSERT_EQ(sh(kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + serial.string(), &log), 0) << log;
  ASSERT_EQ(sh(mpirun(2) + kBin + " sweep " + scene("tiny_sweep.yaml") + " -o " + mpi.string(), &log), 0) << log;
  EXPECT_NE(log.find("on 2 MPI ranks"), std::string::npos) << log;
  EXPECT_NE(log.find("[rank 1]"), std::string::npos) << "rank 1 ran no variant: " << log;
  const Table a = read_csv(serial / "sweep.csv"), b = read_csv(mpi / "sweep.csv");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(without_wall(a), without_wall(b));
  for (std::size_t i = 1; i < a.size(); ++i)
    EXPECT_EQ(slurp(serial / a[i][0] / "snapshots" / "final.xyz"), slurp(mpi / a[i][0] / "snapshots" / "final.xyz"));
}

// Two processes on one sweep.  A sweep is stopped (SIGSTOP: alive, holding its locks, writing
// nothing) at its first variant's first checkpoint; a second sweep (with --resume, with
// --force) of its folder is refused at once with exit 2, naming the folder and the live
// sweep's pid, and so is a `run --resume` of the variant it is running; nothing is touched,
// and the live sweep ends with the table of a sweep that ran alone.
TEST(Sweep, ASecondSweepOrRunOnALiveSweepsFoldersExitsTwo) {
  const std::string opts =
      " --set 'sweep={run.seed: [1, 2]}' --set cell.h=1.8mm --set run.duration=0.1s"
      " --set output.checkpoint_interval=1ms";
  const std::string sweep = kBin + " sweep " + scene("tiny_sweep.yaml") + " -o ";
  const fs::path ref = fresh_dir("lock_ref"), d = fresh_dir("lock_live");
  ASSERT_EQ(sh(sweep + ref.string() + opts), 0);
  magbeads::test::Background live("sweep", sweep + d.string() + opts);
  const fs::path variant = d / "run.seed=1";
  ASSERT_TRUE(magbeads::test::wait_for_file(variant / "checkpoint.bin"));
  live.signal(SIGSTOP);
  const std::string pid = lock_pid(d);
  ASSERT_FALSE(pid.empty());
  EXPECT_EQ(lock_pid(variant), pid) << "the sweep holds the variant it runs";
  const std::string before = slurp(variant / "checkpoint.bin") + slurp(d / "logs" / "run.seed=1.log");
  std::string log;
  for (const std::string extra : {" --resume", " --force"}) {
    EXPECT_EQ(sh(sweep + d.string() + opts + extra, &log), 2) << extra << ": " << log;
    EXPECT_NE(log.find(in_use(d, pid)), std::string::npos) << extra << ": " << log;
  }
  // The variant's scene is its resolved scene (a plain scene: the sweep's values filled in).
  EXPECT_EQ(
      sh(kBin + " run " + (variant / "scene.resolved.yaml").string() + " -o " + variant.string() + " --resume", &log),
      2)
      << log;
  EXPECT_NE(log.find(in_use(variant, pid)), std::string::npos) << log;
  EXPECT_EQ(before, slurp(variant / "checkpoint.bin") + slurp(d / "logs" / "run.seed=1.log"))
      << "a refused process touched the sweep";
  live.signal(SIGCONT);
  ASSERT_EQ(live.wait(&log), 0) << log;
  EXPECT_EQ(without_wall(read_csv(ref / "sweep.csv")), without_wall(read_csv(d / "sweep.csv")));
  for (const char* v : {"run.seed=1", "run.seed=2"})
    EXPECT_EQ(slurp(ref / v / "snapshots" / "final.xyz"), slurp(d / v / "snapshots" / "final.xyz")) << v;
}

// Two mpirun jobs given one folder: while the first job's rank 0 holds the sweep's folder
// (stopped with SIGSTOP as soon as it has made it), the second job is refused with exit 2 on
// every rank, naming that rank's pid.  The first job runs each variant on one rank only (each
// variant folder's lock file names the rank that ran it: rank v mod 2) and ends with the
// serial table.
TEST(Sweep, TwoMpirunJobsOnOneFolderRunEachVariantOnce) {
  if (kMpiexec.empty() || !fs::exists(kMpiexec)) GTEST_SKIP() << "built without MPI, or no mpirun: not tested";
  const fs::path serial = fresh_dir("serial2"), d = fresh_dir("mpi_two_jobs");
  const std::string sweep = kBin + " sweep " + scene("tiny_sweep.yaml") + " -o ";
  // Variants of 0.3 s (30,000 steps): rank 0 is still at its first when it is stopped below,
  // however slowly the poll finds its lock.
  const std::string opts = " --set run.duration=0.3s";
  std::string log;
  ASSERT_EQ(sh(sweep + serial.string() + opts, &log), 0) << log;
  magbeads::test::Background first("sweep", mpirun(2) + sweep + d.string() + opts);
  ASSERT_TRUE(magbeads::test::wait_for_file(d / "logs")) << "the first job made no folder";
  std::string rank0;
  for (int k = 0; k < 2000 && rank0.empty(); ++k, ::usleep(5000)) rank0 = lock_pid(d);
  ASSERT_FALSE(rank0.empty());
  ASSERT_EQ(::kill(std::stoi(rank0), SIGSTOP), 0) << "rank 0 (pid " << rank0 << ") is gone";
  EXPECT_EQ(sh(mpirun(2) + sweep + d.string() + opts + " --resume", &log), 2) << log;
  EXPECT_NE(log.find(in_use(d, rank0)), std::string::npos) << log;
  ::kill(std::stoi(rank0), SIGCONT);
  ASSERT_EQ(first.wait(&log), 0) << log;
  EXPECT_NE(log.find("on 2 MPI ranks"), std::string::npos) << log;
  const Table a = read_csv(serial / "sweep.csv"), b = read_csv(d / "sweep.csv");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(without_wall(a), without_wall(b));
  std::vector<std::string> ran_by;
  for (std::size_t i = 1; i < a.size(); ++i) ran_by.push_back(lock_pid(d / a[i][0]));
  EXPECT_EQ(ran_by[0], rank0) << "variant 0 belongs to rank 0";
  EXPECT_EQ(ran_by[2], rank0);
  EXPECT_NE(ran_by[1], rank0) << "variant 1 belongs to rank 1";
  EXPECT_FALSE(ran_by[1].empty());
  EXPECT_EQ(ran_by[3], ran_by[1]);
}

// A variant's folder removed under a live sweep: that variant is recorded failed, with exit
// code 5 and the reason, the other runs to its end, the sweep exits 5, and --resume runs the
// removed variant again: the table is then that of a sweep that ran alone.
TEST(Sweep, AVariantFolderRemovedMidRunIsRecordedFailedAndResumeRunsItAgain) {
  const std::string opts =
      " --set 'sweep={run.seed: [1, 2]}' --set cell.h=1.8mm --set run.duration=0.1s"
      " --set output.checkpoint_interval=1ms";
  const std::string sweep = kBin + " sweep " + scene("tiny_sweep.yaml") + " -o ";
  const fs::path ref = fresh_dir("removed_ref"), d = fresh_dir("removed");
  ASSERT_EQ(sh(sweep + ref.string() + opts), 0);
  std::string log;
  {
    magbeads::test::Background live("sweep", sweep + d.string() + opts);
    ASSERT_TRUE(magbeads::test::wait_for_file(d / "run.seed=1" / "checkpoint.bin"));
    live.signal(SIGSTOP);
    fs::remove_all(d / "run.seed=1");
    live.signal(SIGCONT);
    ASSERT_EQ(live.wait(&log), 5) << log;
  }
  const Table t = read_csv(d / "sweep.csv");
  ASSERT_EQ(t.size(), 3u) << log;
  EXPECT_EQ(t[1][column(t, "status")], "failed");
  EXPECT_EQ(t[1][column(t, "exit_code")], "5");
  EXPECT_NE(t[1][column(t, "error")].find("No such file or directory (ENOENT)"), std::string::npos)
      << t[1][column(t, "error")];
  EXPECT_NE(t[1][column(t, "error")].find("is gone"), std::string::npos) << t[1][column(t, "error")];
  EXPECT_EQ(t[2][column(t, "status")], "ok");
  EXPECT_NE(log.find("--resume runs them again"), std::string::npos) << log;
  ASSERT_EQ(sh(sweep + d.string() + opts + " --resume", &log), 0) << log;
  EXPECT_EQ(without_wall(read_csv(ref / "sweep.csv")), without_wall(read_csv(d / "sweep.csv")));
  for (const char* v : {"run.seed=1", "run.seed=2"})
    EXPECT_EQ(slurp(ref / v / "snapshots" / "final.xyz"), slurp(d / v / "snapshots" / "final.xyz")) << v;
}
