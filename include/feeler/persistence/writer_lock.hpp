// The one-writer lock of a memory journal (paper II.D persistence; docs/decisions.md "Files and locks").
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <utility>

#include "feeler/persistence/detail/file.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/journal_error.hpp"

namespace feeler {

/// flock on a sidecar `<real path>.lock`: named from the journal's real path, so every name of it (a symlink, a
/// relative path) takes the same lock; a side file, so it survives compaction's rename and is not dropped when
/// another descriptor of the journal closes; released by the kernel when the process dies. The lock file is
/// opened without following a symlink and must be a regular file with one link (its contents are overwritten
/// with the holder's pid and host, for the next one's error message). Move-only; closing releases it.
template <FileSystem FS = PosixFileSystem>
class BasicJournalLock {
 public:
  BasicJournalLock() = default;

  /// Takes the lock of the journal at `journal` (which need not exist yet), or throws JournalError naming the
  /// holder when another open file description has it (another process, or another opening in this one).
  static BasicJournalLock acquire(const std::string& journal, FS fs = {}) {
    const std::string path = detail::real_path(journal) + ".lock";
    const int fd = fs.open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0644);
    if (fd < 0) {
      if (errno == ELOOP) throw JournalError("the lock file '" + path + "' is a symlink: refusing to follow it");
      detail::throw_errno("cannot open the lock file", path);
    }
    detail::File<FS> f(fs, fd, path);
    struct stat st {};
    if (::fstat(f.fd(), &st) != 0) detail::throw_errno("cannot stat the lock file", path);
    if (!S_ISREG(st.st_mode) || st.st_nlink != 1)
      throw JournalError("the lock file '" + path + "' is not a regular file of its own (" +
                         (S_ISREG(st.st_mode) ? std::to_string(st.st_nlink) + " links" : std::string("not a file")) +
                         "): remove it");
    if (f.fs().flock(f.fd(), LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err != EWOULDBLOCK) detail::throw_errno("cannot lock", path, err);
      std::string holder;
      try {
        const auto bytes = f.read_all();
        holder.assign(bytes.begin(),
                      bytes.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(bytes.size(), 300)));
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
    BasicJournalLock l;
    l.file_ = std::move(f);
    return l;
  }
  bool held() const { return file_.is_open(); }
  const std::string& path() const { return file_.path(); }

 private:
  detail::File<FS> file_;  // closing it releases the lock
};

using JournalLock = BasicJournalLock<>;

}  // namespace feeler
