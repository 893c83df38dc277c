// Append-only, CRC-checked journal of a memory's records and corrections, and its loader (paper II.D persistence).
#pragma once

// DESIGN.md: a persistent memory never loses an acknowledged record.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/memory/detail/file.hpp"
#include "feeler/memory/detail/journal_codec.hpp"
#include "feeler/memory/journal_error.hpp"
#include "feeler/memory/layout.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// When appended frames are forced to stable storage. Every frame is handed to the kernel before the
/// call returns whatever the policy, so a killed process loses nothing; the policy is about power cuts.
enum class FsyncPolicy : unsigned char {
  EveryRecord,  ///< fdatasync after each frame: an acknowledged record survives a power cut
  EveryN,       ///< fdatasync after every `fsync_every_n` frames (and on sync() / close)
  Never,        ///< leave it to the OS
};

/// What a journal is for: files made for another layout or metric are refused.
struct JournalFormat {
  std::size_t dim = 56;
  unsigned layout_code = DescriptorLayout::layout_code;
  std::string metric = "weighted_l1";  ///< a Metric's `name` (at most 32 characters)
  /// Free text naming how descriptors were made (e.g. the descriptor component's layout string), at most 64
  /// characters; not interpreted, only compared, so a memory never mixes descriptors built differently.
  std::string layout_tag{};
};

/// One decoded frame.
struct JournalEvent {
  enum class Kind : unsigned char { Add = 1, Relabel = 2, Remove = 3, ReserveIds = 4 };
  Kind kind = Kind::Add;
  std::uint64_t offset = 0;  ///< byte offset of the frame in the file
  RecordId id = 0;           ///< the record (ReserveIds: the next id to hand out)
  Label label = Label::NotTraversable;
  Source source = Source::Probe;
  std::uint32_t relabels = 0;
  double timestamp_s = 0.0;
  std::span<const float> descriptor{};  ///< Add only; valid during the visitor call
};

/// What loading found.
struct JournalLoad {
  std::size_t frames = 0;  ///< valid frames replayed
  std::size_t adds = 0, relabels = 0, removes = 0;
  std::uint64_t valid_bytes = 0;  ///< end of the last valid frame
  bool torn_tail = false;         ///< an incomplete final frame was found and dropped
  std::uint64_t torn_offset = 0;  ///< where it began
  std::uint64_t torn_bytes = 0;   ///< how many bytes were dropped
};

namespace detail {

inline std::vector<unsigned char> encode_event(const JournalEvent& e, std::size_t dim) {
  std::vector<unsigned char> p;
  p.reserve(kPayloadFixedBytes + (e.kind == JournalEvent::Kind::Add ? 4 * dim : 0));
  p.push_back(static_cast<unsigned char>(e.kind));
  p.push_back(static_cast<unsigned char>(e.label));
  p.push_back(static_cast<unsigned char>(e.source));
  p.push_back(0);
  put_u32(p, e.relabels);
  put_u64(p, e.id);
  put_f64(p, e.timestamp_s);
  if (e.kind == JournalEvent::Kind::Add) {
    FEELER_ASSERT(e.descriptor.size() == dim);
    for (float v : e.descriptor) put_f32(p, v);
  }
  return encode_frame(p);
}

inline bool all_zero(const unsigned char* p, std::size_t n) {
  return std::all_of(p, p + n, [](unsigned char c) { return c == 0; });
}

}  // namespace detail

/// Reads the journal at `path`, checks its header against `format` and calls `visit` for every valid frame in
/// order. A torn final frame (short, or complete but failing its CRC at the very end of the file, or a zero-filled
/// tail) is reported in the result, not visited. Any other damage, and any exception `visit` throws, becomes a
/// JournalError naming the byte offset. The file is not modified.
inline JournalLoad scan_journal(const std::string& path, const JournalFormat& format,
                                const std::function<void(const JournalEvent&)>& visit) {
  using namespace detail;
  const std::vector<unsigned char> bytes = File::open_read(path).read_all();
  const std::size_t size = bytes.size();
  if (size < kHeaderBytes) throw JournalError("'" + path + "' is too short for a memory journal header", size);
  const unsigned char* h = bytes.data();
  if (!std::equal(kJournalMagic, kJournalMagic + 8, h))
    throw JournalError("'" + path + "' is not a feeler memory journal (bad magic)", 0);
  if (crc32(h, kHeaderCrcAt) != get_u32(h + kHeaderCrcAt))
    throw JournalError("memory journal header is damaged (CRC mismatch)", 0);
  const std::uint32_t version = get_u32(h + 8), dim = get_u32(h + 12), layout = get_u32(h + 16);
  if (version != kJournalVersion)
    throw JournalError("memory journal format version " + std::to_string(version) +
                           " is not supported (this build reads " + std::to_string(kJournalVersion) + ")",
                       8);
  const unsigned char* name = h + 24;
  const std::string metric(name, std::find(name, name + kMetricNameBytes, 0));
  const unsigned char* tag = name + kMetricNameBytes;
  const std::string layout_tag(tag, std::find(tag, tag + kLayoutTagBytes, 0));
  if (dim != format.dim || layout != format.layout_code)
    throw JournalError("memory journal '" + path + "' holds " + std::to_string(dim) + "-value descriptors in layout " +
                       std::to_string(layout) + "; this memory expects " + std::to_string(format.dim) +
                       " values in layout " + std::to_string(format.layout_code) + " (refusing to load it)");
  if (metric != format.metric)
    throw JournalError("memory journal '" + path + "' was written for metric '" + metric + "', this memory uses '" +
                       format.metric + "' (refusing to load it)");
  if (layout_tag != format.layout_tag)
    throw JournalError("memory journal '" + path + "' holds descriptors tagged '" + layout_tag +
                       "', this memory expects '" + format.layout_tag + "' (refusing to load it)");

  JournalLoad r;
  const std::size_t add_len = kPayloadFixedBytes + 4 * static_cast<std::size_t>(dim);
  std::vector<float> descriptor(dim);
  std::size_t off = kHeaderBytes;
  auto torn = [&](std::size_t at) {
    r.torn_tail = true;
    r.torn_offset = at;
    r.torn_bytes = size - at;
  };
  while (off < size) {
    const std::size_t left = size - off;
    const unsigned char* f = bytes.data() + off;
    if (left < 8) {
      torn(off);
      break;
    }
    const std::uint32_t len = get_u32(f);
    if (crc32(f, 4) != get_u32(f + 4)) {
      if (all_zero(f, left)) {  // pre-allocated, never written: a power cut after the size grew
        torn(off);
        break;
      }
      throw JournalError("memory journal frame length is damaged (CRC mismatch)", off);
    }
    if (len != add_len && len != kPayloadFixedBytes)
      throw JournalError("memory journal frame has an impossible length " + std::to_string(len), off);
    if (left < len + kFrameOverhead) {
      torn(off);
      break;
    }
    const unsigned char* p = f + 8;
    if (crc32(p, len) != get_u32(p + len)) {
      if (off + len + kFrameOverhead == size) {  // the final frame never fully reached the disk
        torn(off);
        break;
      }
      throw JournalError("memory journal record is damaged (CRC mismatch)", off);
    }
    JournalEvent e;
    e.offset = off;
    const unsigned kind = p[0], label = p[1], source = p[2];
    if (kind < 1 || kind > 4) throw JournalError("memory journal record has unknown type " + std::to_string(kind), off);
    e.kind = static_cast<JournalEvent::Kind>(kind);
    if ((e.kind == JournalEvent::Kind::Add) != (len == add_len))
      throw JournalError("memory journal record length does not match its type", off);
    if (label > 1) throw JournalError("memory journal record has invalid label " + std::to_string(label), off);
    if (source > 2) throw JournalError("memory journal record has invalid source " + std::to_string(source), off);
    e.label = static_cast<Label>(label);
    e.source = static_cast<Source>(source);
    e.relabels = get_u32(p + 4);
    e.id = get_u64(p + 8);
    e.timestamp_s = get_f64(p + 16);
    if (e.kind == JournalEvent::Kind::Add) {
      for (std::size_t i = 0; i < dim; ++i) descriptor[i] = get_f32(p + kPayloadFixedBytes + 4 * i);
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
    off += len + kFrameOverhead;
    r.valid_bytes = off;
  }
  if (r.valid_bytes == 0) r.valid_bytes = kHeaderBytes;
  return r;
}

/// Appends frames to a journal file. Not thread-safe; one writer per file.
class JournalWriter {
 public:
  struct Settings {
    FsyncPolicy fsync = FsyncPolicy::EveryRecord;  ///< not in the paper: durability first, as a lifelong memory needs
    std::size_t fsync_every_n = 32;                ///< for FsyncPolicy::EveryN (not in the paper)
    void validate() const {
      FEELER_CHECK(fsync != FsyncPolicy::EveryN || fsync_every_n >= 1, "JournalWriter", "fsync_every_n must be >= 1");
    }
  };

  JournalWriter(detail::File file, std::size_t dim, const Settings& s) : file_(std::move(file)), dim_(dim), s_(s) {
    s.validate();
  }
  JournalWriter(JournalWriter&&) noexcept = default;
  JournalWriter& operator=(JournalWriter&&) noexcept = default;
  ~JournalWriter() {
    if (file_.is_open() && pending_ > 0) {
      try {
        file_.sync();
      } catch (...) {  // a destructor must not throw; sync() reports errors to callers who ask
      }
    }
  }

  /// Writes the frame (one write call) and applies the fsync policy before returning.
  void append(const JournalEvent& e) {
    const auto frame = detail::encode_event(e, dim_);
    file_.write_all(frame.data(), frame.size());
    ++pending_;
    if (s_.fsync == FsyncPolicy::EveryRecord || (s_.fsync == FsyncPolicy::EveryN && pending_ >= s_.fsync_every_n))
      sync();
  }
  /// Forces every written frame to stable storage now.
  void sync() {
    file_.sync();
    pending_ = 0;
  }
  const Settings& settings() const { return s_; }

  /// Creates a journal holding only the header, atomically (temp file, fsync, rename, directory fsync).
  static void create(const std::string& path, const JournalFormat& format) { write_atomically(path, format, {}); }

  /// Replaces `path` atomically by a journal holding `events` (compaction): the old file stays intact until the
  /// new one is complete and on disk.
  static void write_atomically(const std::string& path, const JournalFormat& format,
                               const std::vector<JournalEvent>& events) {
    FEELER_CHECK(format.metric.size() <= detail::kMetricNameBytes, "JournalWriter",
                 "metric name longer than 32 characters");
    FEELER_CHECK(format.layout_tag.size() <= detail::kLayoutTagBytes, "JournalWriter",
                 "layout_tag longer than 64 characters");
    const std::string tmp = path + ".tmp";
    {
      detail::File f = detail::File::create(tmp);
      try {
        const auto header = detail::encode_header(static_cast<std::uint32_t>(format.dim), format.layout_code,
                                                  format.metric, format.layout_tag);
        f.write_all(header.data(), header.size());
        std::vector<unsigned char> buf;
        for (const JournalEvent& e : events) {
          const auto frame = detail::encode_event(e, format.dim);
          buf.insert(buf.end(), frame.begin(), frame.end());
          if (buf.size() > (1u << 20)) {
            f.write_all(buf.data(), buf.size());
            buf.clear();
          }
        }
        f.write_all(buf.data(), buf.size());
        f.sync();
      } catch (...) {
        f.close();
        detail::remove_file(tmp);
        throw;
      }
    }
    detail::rename_file(tmp, path);
    detail::sync_parent_dir(path);
  }

 private:
  detail::File file_;
  std::size_t dim_;
  Settings s_;
  std::size_t pending_ = 0;
};

}  // namespace feeler
