// Appending frames to a memory journal, and replacing a journal atomically (paper II.D persistence;
// docs/decisions.md "Write discipline").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/persistence/codec.hpp"
#include "feeler/persistence/detail/file.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/format.hpp"
#include "feeler/persistence/journal_error.hpp"

namespace feeler {

/// When appended frames are forced to stable storage. Every frame is handed to the kernel before the
/// call returns whatever the policy, so a killed process loses nothing; the policy is about power cuts.
enum class FsyncPolicy : unsigned char {
  EveryRecord,  ///< fdatasync after each frame: an acknowledged record survives a power cut
  EveryN,       ///< fdatasync after every `fsync_every_n` frames (and on sync() / close)
  Never,        ///< leave it to the OS
};

/// How a journal writer makes frames durable (not in the paper: durability first, as a lifelong memory needs).
struct JournalWriterSettings {
  FsyncPolicy fsync = FsyncPolicy::EveryRecord;
  std::size_t fsync_every_n = 32;  ///< for FsyncPolicy::EveryN
  void validate() const {
    FEELER_CHECK(fsync == FsyncPolicy::EveryRecord || fsync == FsyncPolicy::EveryN || fsync == FsyncPolicy::Never,
                 "JournalWriter", "fsync must be EveryRecord, EveryN or Never");
    FEELER_CHECK(fsync != FsyncPolicy::EveryN || fsync_every_n >= 1, "JournalWriter", "fsync_every_n must be >= 1");
  }
};

/// Appends frames to a journal file. Not thread-safe; one writer per file (a JournalLock). It writes what it is
/// given: the rules of a history are the reader's, and PersistentMemory checks them before it appends. A failed
/// write is cut back off the file, so no later frame lands behind a partial one; when that is not possible, or a
/// sync fails (Linux may drop the unwritten pages and report it once: a retry proves nothing), the writer is
/// failed: it refuses every later append, and only a rewrite or a reopen goes on.
template <FileSystem FS = PosixFileSystem>
class BasicJournalWriter {
 public:
  using Settings = JournalWriterSettings;

  /// `end` is where the file's last valid frame ends (its size); `dim` the journal's dimension.
  BasicJournalWriter(detail::File<FS> file, std::uint64_t end, std::size_t dim, const Settings& s)
      : file_(std::move(file)), end_(end), dim_(dim), s_(s) {
    s.validate();
  }
  /// Opens the journal at `path` (resolved, a regular file with one link) to append after its first `end` bytes.
  static BasicJournalWriter open(const std::string& path, std::uint64_t end, std::size_t dim, const Settings& s = {},
                                 FS fs = {}) {
    return BasicJournalWriter(detail::File<FS>::open_journal(detail::real_path(path), fs), end, dim, s);
  }
  BasicJournalWriter(BasicJournalWriter&&) noexcept = default;
  BasicJournalWriter& operator=(BasicJournalWriter&&) noexcept = default;
  ~BasicJournalWriter() {
    if (file_.is_open() && pending_ > 0 && failure_.empty()) {
      try {
        file_.sync();
      } catch (...) {  // a destructor must not throw; sync() reports errors to callers who ask
      }
    }
  }

  /// Writes the frames of one change in one write call and applies the fsync policy before returning. Throws
  /// JournalError when they are not stored; the file then ends where it ended before, unless failed() says the
  /// writer could not make sure of that.
  void append(std::span<const JournalEvent> events) {
    refuse_if_failed();
    std::vector<unsigned char> buf;
    for (const JournalEvent& e : events) {
      FEELER_ASSERT((e.kind == JournalEvent::Kind::Add) == (e.descriptor.size() == dim_) ||
                    e.kind != JournalEvent::Kind::Add);
      append_frame(buf, e);
    }
    append_bytes(buf, events.size());
  }
  void append(const JournalEvent& e) { append(std::span<const JournalEvent>(&e, 1)); }

  /// Forces every written frame to stable storage now; a failure makes the writer failed().
  void sync() {
    refuse_if_failed();
    try {
      file_.sync();
    } catch (const JournalError& e) {
      fail(e.what());
      throw;
    }
    pending_ = 0;
  }

  /// Why the writer refuses appends (empty while it works).
  const std::string& failure() const { return failure_; }
  bool failed() const { return !failure_.empty(); }
  /// Refuses appends from now on, for the owner's reasons (a rename not known to be durable, say).
  void fail(std::string why) {
    if (failure_.empty()) failure_ = std::move(why);
  }
  std::uint64_t end() const { return end_; }
  /// The file was replaced (compaction, a rewrite): nothing written to it needs syncing any more.
  void abandon() { pending_ = 0; }
  /// Frames written since the last sync.
  std::size_t pending() const { return pending_; }
  bool is_open() const { return file_.is_open(); }
  const Settings& settings() const { return s_; }

  /// Creates a journal holding only the header, atomically (temp file, fsync, rename, directory fsync).
  static void create(const std::string& path, const JournalFormat& format, FS fs = {}) {
    Replacement r = write_atomically(path, format, {}, fs);
    if (!r.directory_error.empty()) throw JournalError(r.directory_error);
  }

  /// A journal file that replaced another, open for appending.
  struct Replacement {
    detail::File<FS> file;
    std::uint64_t end = 0;
    std::string directory_error{};  ///< the rename happened but the directory sync failed: it may not last
  };
  /// Replaces the journal at `path` (a symlink's target, not the link) atomically by one holding `events` after
  /// a header for `format`: a new temporary file beside it (`<path>.tmp-<pid>-<n>`, never an existing file),
  /// fsync, rename, directory fsync. Until the rename nothing changes and a failure throws (the temporary is
  /// removed); after it the returned file is the new one, already open, so a writer never follows the replaced
  /// (unlinked) file. The caller holds the journal's lock.
  static Replacement write_atomically(const std::string& path, const JournalFormat& format,
                                      std::span<const JournalEvent> events, FS fs = {}) {
    std::vector<unsigned char> head = encode_header(format);
    return write_atomically_bytes(path, head, events, {}, fs);
  }
  /// As write_atomically, with `frames` (whole frames, already encoded: evidence kept by a compaction) after
  /// `events`.
  static Replacement write_atomically_bytes(const std::string& path, std::vector<unsigned char> buf,
                                            std::span<const JournalEvent> events, std::span<const unsigned char> frames,
                                            FS fs = {}) {
    const std::string real = detail::real_path(path);
    Replacement r{detail::create_temp_beside(real, fs)};
    const std::string tmp = r.file.path();
    try {
      const auto flush = [&](bool last) {
        if (!last && buf.size() < (std::size_t{1} << 20)) return;
        r.file.write_all(buf.data(), buf.size());
        r.end += buf.size();
        buf.clear();
      };
      for (const JournalEvent& e : events) {
        append_frame(buf, e);
        flush(false);
      }
      buf.insert(buf.end(), frames.begin(), frames.end());
      flush(true);
      r.file.sync();
      detail::rename_file(fs, tmp, real);
      r.file.renamed(real);
    } catch (...) {
      r.file.close();
      detail::remove_file(fs, tmp);
      throw;
    }
    try {
      detail::sync_parent_dir(fs, real);
    } catch (const JournalError& e) {
      r.directory_error = e.what();
    }
    return r;
  }

 private:
  void append_bytes(const std::vector<unsigned char>& buf, std::size_t frames) {
    try {
      file_.write_all(buf.data(), buf.size());
    } catch (const JournalError& e) {
      try {
        file_.truncate(end_);
      } catch (const JournalError& cut) {
        fail(std::string(e.what()) + ", then " + cut.what());
      }
      throw;
    }
    end_ += buf.size();
    pending_ += frames;
    if (s_.fsync == FsyncPolicy::EveryRecord || (s_.fsync == FsyncPolicy::EveryN && pending_ >= s_.fsync_every_n))
      sync();
  }
  void refuse_if_failed() const {
    if (!failure_.empty())
      throw JournalError("memory journal '" + file_.path() + "' refuses writes since an earlier failure (" + failure_ +
                         "); reopen it");
  }

  detail::File<FS> file_;
  std::uint64_t end_ = 0;
  std::size_t dim_;
  Settings s_;
  std::size_t pending_ = 0;
  std::string failure_;
};

using JournalWriter = BasicJournalWriter<>;

}  // namespace feeler
