// output.vtk through a killed and resumed run, and `magbeads vtk` on bad input.  What the
// files hold is judged by VTK's own reader (tests/run/vtk_series_test.py).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/command_test_util.hpp"

namespace fs = std::filesystem;

namespace {

using magbeads::test::kBin;
using magbeads::test::scene;
using magbeads::test::signal_when;
using magbeads::test::slurp;

int sh(const std::string& cmd, std::string* log = nullptr) { return magbeads::test::run_command("vtkcmd", cmd, log); }
fs::path fresh_dir(const std::string& name) { return magbeads::test::fresh_dir("vtkcmd", name); }

// A run long enough to be killed mid-way, checkpointing every 100 steps, snapshots every 0.25 s.
const std::string kLong =
    " --set output.vtk=true --set run.duration=1s --set output.checkpoint_interval=1ms "
    "--set output.snapshot_interval=0.25s";

TEST(VtkCommand, KilledRunResumesTheSeriesBitForBit) {
  const fs::path ref = fresh_dir("ref");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + ref.string() + kLong), 0);
  int resumed = 0;
  for (const char* when : {"first checkpoint"}) {
    const fs::path d = fresh_dir("kill");
    std::string log;
    if (sh(signal_when("KILL", d / "checkpoint.bin") + kBin + " run " + scene("tiny.yaml") + " -o " + d.string() +
               kLong,
           &log) == 0)
      continue;  // this machine finished first: nothing to resume
    ++resumed;
    ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + d.string() + kLong + " --resume", &log), 0) << log;
    // The collections list every snapshot once, with its time, as the uninterrupted run's do.
    for (const char* f : {"beads.pvd", "contacts.pvd", "cell.vtp", "beads_000001.vtp", "contacts_000004.vtp",
                          "beads_final.vtp", "contacts_final.vtp"})
      EXPECT_EQ(slurp(ref / "vtk" / f), slurp(d / "vtk" / f)) << f << ", killed at the " << when;
  }
  EXPECT_GT(resumed, 0) << "every run finished before its kill: nothing was tested";
  const std::string pvd = slurp(ref / "vtk" / "beads.pvd");
  for (const char* f : {"beads_000000.vtp", "beads_000004.vtp"}) EXPECT_NE(pvd.find(f), std::string::npos) << pvd;
  EXPECT_EQ(pvd.find("beads_final.vtp"), std::string::npos) << "the final state at 1 s is snap_000004's";
}

TEST(VtkCommand, BadInputExitsTwoAndWritesNothing) {
  const fs::path run = fresh_dir("run");
  ASSERT_EQ(sh(kBin + " run " + scene("tiny.yaml") + " -o " + run.string()), 0);
  std::string log;
  EXPECT_EQ(sh(kBin + " vtk", &log), 2);
  EXPECT_NE(log.find("no run folder"), std::string::npos) << log;
  EXPECT_EQ(sh(kBin + " vtk " + (run / "nothing").string(), &log), 2);
  EXPECT_NE(log.find("holds no snapshots"), std::string::npos) << log;
  EXPECT_EQ(sh(kBin + " vtk " + run.string() + " --contact-tol 0.1", &log), 2);
  EXPECT_NE(log.find("unknown option --contact-tol"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(run / "vtk"));

  // A damaged snapshot: refused, naming it and its line, before anything is written.
  const fs::path damaged = fresh_dir("damaged");
  fs::copy(run, damaged, fs::copy_options::recursive);
  std::ofstream(damaged / "snapshots" / "snap_000002.xyz") << "60\nLattice=\"1 0 0 0 1 0 0 0 1\"\nFe 1 2\n";
  const fs::path out = fresh_dir("out");
  EXPECT_EQ(sh(kBin + " vtk " + damaged.string() + " -o " + out.string(), &log), 2);
  EXPECT_NE(log.find("snap_000002.xyz:4: truncated"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));

  // Without its resolved scene the contact law is unknown: say so, and take --scene instead.
  fs::remove(damaged / "scene.resolved.yaml");
  fs::copy_file(run / "snapshots" / "snap_000001.xyz", damaged / "snapshots" / "snap_000002.xyz",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(sh(kBin + " vtk " + damaged.string() + " -o " + out.string(), &log), 2);
  EXPECT_NE(log.find("no scene.resolved.yaml"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(sh(kBin + " vtk " + damaged.string() + " -o " + out.string() + " --scene " + scene("tiny.yaml"), &log), 0)
      << log;
  EXPECT_TRUE(fs::exists(out / "beads.pvd"));
}

TEST(VtkCommand, HelpNamesTheCommand) {
  std::string log;
  EXPECT_EQ(sh(kBin + " vtk --help", &log), 0);
  EXPECT_NE(log.find("vtk RUN_DIR [-o OUT]"), std::string::npos) << log;
  EXPECT_EQ(sh(kBin + " --help", &log), 0);  // the command list: each command with its summary
  EXPECT_NE(log.find("vtk                         write an existing run's snapshots as a VTK time series"),
            std::string::npos)
      << log;
}

}  // namespace
