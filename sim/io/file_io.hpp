// Files as a run writes and reads them, with errors that say what happened.
//
// Every output of a run goes through these: write_file_atomic() for whole files (a
// temporary name, fsync, rename, so no reader ever sees half a file), AppendFile for the
// file that grows as the run goes (observables.csv.part), read_file() for what a run reads
// back (checkpoints, snapshots).  A failed open, write, fsync, close or rename throws IoError,
// naming the operation, the file and the cause (strerror(errno) and the errno's name); the
// writer's temporary file is removed first, so a failure leaves the earlier file as it was.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace magbeads::sim {

/// A file operation that the environment refused: a full disk (ENOSPC, EDQUOT), a file-size
/// limit (EFBIG), a read-only or vanished folder (EROFS, EACCES, ENOENT), a failing disk (EIO).
/// what() is "cannot <op> <path>: <strerror> (<errno name>)".
struct IoError : std::runtime_error {
  /// op: what was done ("create", "write", "fsync", "rename ... to", "open", "read"); path: the
  /// file; err: the errno; to: the target of a rename ("" for others).
  IoError(const std::string& op, const std::string& path, int err, const std::string& to = "");
  std::string op;    ///< the operation
  std::string path;  ///< the file it was done on
  int err = 0;       ///< errno
  /// strerror(err) and the errno's name, "File too large (EFBIG)".
  std::string reason() const;
  /// What has to change before the run can go on, for "resume ... once <remedy>": "there is
  /// room on the disk" (ENOSPC, EDQUOT), "the file-size limit (ulimit -f) allows it" (EFBIG), ...
  std::string remedy() const;
};

/// strerror(err) followed by the errno's name in parentheses, "No space left on device (ENOSPC)".
std::string errno_text(int err);

/// Writes text to path atomically: path.tmp, fsync, rename, then fsync of the folder (best
/// effort).  Throws IoError; path.tmp is removed before, and an earlier path stays untouched.
void write_file_atomic(const std::string& path, const std::string& text);

/// The whole file.  Throws IoError ("open" or "read", e.g. EISDIR for a folder).
std::string read_file(const std::string& path);

/// A file written at its end through a buffer of a few KiB, every error an IoError.
class AppendFile {
 public:
  AppendFile() = default;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();  ///< closes the file without flushing what is buffered

  /// Opens path for appending (created when absent; emptied first when truncate).
  void open(const std::string& path, bool truncate);
  /// Appends text (written once the buffer fills, or at flush()).
  void append(std::string_view text);
  /// Writes what is buffered.
  void flush();
  /// Flushes and closes; a closed file ignores further calls.
  void close();
  /// Drops what is buffered and closes, reporting nothing (after an error elsewhere).
  void abandon();
  bool is_open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
  std::string path_;
  std::string buffer_;
};

}  // namespace magbeads::sim
