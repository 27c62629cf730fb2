// Design note: one process per output folder.
//
// A run, a resumed run and a sweep (its folder and each variant's) take the folder's lock
// before they read or write anything in it, and keep it until the process ends.  The lock
// is the operating system's advisory record lock (fcntl; on Linux an open-file-description
// lock, F_OFD_SETLK) on DIR/.magbeads.lock, so the kernel drops it with the process however
// it ends (kill -9, a crash, a node that reboots): a lock is never stale, and the file that
// stays behind means nothing once no process holds it.  On a network file system the lock
// needs that file system's lock service (NFSv4, or NFSv3 with its lock manager; Lustre
// mounted with -o flock), so that processes on two machines see each other's locks.  The
// holder writes its pid, host, start time and command line into the file, for the message
// of the process that is refused.  The lock file is never removed: removing it would let
// two processes lock two different files of the same name.
#pragma once

#include <stdexcept>
#include <string>

namespace magbeads::sim {

/// The name of the lock file in an output folder.
inline constexpr const char* lock_file_name = ".magbeads.lock";

/// Another process holds the folder's lock; what() names the folder and that process (pid,
/// host, when it took the lock, its command) and says what to do.
struct FolderBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Takes the lock of folder dir (which must exist) for the rest of this process; a folder
/// this process holds already is held once more at no cost.  Throws FolderBusy when another
/// process holds it, IoError (file_io.hpp) when the lock file cannot be made or written.
void lock_folder(const std::string& dir);

/// Whether dir holds a lock file (of a live process or not).
bool has_lock_file(const std::string& dir);

}  // namespace magbeads::sim
