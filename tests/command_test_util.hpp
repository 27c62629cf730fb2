// Helpers of the tests that run the `magbeads` binary end to end (cli_test, sweep_test):
// run a command line and capture its output, read a file, make a fresh folder, name a test
// scene, signal a run relative to its first checkpoint.  Log files and folders carry the
// process id and a prefix per suite: ctest -j runs these tests side by side.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

/// A folder that does not exist yet: temp/magbeads_<prefix>_<name>_<pid>.
inline fs::path fresh_dir(const std::string& prefix, const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("magbeads_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// A scene of tests/data/scenes.
inline std::string scene(const std::string& name) { return kSrc + "/tests/data/scenes/" + name; }

/// Prefix of a command line that sends `sig` `delay` seconds after `file` appears
/// (tests/data/signal_after.sh): kills relative to the first checkpoint, not to the start,
/// so slow machines test the same thing.
inline std::string signal_after(const std::string& sig, const std::string& delay, const fs::path& file) {
  return "bash " + kSrc + "/tests/data/signal_after.sh " + sig + " " + delay + " " + file.string() + " ";
}

}  // namespace magbeads::test
