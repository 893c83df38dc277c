// Converts a format 1 memory journal (feeler 0.x) to format 3 once, keeping the original beside it (paper II.D
// persistence; docs/journal.md "Versions"). Nothing else reads format 1. (Format 2 needs no call: a writer's
// open converts it, keeping `<path>.v2`.)
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "feeler/persistence/codec.hpp"
#include "feeler/persistence/detail/bytes.hpp"
#include "feeler/persistence/detail/file.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/format.hpp"
#include "feeler/persistence/hybrid_clock.hpp"
#include "feeler/persistence/writer.hpp"
#include "feeler/persistence/writer_lock.hpp"

namespace feeler {

/// What a conversion did.
struct JournalMigration {
  std::size_t events = 0;  ///< format 1 frames carried over
  bool dropped_torn_tail = false;
  std::string original;  ///< where the format 1 file now is (`path` + ".v1")
};

/// Rewrites the format 1 journal at `path` as format 3 for `format` (the descriptor layout, metric and robot the
/// records belong to: format 1 files name only the dimension and the metric, which must match), under the
/// journal's writer lock. Events keep their order, ids, labels, sources and timestamps; every record's origin is
/// `format.origin`, and event times come from the timestamps through the clock a writer ticks. The original is
/// first hard-linked (or copied) to `path.v1`, then `path` is replaced atomically. A torn final frame is dropped
/// and reported; any other damage throws JournalError and changes nothing.
inline JournalMigration migrate_journal_v1(const std::string& path, const JournalFormat& format) {
  using namespace detail;
  check_format(format);
  const JournalLock lock = JournalLock::acquire(path);
  const std::string real = detail::real_path(path);
  const std::vector<unsigned char> bytes = File<>::open_read(real).read_all();
  // Format 1 header, 128 bytes: magic[8], u32 version, u32 dim, u32 layout code, u32 0, char metric[32],
  // char layout_tag[64], u32 crc32 of bytes [0, 120), u32 0.
  constexpr std::size_t header = 128, fixed = 24;
  if (bytes.size() < header || std::memcmp(bytes.data(), journal_layout::kMagic, 8) != 0 ||
      get_u32(bytes.data() + 8) != 1)
    throw JournalError("'" + path + "' is not a format 1 memory journal");
  if (crc32(bytes.data(), 120) != get_u32(bytes.data() + 120))
    throw JournalError("format 1 journal header is damaged (CRC mismatch)", 0);
  const std::size_t dim = get_u32(bytes.data() + 12);
  const char* name = reinterpret_cast<const char*>(bytes.data() + 24);
  const std::string metric(name, std::find(name, name + 32, '\0'));
  if (dim != format.dimension || metric != format.metric)
    throw JournalError("format 1 journal '" + path + "' holds " + std::to_string(dim) +
                       "-value descriptors for metric '" + metric + "'; the target format has " +
                       std::to_string(format.dimension) + " and '" + format.metric + "'");

  JournalMigration r;
  std::vector<JournalEvent> events;
  std::vector<std::vector<float>> descriptors;
  HybridClock clock(format.origin);
  std::size_t off = header;
  while (off < bytes.size()) {
    const unsigned char* f = bytes.data() + off;
    const std::size_t left = bytes.size() - off;
    const std::uint32_t len = left >= 8 ? get_u32(f) : 0;
    const bool length_ok = left >= 8 && crc32(f, 4) == get_u32(f + 4);
    if (left < 8 || (!length_ok && all_zero(f, left)) || (length_ok && left < len + journal_layout::kFrameOverhead) ||
        (length_ok && off + len + journal_layout::kFrameOverhead == bytes.size() &&
         crc32(f + 8, len) != get_u32(f + 8 + len))) {
      r.dropped_torn_tail = true;
      break;
    }
    if (!length_ok || crc32(f + 8, len) != get_u32(f + 8 + len))
      throw JournalError("format 1 journal record is damaged (CRC mismatch)", off);
    const unsigned char* p = f + 8;
    const unsigned kind = p[0];
    if (kind < 1 || kind > 4 || p[1] > 1 || p[2] > 2 || len != (kind == 1 ? fixed + 4 * dim : fixed))
      throw JournalError("format 1 journal record is malformed", off);
    JournalEvent e;
    e.kind = static_cast<JournalEvent::Kind>(kind);
    e.label = static_cast<Label>(p[1]);
    e.source = static_cast<Source>(p[2]);
    e.relabels = get_u32(p + 4);
    e.id = ByteReader{p + 8, 8}.u64();
    e.timestamp_s = ByteReader{p + 16, 8}.f64();
    if (e.kind != JournalEvent::Kind::ReserveIds) {
      e.origin = format.origin;
      e.origin_id = e.id;
      e.time = clock.tick(e.timestamp_s);
    }
    if (e.kind == JournalEvent::Kind::Add) {
      descriptors.emplace_back(dim);
      ByteReader values{p + fixed, 4 * dim};
      for (std::size_t i = 0; i < dim; ++i) descriptors.back()[i] = values.f32();
    }
    events.push_back(std::move(e));
    off += len + journal_layout::kFrameOverhead;
  }
  for (std::size_t i = 0, d = 0; i < events.size(); ++i)
    if (events[i].kind == JournalEvent::Kind::Add) events[i].descriptor = descriptors[d++];

  r.events = events.size();
  r.original = path + ".v1";
  if (file_exists(r.original))
    throw JournalError("'" + r.original + "' exists already: move it away before converting '" + path + "'");
  if (::link(real.c_str(), r.original.c_str()) != 0) {  // no hard links here: copy the bytes
    File<> copy = File<>::create_new(r.original);
    if (!copy.is_open()) throw JournalError("cannot create '" + r.original + "'");
    copy.write_all(bytes.data(), bytes.size());
    copy.sync();
  }
  PosixFileSystem fs;
  try {
    sync_parent_dir(fs, r.original);
    const auto replaced = JournalWriter::write_atomically(real, format, events);
    if (!replaced.directory_error.empty()) throw JournalError(replaced.directory_error);
  } catch (...) {
    struct stat a {
    }, b{};
    if (::stat(r.original.c_str(), &a) == 0 && ::stat(real.c_str(), &b) == 0 && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev)
      ::unlink(r.original.c_str());  // nothing was replaced: the journal keeps one name
    throw;
  }
  return r;
}

}  // namespace feeler
