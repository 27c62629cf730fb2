#include "sim/io/file_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace magbeads::sim {

namespace {

// Writes all of text to fd, again after EINTR and short writes; false with errno set on failure.
bool write_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t k = ::write(fd, text.data(), text.size());
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    text.remove_prefix(static_cast<std::size_t>(k));
  }
  return true;
}

}  // namespace

std::string errno_text(int err) {
  std::string s = std::strerror(err);
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 32))
  if (const char* name = ::strerrorname_np(err)) s += std::string(" (") + name + ")";
#endif
  return s;
}

IoError::IoError(const std::string& op_, const std::string& path_, int err_, const std::string& to)
    : std::runtime_error("cannot " + op_ + " " + path_ + (to.empty() ? "" : " to " + to) + ": " + errno_text(err_)),
      op(op_),
      path(path_),
      err(err_) {}

std::string IoError::reason() const { return errno_text(err); }

std::string IoError::remedy() const {
  switch (err) {
    case ENOSPC: return "there is room";
    case EDQUOT: return "the disk quota has room";
    case EFBIG: return "the file-size limit (ulimit -f) allows larger files";
    case EROFS: return "the file system is writable again";
    case EACCES:
    case EPERM: return "the folder is writable again";
    case EIO: return "the disk answers again";
    case ENOLCK:
    case ENOSYS:
    case EOPNOTSUPP: return "the file system offers locks (NFS with its lock service, Lustre mounted with -o flock)";
    default: return "the cause is fixed";
  }
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("create", tmp, errno);
  // On any failure the temporary file goes, so the earlier path (if any) is all that remains.
  auto fail = [&](const char* op, bool open) {
    const int e = errno;
    if (open) ::close(fd);
    ::unlink(tmp.c_str());
    throw IoError(op, tmp, e);
  };
  if (!write_all(fd, text)) fail("write", true);
  if (::fsync(fd) != 0) fail("fsync", true);
  if (::close(fd) != 0) fail("close", false);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw IoError("rename", tmp, e, path);
  }
  // Make the rename itself durable (best effort: some file systems refuse to fsync a folder).
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError("open", path, errno);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t k = ::read(fd, buf, sizeof buf);
    if (k < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw IoError("read", path, e);
    }
    if (k == 0) break;
    text.append(buf, static_cast<std::size_t>(k));
  }
  ::close(fd);
  return text;
}

AppendFile::~AppendFile() { abandon(); }

void AppendFile::open(const std::string& path, bool truncate) {
  abandon();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (truncate ? O_TRUNC : 0), 0644);
  if (fd < 0) throw IoError("open", path, errno);
  fd_ = fd;
  path_ = path;
}

void AppendFile::append(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= 8192) flush();
}

void AppendFile::flush() {
  if (fd_ < 0 || buffer_.empty()) return;
  if (!write_all(fd_, buffer_)) {
    const int e = errno;
    abandon();
    throw IoError("write", path_, e);
  }
  buffer_.clear();
}

void AppendFile::close() {
  if (fd_ < 0) return;
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw IoError("close", path_, errno);
}

void AppendFile::abandon() {
  buffer_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace magbeads::sim
