// The only POSIX file code of the memory's persistence (paper II.D): open, read, append, fsync, truncate, rename.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "feeler/memory/journal_error.hpp"

namespace feeler::detail {

[[noreturn]] inline void throw_errno(const std::string& what, const std::string& path) {
  throw JournalError(what + " '" + path + "': " + std::strerror(errno));
}

/// An owned file descriptor.
class File {
 public:
  File() = default;
  File(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  File(File&& o) noexcept : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}
  File& operator=(File&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = std::exchange(o.fd_, -1);
      path_ = std::move(o.path_);
    }
    return *this;
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() { close(); }

  /// Opens an existing file for reading and appending.
  static File open_existing(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
    if (fd < 0) throw_errno("cannot open journal", path);
    return File(fd, path);
  }
  static File open_read(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw_errno("cannot open journal", path);
    return File(fd, path);
  }
  /// Creates (truncating) a file for writing.
  static File create(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) throw_errno("cannot create", path);
    return File(fd, path);
  }

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

  std::vector<unsigned char> read_all() const {
    std::vector<unsigned char> out;
    unsigned char buf[1 << 16];
    std::uint64_t at = 0;
    for (;;) {
      const ssize_t n = ::pread(fd_, buf, sizeof buf, static_cast<off_t>(at));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw_errno("cannot read", path_);
      if (n == 0) return out;
      out.insert(out.end(), buf, buf + n);
      at += static_cast<std::uint64_t>(n);
    }
  }

  /// Appends every byte or throws; returns only once the kernel has them (one write call when possible,
  /// so a killed process leaves either the whole frame or a detectable torn one).
  void write_all(const unsigned char* data, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, data, n);
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) throw_errno("cannot write", path_);
      data += w;
      n -= static_cast<std::size_t>(w);
    }
  }

  void sync() {
    if (::fdatasync(fd_) != 0) throw_errno("cannot fsync", path_);
  }

  void truncate(std::uint64_t size) {
    if (::ftruncate(fd_, static_cast<off_t>(size)) != 0) throw_errno("cannot truncate", path_);
  }

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
  std::string path_;
};

inline bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

inline void rename_file(const std::string& from, const std::string& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) throw_errno("cannot rename to '" + to + "'", from);
}

inline void remove_file(const std::string& path) { ::unlink(path.c_str()); }

/// Makes a rename durable: fsync of the directory holding `path`.
inline void sync_parent_dir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_errno("cannot open directory", dir);
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw_errno("cannot fsync directory", dir);
}

}  // namespace feeler::detail
