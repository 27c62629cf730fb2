// The writers and readers of a run's files under faults the environment makes: a file-size
// limit (RLIMIT_FSIZE with SIGXFSZ ignored: EFBIG, no privileges needed), a missing folder, a
// folder where a file was expected.  Each failure names the operation, the file and the cause,
// and leaves no temporary file and the earlier file untouched.
#include "sim/io/file_io.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <string>

#include "sim/io/checkpoint.hpp"
#include "sim/io/snapshot.hpp"
#include "tests/command_test_util.hpp"

namespace magbeads::sim {
namespace {

namespace fs = std::filesystem;

using test::FileSizeLimit;

TEST(FileIo, AtomicWriteBeyondTheFileSizeLimitSaysEfbigAndKeepsTheEarlierFile) {
  const test::TempDir dir("file_io", "efbig");
  const std::string path = (dir.path() / "checkpoint.bin").string();
  write_file_atomic(path, "the earlier checkpoint\n");
  try {
    const FileSizeLimit limit(4096);
    write_file_atomic(path, std::string(10000, 'x'));
    FAIL() << "a write beyond the limit succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.err, EFBIG);
    EXPECT_EQ(e.op, "write");
    EXPECT_EQ(e.path, path + ".tmp");
    const std::string what = e.what();
    EXPECT_EQ(what, "cannot write " + path + ".tmp: File too large (EFBIG)") << what;
    EXPECT_NE(e.remedy().find("ulimit -f"), std::string::npos) << e.remedy();
  }
  EXPECT_FALSE(fs::exists(path + ".tmp")) << "the temporary file stayed behind";
  EXPECT_EQ(read_file(path), "the earlier checkpoint\n") << "the earlier file was touched";
}

TEST(FileIo, AppendBeyondTheFileSizeLimitSaysEfbig) {
  const test::TempDir dir("file_io", "append");
  const std::string path = (dir.path() / "observables.csv.part").string();
  AppendFile f;
  f.open(path, true);
  f.append("header\n");
  f.flush();
  const FileSizeLimit limit(4096);
  try {
    for (int k = 0; k < 1000; ++k) f.append(std::string(99, 'r') + "\n");
    f.flush();
    FAIL() << "appending beyond the limit succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.err, EFBIG);
    EXPECT_EQ(std::string(e.what()), "cannot write " + path + ": File too large (EFBIG)");
  }
  EXPECT_FALSE(f.is_open());
}

TEST(FileIo, AMissingFolderAndAFileInPlaceOfAFolderAreNamed) {
  const test::TempDir dir("file_io", "missing");
  const fs::path gone = dir.path() / "gone" / "summary.json";
  try {
    write_file_atomic(gone.string(), "{}\n");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.err, ENOENT);
    EXPECT_EQ(std::string(e.what()), "cannot create " + gone.string() + ".tmp: No such file or directory (ENOENT)");
  }
  // A file where the folder should be.
  write_file_atomic((dir.path() / "snapshots").string(), "not a folder\n");
  try {
    write_file_atomic((dir.path() / "snapshots" / "final.xyz").string(), "1\n");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.err, ENOTDIR) << e.what();
  }
}

// What cannot be read says why, in the same words for a checkpoint and a snapshot.
TEST(FileIo, ACheckpointOrSnapshotThatCannotBeReadSaysWhy) {
  const test::TempDir dir("file_io", "read");
  const std::string missing = (dir.path() / "checkpoint.bin").string();
  State s;
  RunCursor c;
  try {
    read_checkpoint(missing, s, c);
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open the checkpoint: No such file or directory (ENOENT)");
  }
  try {
    read_checkpoint(dir.path().string(), s, c);  // a folder
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() + ": cannot read the checkpoint: Is a directory (EISDIR)");
  }
  try {
    read_xyz(dir.path().string());
    FAIL();
  } catch (const XyzError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() + ":0: cannot read the snapshot: Is a directory (EISDIR)");
  }
  try {
    read_xyz((dir.path() / "none.xyz").string());
    FAIL();
  } catch (const XyzError& e) {
    EXPECT_NE(std::string(e.what()).find(":0: cannot open the snapshot: No such file or directory (ENOENT)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace magbeads::sim
