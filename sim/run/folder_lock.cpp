#include "sim/run/folder_lock.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "sim/io/file_io.hpp"

namespace magbeads::sim {

namespace fs = std::filesystem;

namespace {

// The folders this process holds, by device and inode (a folder removed and made again
// under the same name is another folder), with the lock file's descriptor, never closed:
// closing it would drop the lock.
struct Held {
  dev_t dev;
  ino_t ino;
  int fd;
};
std::mutex g_mutex;
std::vector<Held> g_held;

// The command line of this process (Linux: /proc/self/cmdline), at most 300 characters.
std::string command_line() {
  std::string cmd;
  try {
    cmd = read_file("/proc/self/cmdline");
  } catch (const IoError&) {
    return "";
  }
  for (char& c : cmd)
    if (c == '\0' || c == '\n') c = ' ';
  while (!cmd.empty() && cmd.back() == ' ') cmd.pop_back();
  if (cmd.size() > 300) cmd = cmd.substr(0, 297) + "...";
  return cmd;
}

// What the holder writes into the lock file: pid, host, when it took the lock, its command.
std::string holder_text() {
  char host[256] = "unknown";
  if (::gethostname(host, sizeof host) != 0) host[0] = '\0';
  host[sizeof host - 1] = '\0';
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char since[64];
  std::strftime(since, sizeof since, "%Y-%m-%d %H:%M:%S %z", &tm);
  std::ostringstream o;
  o << "pid " << ::getpid() << "\nhost " << host << "\nsince " << since << "\ncommand " << command_line() << "\n";
  return o.str();
}

// The value of `key` in a lock file's text ("" when absent).
std::string field(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + " ", 0) == 0) return line.substr(key.size() + 1);
  return "";
}

// The holder as the refused process describes it.  The holder writes its name just after it
// takes the lock: an empty file is read again for a moment.
std::string describe_holder(int fd) {
  std::string text;
  for (int tries = 0; tries < 50; ++tries) {
    char buf[1024];
    const ssize_t k = ::pread(fd, buf, sizeof buf - 1, 0);
    text.assign(buf, k > 0 ? static_cast<std::size_t>(k) : 0);
    if (!field(text, "pid").empty() && text.back() == '\n') break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const std::string pid = field(text, "pid");
  if (pid.empty()) return "a process that has not written its name into the lock file";
  std::string d = "pid " + pid + " on host " + field(text, "host") + ", holding it since " + field(text, "since");
  if (const std::string cmd = field(text, "command"); !cmd.empty()) d += " (" + cmd + ")";
  return d;
}

// Locks the whole of fd's file for writing, without waiting; false with errno set.
bool try_lock(int fd) {
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  fl.l_start = 0;
  fl.l_len = 0;  // to the end, however long the file grows
#ifdef F_OFD_SETLK
  // An open-file-description lock: not dropped when this process closes another descriptor
  // of the same file, and exclusive between threads too.
  return ::fcntl(fd, F_OFD_SETLK, &fl) == 0;
#else
  return ::fcntl(fd, F_SETLK, &fl) == 0;
#endif
}

}  // namespace

bool has_lock_file(const std::string& dir) {
  std::error_code ec;
  return fs::exists(fs::path(dir) / lock_file_name, ec);
}

void lock_folder(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) throw IoError("open the folder", dir, errno);
  const std::lock_guard<std::mutex> guard(g_mutex);
  for (const Held& h : g_held)
    if (h.dev == st.st_dev && h.ino == st.st_ino) return;
  const std::string path = (fs::path(dir) / lock_file_name).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("create", path, errno);
  if (!try_lock(fd)) {
    const int e = errno;
    if (e == EAGAIN || e == EACCES) {
      const std::string holder = describe_holder(fd);
      ::close(fd);
      throw FolderBusy(dir + " is in use by another magbeads process: " + holder +
                       "; nothing was touched. Wait for it to end (a process that died holds nothing), or "
                       "choose another folder");
    }
    ::close(fd);
    throw IoError("lock", path, e);
  }
  // This process's name, for the message of the next one.
  const std::string text = holder_text();
  std::size_t done = 0;
  bool ok = ::ftruncate(fd, 0) == 0;
  while (ok && done < text.size()) {
    const ssize_t k = ::pwrite(fd, text.data() + done, text.size() - done, static_cast<off_t>(done));
    if (k < 0 && errno == EINTR) continue;
    if (k == 0) errno = EIO;
    ok = k > 0;
    if (ok) done += static_cast<std::size_t>(k);
  }
  if (!ok || ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw IoError("write", path, e);
  }
  g_held.push_back({st.st_dev, st.st_ino, fd});
}

}  // namespace magbeads::sim
