// Helpers of the tests that run the `magbeads` binary end to end (cli_test, sweep_test):
// run a command line and capture its output, read a file, make a fresh folder (removed when
// the test process ends), name a test scene, signal a run when a file it writes appears, run
// a command in the background.  Log files and folders carry the process id and a prefix per
// suite: ctest -j runs these tests side by side.
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace magbeads::test {

namespace fs = std::filesystem;

inline const std::string kBin = MAGBEADS_BINARY;
inline const std::string kSrc = MAGBEADS_SOURCE_DIR;

/// Runs the command line with stdout and stderr into `log` (temporary file named after
/// prefix); returns the exit code, -1 when it did not exit normally.
inline int run_command(const std::string& prefix, const std::string& cmd, std::string* log = nullptr) {
  const std::string out =
      (fs::temp_directory_path() / ("magbeads_" + prefix + "_out_" + std::to_string(::getpid()) + ".txt")).string();
  const int rc = std::system((cmd + " > " + out + " 2>&1").c_str());
  if (log) {
    std::ifstream f(out);
    std::stringstream ss;
    ss << f.rdbuf();
    *log = ss.str();
  }
  std::error_code ec;
  fs::remove(out, ec);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// The whole file (empty when it cannot be read).
inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The folders fresh_dir() named, removed when the test process ends (kept when the
/// environment sets MAGBEADS_KEEP_TEST_DIRS, to look at them after a failure).
struct FolderCleanup {
  std::vector<fs::path> dirs;
  ~FolderCleanup() {
    if (std::getenv("MAGBEADS_KEEP_TEST_DIRS")) return;
    std::error_code ec;
    for (const fs::path& d : dirs) {
      fs::permissions(d, fs::perms::owner_all, fs::perm_options::add, ec);  // a test made it read-only
      fs::remove_all(d, ec);
    }
  }
};
inline FolderCleanup& folder_cleanup() {
  static FolderCleanup c;
  return c;
}

/// A folder that does not exist yet: temp/magbeads_<prefix>_<name>_<pid>, removed again when
/// the test process ends.
inline fs::path fresh_dir(const std::string& prefix, const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("magbeads_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  folder_cleanup().dirs.push_back(d);
  return d;
}

/// A fresh folder that exists, removed when it goes out of scope.
class TempDir {
 public:
  TempDir(const std::string& prefix, const std::string& name) : path_(fresh_dir(prefix, name)) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A scene of tests/data/scenes.
inline std::string scene(const std::string& name) { return kSrc + "/tests/data/scenes/" + name; }

/// The pid a folder's lock file names ("" when none).
inline std::string lock_pid(const fs::path& dir) {
  const std::string t = slurp(dir / ".magbeads.lock");
  const std::size_t k = t.find("pid ");
  return k == std::string::npos ? "" : t.substr(k + 4, t.find('\n', k) - k - 4);
}

/// What a process refused on a folder held by `pid` (on this machine) says.
inline std::string in_use(const fs::path& dir, const std::string& pid) {
  char host[256] = "";
  ::gethostname(host, sizeof host);
  return dir.string() + " is in use by another magbeads process: pid " + pid + " on host " + host +
         ", holding it since ";
}

/// A file-size limit (RLIMIT_FSIZE) of `bytes` for this process and the commands it starts while
/// it lives, with SIGXFSZ ignored, so that a write beyond it fails with EFBIG instead of killing
/// the writer: the fault of a full disk, without privileges.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGXFSZ, &ignore, &old_action_);
    rlimit r = old_;
    r.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::sigaction(SIGXFSZ, &old_action_, nullptr);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit old_{};
  struct sigaction old_action_ {};
};

/// Prefix of a command line that sends `sig` as soon as `file` appears (a checkpoint, a
/// snapshot: tests/data/signal_after.sh): kills keyed on what the run has written, not on a
/// delay, so slow and fast machines test the same thing.
inline std::string signal_when(const std::string& sig, const fs::path& file) {
  return "bash " + kSrc + "/tests/data/signal_after.sh " + sig + " 0 " + file.string() + " ";
}

/// The exit status run_command() reports for a process killed by SIGKILL (the shell's 128 + 9).
inline constexpr int killed_by_sigkill = 128 + SIGKILL;

/// Waits until `file` exists (true) or `seconds` pass (false).
inline bool wait_for_file(const fs::path& file, double seconds = 120.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!fs::exists(file)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// A command line run by /bin/sh in the background, its output into a file.
class Background {
 public:
  Background(const std::string& prefix, const std::string& cmd)
      : out_(fs::temp_directory_path() /
             ("magbeads_" + prefix + "_bg_" + std::to_string(::getpid()) + "_" + std::to_string(count()++) + ".txt")) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);  // its own process group: stop() and cont() reach the shell's children too
      const std::string line = "{ " + cmd + "; } > " + out_.string() + " 2>&1";
      ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Background() {
    if (pid_ > 0) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::error_code ec;
    fs::remove(out_, ec);
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  pid_t pid() const { return pid_; }
  /// Sends sig to the command (its process group).
  void signal(int sig) const { ::kill(-pid_, sig); }
  /// Waits for the command to end; returns its exit code (-1 when it did not exit normally)
  /// and its output in log.
  int wait(std::string* log = nullptr) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (log) *log = slurp(out_);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  static int& count() {
    static int n = 0;
    return n;
  }
  pid_t pid_ = -1;
  fs::path out_;
};

}  // namespace magbeads::test
