// The journal's file handling (paper II.D persistence): open, read, append, sync, truncate, rename, through a
// FileSystem policy so tests can fail any call; and the path rules every file the journal touches follows
// (docs/decisions.md "Files and locks").
#pragma once

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/journal_error.hpp"

namespace feeler::detail {

[[noreturn]] inline void throw_errno(const std::string& what, const std::string& path, int err = errno) {
  throw JournalError(what + " '" + path + "': " + std::strerror(err));
}

/// A path the system can take whole: not empty, no NUL byte (the system would cut the name there, and the
/// journal's side files would land on the journal itself).
inline void check_path(const std::string& path, const char* where) {
  FEELER_CHECK(!path.empty(), where, "the journal path is empty");
  FEELER_CHECK(path.find('\0') == std::string::npos, where,
               "the journal path holds a NUL byte at " + std::to_string(path.find('\0')) +
                   ": the system would cut the name there");
}

inline std::string dir_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}
inline std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// The journal's real path, every symlink resolved (its directory's too): side files are named from it, so a
/// journal opened through a link shares its lock, and a compaction replaces the file a link points to, not the
/// link. A path that does not exist yet resolves through its directory; a symlink to nothing is refused.
inline std::string real_path(const std::string& path) {
  check_path(path, "journal path");
  char buf[PATH_MAX];
  if (::realpath(path.c_str(), buf)) return buf;
  const int err = errno;
  struct stat st {};
  if (err != ENOENT || ::lstat(path.c_str(), &st) == 0)
    throw JournalError("cannot resolve the journal path '" + path +
                       "': " + (err == ENOENT ? std::string("a symlink to nothing") : std::strerror(err)));
  const std::string dir = dir_of(path);
  if (!::realpath(dir.c_str(), buf)) throw_errno("cannot resolve the directory of", path);
  const std::string base = base_of(path);
  if (base.empty() || base == "." || base == "..") throw JournalError("'" + path + "' names no file");
  return std::string(buf) == "/" ? "/" + base : std::string(buf) + "/" + base;
}

inline bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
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

  /// The journal (a resolved path), for reading and appending: a regular file with one link.
  static File open_journal(const std::string& path, FS fs = {}) {
    File f = opened(fs, path, O_RDWR | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0, "cannot open journal");
    f.require_regular(true);
    return f;
  }
  /// Any regular file, for reading (a journal opened read-only, a merge input).
  static File open_read(const std::string& path, FS fs = {}) {
    File f = opened(fs, path, O_RDONLY | O_CLOEXEC | O_NONBLOCK, 0, "cannot open journal");
    f.require_regular(false);
    return f;
  }
  /// Creates a new file that must not exist (a side file): never follows a symlink, never truncates anything.
  /// Returns a closed File when `path` exists (EEXIST), so a caller can try another name.
  static File create_new(const std::string& path, FS fs = {}) {
    check_path(path, "side file");
    const int fd = fs.open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0 && errno == EEXIST) return File();
    if (fd < 0) throw_errno("cannot create", path);
    return File(fs, fd, path);
  }
  /// A new side file `<base><suffix>`, or `<base><suffix>-2`, `-3`, ... if that exists.
  static File create_numbered(const std::string& base, const std::string& suffix, FS fs = {}) {
    for (int n = 1;; ++n) {
      File f = create_new(base + suffix + (n == 1 ? std::string() : "-" + std::to_string(n)), fs);
      if (f.is_open()) return f;
      if (n > 100000) throw JournalError("cannot find a free name for '" + base + suffix + "'");
    }
  }

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  int fd() const { return fd_; }
  FS& fs() { return fs_; }
  /// After a rename of the file this descriptor holds: error messages name the new path.
  void renamed(std::string to) { path_ = std::move(to); }

  /// The bytes from `from` up to `limit` (the size the file had when it was opened, for a regular file: one that
  /// grows meanwhile, or /dev/zero, never makes the read run away).
  std::vector<unsigned char> read_all(std::uint64_t from = 0) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw_errno("cannot stat", path_);
    const auto size = static_cast<std::uint64_t>(st.st_size);
    std::vector<unsigned char> out;
    if (from >= size) return out;
    out.resize(size - from);
    std::size_t got = 0;
    while (got < out.size()) {
      const ssize_t n = fs_.pread(fd_, out.data() + got, out.size() - got, static_cast<off_t>(from + got));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw_errno("cannot read", path_);
      if (n == 0) break;  // cut meanwhile
      got += static_cast<std::size_t>(n);
    }
    out.resize(got);
    return out;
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
  static File opened(FS& fs, const std::string& path, int flags, mode_t mode, const char* what) {
    check_path(path, "journal path");
    const int fd = fs.open(path.c_str(), flags, mode);
    if (fd < 0) throw_errno(what, path);
    return File(fs, fd, path);
  }
  // A journal is a regular file; one written to has a single name (a second one would let a second writer in
  // under another lock).
  void require_regular(bool single_link) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw_errno("cannot stat", path_);
    if (!S_ISREG(st.st_mode)) throw JournalError("'" + path_ + "' is not a regular file");
    if (single_link && st.st_nlink > 1)
      throw JournalError("memory journal '" + path_ + "' has " + std::to_string(st.st_nlink) +
                         " hard links: another name would let a second writer in; remove the other links (or "
                         "copy the file) before opening it for writing");
  }

  FS fs_{};
  int fd_ = -1;
  std::string path_;
};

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
  const std::string dir = dir_of(path);
  const int fd = fs.open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0);
  if (fd < 0) throw_errno("cannot open directory", dir);
  const int rc = fs.fsync(fd);
  const int err = errno;
  fs.close(fd);
  if (rc != 0) throw_errno("cannot fsync directory", dir, err);
}

/// A temporary file beside `path` for a replacement: `<path>.tmp-<pid>-<n>`, created new (O_EXCL, O_NOFOLLOW),
/// so no file that is there already (a symlink, a merge's input, another process's temporary) is touched.
template <FileSystem FS>
File<FS> create_temp_beside(const std::string& path, FS fs) {
  static std::atomic<unsigned> counter{0};
  for (int tries = 0; tries < 1000; ++tries) {
    File<FS> f =
        File<FS>::create_new(path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(++counter), fs);
    if (f.is_open()) return f;
  }
  throw JournalError("cannot find a free temporary name beside '" + path + "'");
}

/// Removes the temporaries a replacement of the journal at `path` (a real path) left when its process died:
/// regular files named `<path>.tmp-<pid>-<n>`. Only the holder of the journal's writer lock calls it, and every
/// replacement happens under that lock, so none of them is in use. Best effort: what cannot be removed stays.
inline void remove_stale_temps(const std::string& path) {
  const std::string prefix = base_of(path) + ".tmp-";
  DIR* d = ::opendir(dir_of(path).c_str());
  if (!d) return;
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (name.find_first_not_of("0123456789-", prefix.size()) != std::string::npos) continue;
    stale.push_back(dir_of(path) + "/" + name);
  }
  ::closedir(d);
  for (const std::string& p : stale) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(p.c_str());
  }
}

}  // namespace feeler::detail
