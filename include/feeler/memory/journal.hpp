// Append-only, CRC-checked journal of a memory's records and corrections, and its loader (paper II.D
// persistence; format 2, docs/decisions.md "Journal").
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/memory/detail/file.hpp"
#include "feeler/memory/detail/journal_codec.hpp"
#include "feeler/memory/file_system.hpp"
#include "feeler/memory/journal_error.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// When appended frames are forced to stable storage. Every frame is handed to the kernel before the
/// call returns whatever the policy, so a killed process loses nothing; the policy is about power cuts.
enum class FsyncPolicy : unsigned char {
  EveryRecord,  ///< fdatasync after each frame: an acknowledged record survives a power cut
  EveryN,       ///< fdatasync after every `fsync_every_n` frames (and on sync() / close)
  Never,        ///< leave it to the OS
};

/// What a journal is for. A file made for another descriptor layout, metric or similarity, or by another
/// robot, is refused; the settings texts are written down and reported, not compared.
struct JournalFormat {
  std::size_t dimension = 0;
  std::string layout;  ///< the descriptor's DescriptorLayout::id()
  std::string metric;  ///< a Metric's `name`
  std::string metric_settings{};
  std::string similarity{};  ///< a Similarity's `name`
  std::string similarity_settings{};
  std::string origin = "local";  ///< the writing robot's name (at most 255 bytes)
};

/// A hybrid logical clock reading: wall time, then a counter that orders events of equal (or earlier, when a
/// clock runs back) wall time, then the robot that made the event. Ordering is total.
struct EventTime {
  std::int64_t wall_ns = 0;
  std::uint32_t counter = 0;
  std::string origin{};

  friend bool operator==(const EventTime&, const EventTime&) = default;
  friend auto operator<=>(const EventTime& a, const EventTime& b) {
    if (auto c = a.wall_ns <=> b.wall_ns; c != 0) return c;
    if (auto c = a.counter <=> b.counter; c != 0) return c;
    return a.origin.compare(b.origin) <=> 0;
  }
};

/// One decoded frame.
struct JournalEvent {
  enum class Kind : unsigned char { Add = 1, Relabel = 2, Remove = 3, ReserveIds = 4 };
  static constexpr unsigned kLastKind = static_cast<unsigned>(Kind::ReserveIds);
  Kind kind = Kind::Add;
  std::uint64_t offset = 0;  ///< byte offset of the frame in the file
  RecordId id = 0;           ///< the record in this memory (ReserveIds: the next id to hand out)
  Label label = Label::NotTraversable;
  Source source = Source::Probe;
  std::uint32_t relabels = 0;
  double timestamp_s = 0.0;             ///< the caller's clock
  std::string origin{};                 ///< the robot that made the record
  RecordId origin_id = 0;               ///< its id there (== id for a record made here)
  EventTime time{};                     ///< when this event happened
  std::span<const float> descriptor{};  ///< Add only; valid during the visitor call
};

/// The end of a journal after its last valid frame, when something is there.
struct JournalTail {
  enum class Kind : unsigned char {
    None,     ///< the file ends with a valid frame
    Torn,     ///< an incomplete final frame, or a zero-filled tail: a write that never finished
    Damaged,  ///< a complete final frame failing its CRC: corruption, not a tear
  };
  Kind kind = Kind::None;
  std::uint64_t offset = 0;  ///< where it begins
  std::uint64_t bytes = 0;   ///< how many bytes it holds
  /// What the damaged frame was, where its fields decode (they are not trusted: its CRC failed).
  std::optional<JournalEvent::Kind> event{};
  std::optional<RecordId> id{};
  /// Set by PersistentMemory::open when it cut the tail off: the side file now holding the bytes (empty for a
  /// zero-filled tail, which holds nothing), or why they could not be saved (the file is then left uncut).
  std::string quarantine_path{};
  std::string quarantine_error{};
};

/// What loading found.
struct JournalLoad {
  std::size_t frames = 0;  ///< valid frames replayed
  std::size_t adds = 0, relabels = 0, removes = 0;
  std::uint64_t header_bytes = 0;
  std::uint64_t valid_bytes = 0;  ///< end of the last valid frame
  JournalTail tail{};             ///< what follows it, not replayed
  JournalFormat written;          ///< what the header says (settings texts included)
  EventTime latest{};             ///< the latest event time in the file
};

namespace detail {

inline std::int64_t to_wall_ns(double timestamp_s) {
  const double ns = std::round(timestamp_s * 1e9);
  constexpr double limit = 9.2e18;  // inside int64, also for +-inf
  return static_cast<std::int64_t>(std::clamp(ns, -limit, limit));
}

inline EventFields fields_of(const JournalEvent& e) {
  return {static_cast<unsigned>(e.kind),
          static_cast<unsigned>(e.label),
          static_cast<unsigned>(e.source),
          e.relabels,
          e.id,
          e.origin_id,
          e.timestamp_s,
          e.time.wall_ns,
          e.time.counter,
          e.origin,
          e.time.origin};
}

inline JournalHeaderFields header_of(const JournalFormat& f) {
  return {static_cast<std::uint32_t>(f.dimension),
          f.layout,
          f.metric,
          f.metric_settings,
          f.similarity,
          f.similarity_settings,
          f.origin};
}

inline bool all_zero(const unsigned char* p, std::size_t n) {
  return std::all_of(p, p + n, [](unsigned char c) { return c == 0; });
}

inline void check_format(const JournalFormat& f) {
  FEELER_CHECK(f.dimension > 0 && f.dimension < (1u << 24), "JournalFormat", "dimension must be in [1, 2^24)");
  FEELER_CHECK(!f.layout.empty() && !f.metric.empty(), "JournalFormat", "the layout and the metric must be named");
  for (const std::string* s : {&f.layout, &f.metric, &f.metric_settings, &f.similarity, &f.similarity_settings})
    FEELER_CHECK(s->size() < kMaxHeaderText, "JournalFormat", "a header text is longer than 65535 bytes");
  FEELER_CHECK(!f.origin.empty() && f.origin.size() <= kMaxOriginBytes, "JournalFormat",
               "origin must be 1 to 255 bytes");
}

}  // namespace detail

/// Reads the journal at `path`, checks its header against `expected` and calls `visit` for every valid frame in
/// order. What follows the last valid frame at the very end of the file (a torn frame, a zero-filled tail, or a
/// complete final frame failing its CRC) is described in the result's `tail`, not visited. Any other damage, and
/// any exception `visit` throws, becomes a JournalError naming the byte offset. A format 1 journal is refused
/// with a pointer to migrate_journal_v1. The file is not modified.
template <FileSystem FS = PosixFileSystem>
JournalLoad scan_journal(const std::string& path, const JournalFormat& expected,
                         const std::function<void(const JournalEvent&)>& visit, FS fs = {}) {
  using namespace detail;
  const std::vector<unsigned char> bytes = File<FS>::open_read(path, fs).read_all();
  const std::size_t size = bytes.size();
  const HeaderDecode h = decode_header(bytes.data(), size);
  if (!h.fields) {
    if (h.version == 1)
      throw JournalError("'" + path +
                         "' is a format 1 memory journal; this build writes format 2. Convert it once with "
                         "feeler::migrate_journal_v1 (the original is kept beside it as '" +
                         path + ".v1')");
    if (h.error == "unsupported version")
      throw JournalError("memory journal '" + path + "' has format version " + std::to_string(h.version) +
                             ", this build reads " + std::to_string(kJournalVersion),
                         8);
    throw JournalError("'" + path + "': " + h.error, 0);
  }
  const JournalHeaderFields& f = *h.fields;
  JournalLoad r;
  r.written = {f.dimension, f.layout, f.metric, f.metric_settings, f.similarity, f.similarity_settings, f.origin};
  r.header_bytes = h.bytes;
  const auto refuse = [&](const std::string& what, const std::string& file, const std::string& mine) {
    throw JournalError("memory journal '" + path + "' holds " + what + " '" + file + "'; this memory uses '" + mine +
                       "' (refusing to load it)");
  };
  if (f.dimension != expected.dimension || f.layout != expected.layout)
    refuse("descriptors of layout", f.layout, expected.layout);
  if (f.metric != expected.metric) refuse("records for metric", f.metric, expected.metric);
  if (f.similarity != expected.similarity) refuse("records for similarity", f.similarity, expected.similarity);
  if (f.origin != expected.origin) refuse("the memory of robot", f.origin, expected.origin);

  const std::size_t dim = f.dimension;
  std::vector<float> descriptor(dim);
  std::size_t off = h.bytes;
  r.valid_bytes = off;
  auto ends = [&](JournalTail::Kind kind) {
    r.tail.kind = kind;
    r.tail.offset = off;
    r.tail.bytes = size - off;
  };
  const std::size_t max_len = kPayloadFixedBytes + 2 * kMaxOriginBytes + 4 * dim;
  while (off < size) {
    const std::size_t left = size - off;
    const unsigned char* frame = bytes.data() + off;
    if (left < 8) {
      ends(JournalTail::Kind::Torn);
      break;
    }
    const std::uint32_t len = get_u32(frame);
    if (crc32(frame, 4) != get_u32(frame + 4)) {
      if (all_zero(frame, left)) {  // pre-allocated, never written: a power cut after the size grew
        ends(JournalTail::Kind::Torn);
        break;
      }
      throw JournalError("memory journal frame length is damaged (CRC mismatch)", off);
    }
    if (len < kPayloadFixedBytes || len > max_len)
      throw JournalError("memory journal frame has an impossible length " + std::to_string(len), off);
    if (left < len + kFrameOverhead) {
      ends(JournalTail::Kind::Torn);
      break;
    }
    const unsigned char* p = frame + 8;
    EventFields ef;
    const auto values_at = decode_fields(p, len, ef);
    if (crc32(p, len) != get_u32(p + len)) {
      if (off + len + kFrameOverhead != size)
        throw JournalError("memory journal record is damaged (CRC mismatch)", off);
      ends(JournalTail::Kind::Damaged);  // complete but wrong: report what it seems to be, keep it as evidence
      if (values_at && ef.kind >= 1 && ef.kind <= JournalEvent::kLastKind) {
        r.tail.event = static_cast<JournalEvent::Kind>(ef.kind);
        r.tail.id = ef.id;
      }
      break;
    }
    if (!values_at) throw JournalError("memory journal record's fields run past its length", off);
    if (ef.kind < 1 || ef.kind > JournalEvent::kLastKind)
      throw JournalError("memory journal record has unknown type " + std::to_string(ef.kind), off);
    JournalEvent e;
    e.kind = static_cast<JournalEvent::Kind>(ef.kind);
    if (len - *values_at != (e.kind == JournalEvent::Kind::Add ? 4 * dim : 0))
      throw JournalError("memory journal record length does not match its type", off);
    if (!is_record_label(static_cast<Label>(ef.label)))
      throw JournalError("memory journal record has invalid label " + std::to_string(ef.label), off);
    if (!is_valid(static_cast<Source>(ef.source)))
      throw JournalError("memory journal record has invalid source " + std::to_string(ef.source), off);
    e.offset = off;
    e.label = static_cast<Label>(ef.label);
    e.source = static_cast<Source>(ef.source);
    e.relabels = ef.relabels;
    e.id = ef.id;
    e.origin_id = ef.origin_id;
    e.timestamp_s = ef.timestamp_s;
    e.origin = std::move(ef.origin);
    e.time = {ef.wall_ns, ef.counter, std::move(ef.clock_origin)};
    if (e.kind == JournalEvent::Kind::Add) {
      for (std::size_t i = 0; i < dim; ++i) descriptor[i] = get_f32(p + *values_at + 4 * i);
      e.descriptor = descriptor;
    }
    try {
      visit(e);
    } catch (const JournalError&) {
      throw;
    } catch (const std::exception& ex) {
      throw JournalError(std::string("memory journal record cannot be applied: ") + ex.what(), off);
    }
    ++r.frames;
    r.adds += e.kind == JournalEvent::Kind::Add;
    r.relabels += e.kind == JournalEvent::Kind::Relabel;
    r.removes += e.kind == JournalEvent::Kind::Remove;
    if (e.kind != JournalEvent::Kind::ReserveIds) r.latest = std::max(r.latest, e.time);
    off += len + kFrameOverhead;
    r.valid_bytes = off;
  }
  return r;
}

/// How a journal writer makes frames durable (not in the paper: durability first, as a lifelong memory needs).
struct JournalWriterSettings {
  FsyncPolicy fsync = FsyncPolicy::EveryRecord;
  std::size_t fsync_every_n = 32;  ///< for FsyncPolicy::EveryN
  void validate() const {
    FEELER_CHECK(fsync != FsyncPolicy::EveryN || fsync_every_n >= 1, "JournalWriter", "fsync_every_n must be >= 1");
  }
};

/// Appends frames to a journal file. Not thread-safe; one writer per file (PersistentMemory holds the lock).
/// A failed write is cut back off the file, so no later frame lands behind a partial one; when that is not
/// possible, or a sync fails (Linux may drop the unwritten pages and report it once: a retry proves nothing),
/// the writer is failed: it refuses every later append, and only a rewrite or a reopen goes on.
template <FileSystem FS = PosixFileSystem>
class BasicJournalWriter {
 public:
  using Settings = JournalWriterSettings;

  /// `end` is where the file's last valid frame ends (its size).
  BasicJournalWriter(detail::File<FS> file, std::uint64_t end, std::size_t dim, const Settings& s)
      : file_(std::move(file)), end_(end), dim_(dim), s_(s) {
    s.validate();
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
      FEELER_ASSERT((e.kind == JournalEvent::Kind::Add) == (e.descriptor.size() == dim_));
      const auto frame = detail::encode_frame(detail::fields_of(e), e.descriptor);
      buf.insert(buf.end(), frame.begin(), frame.end());
    }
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
    pending_ += events.size();
    if (s_.fsync == FsyncPolicy::EveryRecord || (s_.fsync == FsyncPolicy::EveryN && pending_ >= s_.fsync_every_n))
      sync();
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
  /// Replaces `path` atomically by a journal holding `events` (compaction, a rewrite after a failed sync): until
  /// the rename nothing changes and a failure throws; after it the returned file is the new one, already open,
  /// so a writer never follows the replaced (unlinked) file.
  static Replacement write_atomically(const std::string& path, const JournalFormat& format,
                                      std::span<const JournalEvent> events, FS fs = {}) {
    detail::check_format(format);
    const std::string tmp = path + ".tmp";
    Replacement r{detail::File<FS>::create(tmp, fs)};
    try {
      std::vector<unsigned char> buf = detail::encode_header(detail::header_of(format));
      for (const JournalEvent& e : events) {
        const auto frame = detail::encode_frame(detail::fields_of(e), e.descriptor);
        buf.insert(buf.end(), frame.begin(), frame.end());
        if (buf.size() > (1u << 20)) {
          r.file.write_all(buf.data(), buf.size());
          r.end += buf.size();
          buf.clear();
        }
      }
      r.file.write_all(buf.data(), buf.size());
      r.end += buf.size();
      r.file.sync();
      detail::rename_file(fs, tmp, path);
      r.file.renamed(path);
    } catch (...) {
      r.file.close();
      detail::remove_file(fs, tmp);
      throw;
    }
    try {
      detail::sync_parent_dir(fs, path);
    } catch (const JournalError& e) {
      r.directory_error = e.what();
    }
    return r;
  }

 private:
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
