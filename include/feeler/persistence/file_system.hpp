// The system calls a memory journal makes, as a policy: PosixFileSystem is the real one; a test passes one that
// fails any call it chooses (tests/persistence/journal_faults.cpp), so every failure path is exercised.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <concepts>
#include <cstddef>
#include <cstdio>  // rename

namespace feeler {

/// POSIX-shaped calls: each returns what the system call returns (-1 with errno set on failure). Copies share
/// whatever state the policy has: a journal keeps one copy per open file. These are the calls that read, write,
/// sync, cut, rename or lock; looking a path up (realpath, lstat, fstat for the link count) goes straight to the
/// system, since no fault there can lose a record.
template <class F>
concept FileSystem = std::copy_constructible<F> &&
    requires(F& fs, const char* path, int fd, int flags, void* buf, const void* data, std::size_t n, off_t at) {
  { fs.open(path, flags, mode_t{}) } -> std::same_as<int>;
  { fs.close(fd) } -> std::same_as<int>;
  { fs.pread(fd, buf, n, at) } -> std::same_as<ssize_t>;
  { fs.write(fd, data, n) } -> std::same_as<ssize_t>;
  { fs.fdatasync(fd) } -> std::same_as<int>;  // a journal's frames
  { fs.fsync(fd) } -> std::same_as<int>;      // a directory, after a rename
  { fs.ftruncate(fd, at) } -> std::same_as<int>;
  { fs.rename(path, path) } -> std::same_as<int>;
  { fs.unlink(path) } -> std::same_as<int>;
  { fs.flock(fd, flags) } -> std::same_as<int>;
};

/// The operating system itself.
struct PosixFileSystem {
  int open(const char* path, int flags, mode_t mode) { return ::open(path, flags, mode); }
  int close(int fd) { return ::close(fd); }
  ssize_t pread(int fd, void* buf, std::size_t n, off_t at) { return ::pread(fd, buf, n, at); }
  ssize_t write(int fd, const void* data, std::size_t n) { return ::write(fd, data, n); }
  int fdatasync(int fd) { return ::fdatasync(fd); }
  int fsync(int fd) { return ::fsync(fd); }
  int ftruncate(int fd, off_t size) { return ::ftruncate(fd, size); }
  int rename(const char* from, const char* to) { return ::rename(from, to); }
  int unlink(const char* path) { return ::unlink(path); }
  int flock(int fd, int op) { return ::flock(fd, op); }
};
static_assert(FileSystem<PosixFileSystem>);

}  // namespace feeler
