// The output folder's lock: one process at a time, the holder named to the one refused, and
// no stale lock after kill -9 (the kernel drops it with the process).
#include "sim/run/folder_lock.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>

#include "sim/io/file_io.hpp"
#include "tests/command_test_util.hpp"

namespace magbeads::sim {
namespace {

namespace fs = std::filesystem;

// A child process that takes dir's lock, says so by writing `ready`, and waits to be killed.
pid_t hold_in_child(const fs::path& dir, const fs::path& ready) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      lock_folder(dir.string());
      write_file_atomic(ready.string(), "locked\n");
    } catch (...) {
      ::_exit(3);
    }
    for (;;) ::pause();
  }
  return pid;
}

TEST(FolderLock, ASecondProcessIsRefusedWithTheHoldersPidAndHostAndAKilledHolderLeavesNoStaleLock) {
  const test::TempDir dir("lock", "two");
  const fs::path ready = dir.path().parent_path() / (dir.path().filename().string() + ".ready");
  const pid_t child = hold_in_child(dir.path(), ready);
  ASSERT_GT(child, 0);
  // The child goes however this test ends.
  struct Reaper {
    pid_t pid;
    ~Reaper() {
      if (pid > 0 && ::kill(pid, SIGKILL) == 0) ::waitpid(pid, nullptr, 0);
    }
  } reaper{child};
  ASSERT_TRUE(test::wait_for_file(ready, 30)) << "the child did not take the lock";
  char host[256] = "";
  ::gethostname(host, sizeof host);
  const std::string text = test::slurp(dir.path() / lock_file_name);
  EXPECT_NE(text.find("pid " + std::to_string(child) + "\n"), std::string::npos) << text;
  EXPECT_NE(text.find(std::string("host ") + host + "\n"), std::string::npos) << text;
  EXPECT_NE(text.find("since "), std::string::npos) << text;
  try {
    lock_folder(dir.path().string());
    ADD_FAILURE() << "two processes hold one folder";
  } catch (const FolderBusy& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(dir.path().string() + " is in use by another magbeads process: pid " + std::to_string(child) +
                             " on host " + host + ", holding it since ",
                         0),
              0u)
        << what;
  }
  // kill -9: the kernel drops the lock with the process; the file stays and means nothing.
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  reaper.pid = -1;
  EXPECT_TRUE(has_lock_file(dir.path().string()));
  EXPECT_NO_THROW(lock_folder(dir.path().string()));
  EXPECT_NE(test::slurp(dir.path() / lock_file_name).find("pid " + std::to_string(::getpid()) + "\n"),
            std::string::npos);
  EXPECT_NO_THROW(lock_folder(dir.path().string())) << "a process holds its own folder again at no cost";
  fs::remove(ready);
}

TEST(FolderLock, AFolderThatCannotHoldTheLockFileIsAnIoError) {
  const test::TempDir dir("lock", "file");
  const fs::path not_a_folder = dir.path() / "out";
  write_file_atomic(not_a_folder.string(), "a file\n");
  try {
    lock_folder(not_a_folder.string());
    FAIL() << "a file was locked as a folder";
  } catch (const IoError& e) {
    EXPECT_EQ(e.err, ENOTDIR) << e.what();
    EXPECT_NE(std::string(e.what()).find(lock_file_name), std::string::npos) << e.what();
  }
  try {
    lock_folder((dir.path() / "absent").string());
    FAIL() << "a folder that does not exist was locked";
  } catch (const IoError& e) {
    EXPECT_EQ(e.err, ENOENT) << e.what();
  }
}

}  // namespace
}  // namespace magbeads::sim
