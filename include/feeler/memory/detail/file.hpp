// The memory's file handling (paper II.D persistence): open, read, append, sync, truncate, rename, lock, all
// through a FileSystem policy so tests can fail any call.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "feeler/memory/file_system.hpp"
#include "feeler/memory/journal_error.hpp"

namespace feeler::detail {

[[noreturn]] inline void throw_errno(const std::string& what, const std::string& path, int err = errno) {
  throw JournalError(what + " '" + path + "': " + std::strerror(err));
}

/// An owned file descriptor.
template <FileSystem FS = PosixFileSystem>
class File {
 public:
  File() = default;
  File(FS fs, int fd, std::string path) : fs_(std::move(fs)), fd_(fd), path_(std::move(path)) {}
  File(File&& o) noexcept : fs_(o.fs_), fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}
  File& operator=(File&& o) noexcept {
    if (this != &o) {
      close();
      fs_ = o.fs_;
      fd_ = std::exchange(o.fd_, -1);
      path_ = std::move(o.path_);
    }
    return *this;
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() { close(); }

  /// Opens an existing file for reading and appending.
  static File open_existing(const std::string& path, FS fs = {}) {
    return opened(fs, path, O_RDWR | O_APPEND | O_CLOEXEC, "cannot open journal");
  }
  static File open_read(const std::string& path, FS fs = {}) {
    return opened(fs, path, O_RDONLY | O_CLOEXEC, "cannot open journal");
  }
  /// Creates (truncating) a file for writing.
  static File create(const std::string& path, FS fs = {}) {
    return opened(fs, path, O_RDWR | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, "cannot create");
  }

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  int fd() const { return fd_; }
  FS& fs() { return fs_; }
  /// After a rename of the file this descriptor holds: error messages name the new path.
  void renamed(std::string to) { path_ = std::move(to); }

  /// Every byte from `from` to the end.
  std::vector<unsigned char> read_all(std::uint64_t from = 0) {
    std::vector<unsigned char> out;
    unsigned char buf[1 << 16];
    for (;;) {
      const ssize_t n = fs_.pread(fd_, buf, sizeof buf, static_cast<off_t>(from + out.size()));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw_errno("cannot read", path_);
      if (n == 0) return out;
      out.insert(out.end(), buf, buf + n);
    }
  }

  /// Appends every byte or throws (possibly after writing a part); one write call when the kernel allows, so a
  /// killed process leaves either the whole frame or a detectable torn one.
  void write_all(const unsigned char* data, std::size_t n) {
    while (n > 0) {
      const ssize_t w = fs_.write(fd_, data, n);
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) throw_errno("cannot write", path_);
      if (w == 0) throw_errno("cannot write", path_, EIO);
      data += w;
      n -= static_cast<std::size_t>(w);
    }
  }

  void sync() {
    if (fs_.fdatasync(fd_) != 0) throw_errno("cannot fsync", path_);
  }

  void truncate(std::uint64_t size) {
    if (fs_.ftruncate(fd_, static_cast<off_t>(size)) != 0) throw_errno("cannot truncate", path_);
  }

  void close() {
    if (fd_ >= 0) fs_.close(fd_);
    fd_ = -1;
  }

 private:
  static File opened(FS& fs, const std::string& path, int flags, const char* what) {
    const int fd = fs.open(path.c_str(), flags, 0644);
    if (fd < 0) throw_errno(what, path);
    return File(fs, fd, path);
  }

  FS fs_{};
  int fd_ = -1;
  std::string path_;
};

inline bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

template <FileSystem FS>
void rename_file(FS& fs, const std::string& from, const std::string& to) {
  if (fs.rename(from.c_str(), to.c_str()) != 0) throw_errno("cannot rename to '" + to + "'", from);
}

template <FileSystem FS>
void remove_file(FS& fs, const std::string& path) {
  fs.unlink(path.c_str());
}

/// Makes a rename durable: fsync of the directory holding `path`.
template <FileSystem FS>
void sync_parent_dir(FS& fs, const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int fd = fs.open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0);
  if (fd < 0) throw_errno("cannot open directory", dir);
  const int rc = fs.fsync(fd);
  const int err = errno;
  fs.close(fd);
  if (rc != 0) throw_errno("cannot fsync directory", dir, err);
}

/// The one-writer lock: flock on a sidecar `<journal>.lock`, which survives compaction's rename, is not dropped
/// when another descriptor of the journal closes, and is released by the kernel when the process dies. The
/// holder's pid and host are written into it for the next one's error message.
template <FileSystem FS = PosixFileSystem>
class WriterLock {
 public:
  WriterLock() = default;
  static WriterLock acquire(const std::string& journal, FS fs = {}) {
    const std::string path = journal + ".lock";
    const int fd = fs.open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw_errno("cannot open the lock file", path);
    File<FS> f(fs, fd, path);
    if (f.fs().flock(f.fd(), LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err != EWOULDBLOCK) throw_errno("cannot lock", path, err);
      std::string holder;
      try {
        const auto bytes = f.read_all();
        holder.assign(bytes.begin(), bytes.end());
        while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
      } catch (const JournalError&) {  // the holder is a courtesy: the refusal stands without it
      }
      throw JournalError("memory journal '" + journal + "' is open for writing by another process" +
                         (holder.empty() ? std::string() : " (" + holder + ")") +
                         "; one writer per file: open it read-only to inspect it");
    }
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    const std::string me = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
    if (f.fs().ftruncate(f.fd(), 0) == 0) {  // best effort: the lock is held whether or not the note is written
      try {
        f.write_all(reinterpret_cast<const unsigned char*>(me.data()), me.size());
      } catch (const JournalError&) {
      }
    }
    WriterLock l;
    l.file_ = std::move(f);
    return l;
  }
  bool held() const { return file_.is_open(); }

 private:
  File<FS> file_;  // closing it releases the lock
};

}  // namespace feeler::detail
