// The one reader of memory journals: every consumer (PersistentMemory, its read-only opening, merge, verify, the
// fleet's replica, the bindings) walks a file through it and reports its verdict (paper II.D persistence;
// docs/journal.md "Verdicts").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "feeler/persistence/codec.hpp"
#include "feeler/persistence/detail/file.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/format.hpp"
#include "feeler/persistence/journal_error.hpp"
#include "feeler/persistence/verdict.hpp"

namespace feeler {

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
  std::optional<Label> label{};
  /// Set by a replay into a memory: the damaged frame's safe reading was applied (a removal, a correction to
  /// NotTraversable, reserved ids; docs/journal.md "A damaged final frame").
  bool salvaged = false;
  /// Set by PersistentMemory::open when it cut the tail off: the side file now holding the bytes (empty for a
  /// zero-filled tail, which holds nothing), or why they could not be saved (the file is then left uncut).
  std::string quarantine_path{};
  std::string quarantine_error{};
};

/// What reading a journal found.
struct JournalLoad {
  std::size_t frames = 0;  ///< valid frames read
  std::size_t adds = 0, relabels = 0, removes = 0;
  std::uint64_t header_bytes = 0;
  std::uint64_t valid_bytes = 0;  ///< end of the last valid frame
  JournalTail tail{};             ///< what follows it, not replayed
  JournalFormat written;          ///< what the header says (settings texts included)
  EventTime latest{};             ///< the latest event time in the file
  std::size_t evidence = 0;       ///< Evidence events
  std::uint32_t version = 0;      ///< the file's format
  JournalVerdict verdict{};       ///< the reader's verdict: the same for every consumer of these bytes
  /// Set by a writer that converted a format 2 journal to format 3: the original, kept beside it.
  std::string original{};
};

namespace detail {

// Long texts (layout ids) in messages: at most `room` characters each, cut around where the two first differ.
inline std::pair<std::string, std::string> brief_pair(const std::string& a, const std::string& b,
                                                      std::size_t room = 120) {
  std::size_t at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
  const auto cut = [&](const std::string& s) {
    if (s.size() <= room) return s;
    const std::size_t from = at > room / 3 ? at - room / 3 : 0;
    return (from ? "..." : "") + s.substr(from, room) + (from + room < s.size() ? "..." : "");
  };
  return {cut(a), cut(b)};
}

/// Why a journal whose header says `file` is not one for `expected` ("" when it is). Settings texts are not
/// compared.
inline std::string format_mismatch(const JournalFormat& file, const JournalFormat& expected) {
  const auto refuse = [](const std::string& what, const std::string& theirs, const std::string& mine) {
    const auto [t, m] = brief_pair(theirs, mine);
    return "holds " + what + " '" + t + "'; this memory uses '" + m + "' (refusing to load it)";
  };
  if (file.dimension != expected.dimension) {
    const std::string dims =
        std::to_string(file.dimension) + "-value descriptors; this memory's have " + std::to_string(expected.dimension);
    if (file.layout == expected.layout) return "holds " + dims + " (refusing to load it)";
    const auto [t, m] = brief_pair(file.layout, expected.layout);
    return "holds " + dims + ", of layout '" + t + "' against '" + m + "' (refusing to load it)";
  }
  if (file.layout != expected.layout) return refuse("descriptors of layout", file.layout, expected.layout);
  if (file.metric != expected.metric) return refuse("records for metric", file.metric, expected.metric);
  if (file.similarity != expected.similarity)
    return refuse("records for similarity", file.similarity, expected.similarity);
  if (file.origin != expected.origin) {
    const auto [t, m] = brief_pair(file.origin, expected.origin);
    return "holds the memory of robot '" + t + "'; this memory is robot '" + m + "' (open it with origin = '" + t +
           "' to read it)";
  }
  return {};
}

// The rules of a history: Add ids increase, an identity is added once, a relabel or removal names a live record
// under its identity, an Evidence event's clock reading (its name in a merge) appears once. What a journal's
// replay into any memory, and a merge, rely on.
class HistoryCheck {
 public:
  std::string apply(const JournalEvent& e) {
    using K = JournalEvent::Kind;
    if (e.kind == K::Evidence && !evidence_.insert(e.time).second) return evidence_twice(e.time);
    if (e.kind == K::ReserveIds || e.kind == K::Evidence) return {};
    const std::uint32_t o = intern(e.origin);
    if (e.kind == K::Add) {
      if (!adds_.empty() && e.id <= adds_.back().id)
        return "record " + std::to_string(e.id) + " added after record " + std::to_string(adds_.back().id) +
               " (ids must increase)";
      if (!identities_.insert({o, e.origin_id}).second)
        return "record (" + e.origin + ", " + std::to_string(e.origin_id) + ") is added a second time";
      adds_.push_back({e.id, o, e.origin_id, true});
      return {};
    }
    const char* what = e.kind == K::Relabel ? "a relabel" : "a removal";
    Entry* r = find(e.id);
    if (!r || !r->alive)
      return std::string(what) + " of record " + std::to_string(e.id) + ", which is not live (no record with id " +
             std::to_string(e.id) + ")";
    if (r->origin != o || r->origin_id != e.origin_id)
      return std::string(what) + " of record " + std::to_string(e.id) + " names (" + e.origin + ", " +
             std::to_string(e.origin_id) + "), the record is (" + origins_[r->origin] + ", " +
             std::to_string(r->origin_id) + ")";
    if (e.kind == K::Remove) r->alive = false;
    return {};
  }
  bool live(RecordId id) const {
    const Entry* r = const_cast<HistoryCheck*>(this)->find(id);
    return r && r->alive;
  }

  /// The first of `events` that, applied in order after this history, would break a rule, and why ("" and
  /// events.size() when none would). Changes nothing.
  std::pair<std::size_t, std::string> check(std::span<const JournalEvent> events) const {
    using K = JournalEvent::Kind;
    struct Added {
      RecordId id;
      std::string origin;
      RecordId origin_id;
      bool alive;
    };
    std::vector<Added> added;
    std::map<RecordId, std::size_t> added_at;                    // id -> its place in `added`
    std::set<std::pair<std::string_view, RecordId>> identities;  // (origin, origin_id) of `added`
    std::set<RecordId> removed;                                  // earlier records these events remove
    std::set<EventTime> evidence;
    for (std::size_t i = 0; i < events.size(); ++i) {
      const JournalEvent& e = events[i];
      if (e.kind == K::Evidence && (evidence_.count(e.time) || !evidence.insert(e.time).second))
        return {i, evidence_twice(e.time)};
      if (e.kind == K::ReserveIds || e.kind == K::Evidence) continue;
      const auto known = std::find(origins_.begin(), origins_.end(), e.origin);
      const auto o = static_cast<std::uint32_t>(known - origins_.begin());
      if (e.kind == K::Add) {
        const std::optional<RecordId> last = !added.empty()  ? std::optional(added.back().id)
                                             : adds_.empty() ? std::nullopt
                                                             : std::optional(adds_.back().id);
        if (last && e.id <= *last)
          return {i, "record " + std::to_string(e.id) + " added after record " + std::to_string(*last) +
                         " (ids must increase)"};
        const bool again = (known != origins_.end() && identities_.count({o, e.origin_id})) ||
                           !identities.insert({e.origin, e.origin_id}).second;
        if (again) return {i, "record (" + e.origin + ", " + std::to_string(e.origin_id) + ") is added a second time"};
        added_at[e.id] = added.size();
        added.push_back({e.id, e.origin, e.origin_id, true});
        continue;
      }
      const char* what = e.kind == K::Relabel ? "a relabel" : "a removal";
      std::string origin;
      RecordId origin_id = 0;
      bool alive = false;
      if (const auto at = added_at.find(e.id); at != added_at.end()) {
        Added* const a = &added[at->second];
        alive = a->alive, origin = a->origin, origin_id = a->origin_id;
        if (e.kind == K::Remove) a->alive = false;
      } else if (const Entry* r = const_cast<HistoryCheck*>(this)->find(e.id); r && r->alive && !removed.count(e.id)) {
        alive = true, origin = origins_[r->origin], origin_id = r->origin_id;
        if (e.kind == K::Remove) removed.insert(e.id);
      }
      if (!alive)
        return {i, std::string(what) + " of record " + std::to_string(e.id) +
                       ", which is not live (no record with id " + std::to_string(e.id) + ")"};
      if (origin != e.origin || origin_id != e.origin_id)
        return {i, std::string(what) + " of record " + std::to_string(e.id) + " names (" + e.origin + ", " +
                       std::to_string(e.origin_id) + "), the record is (" + origin + ", " + std::to_string(origin_id) +
                       ")"};
    }
    return {events.size(), {}};
  }

 private:
  struct Entry {
    RecordId id;
    std::uint32_t origin;
    RecordId origin_id;
    bool alive;
  };
  Entry* find(RecordId id) {
    const auto it =
        std::lower_bound(adds_.begin(), adds_.end(), id, [](const Entry& a, RecordId x) { return a.id < x; });
    return it != adds_.end() && it->id == id ? &*it : nullptr;
  }
  std::uint32_t intern(const std::string& s) {
    for (std::size_t i = 0; i < origins_.size(); ++i)
      if (origins_[i] == s) return static_cast<std::uint32_t>(i);
    origins_.push_back(s);
    return static_cast<std::uint32_t>(origins_.size() - 1);
  }
  static std::string evidence_twice(const EventTime& t) {
    return "a second Evidence event at clock " + std::to_string(t.wall_ns) + ":" + std::to_string(t.counter) + ":" +
           t.origin;
  }
  std::vector<Entry> adds_;  // every Add, ascending ids
  std::vector<std::string> origins_;
  std::set<std::pair<std::uint32_t, RecordId>> identities_;
  std::set<EventTime> evidence_;
};

}  // namespace detail

/// The bytes of one journal and the walk over them. Reading never modifies the file; a verdict, not an
/// exception, says what is wrong with the bytes.
template <FileSystem FS = PosixFileSystem>
class BasicJournalReader {
 public:
  /// Reads the regular file at `path` (as large as it was when opened). Throws JournalError when it cannot be
  /// read: missing, not a regular file (a directory, a device), an I/O error; InvalidArgument for a path with a
  /// NUL byte.
  explicit BasicJournalReader(const std::string& path, FS fs = {})
      : path_(path), bytes_(detail::File<FS>::open_read(path, fs).read_all()) {}
  /// Bytes that are in memory already, named `name` in messages.
  static BasicJournalReader of_bytes(std::vector<unsigned char> bytes, std::string name) {
    return BasicJournalReader(std::move(name), std::move(bytes));
  }

  const std::string& path() const { return path_; }
  std::span<const unsigned char> bytes() const { return bytes_; }
  HeaderDecode header() const { return decode_header(bytes_); }

  /// Walks the journal: the header (against `expected` when given: dimension, layout, metric, similarity and
  /// origin must match), then every frame with the codec's rules and the history's, calling `visit(event)` for
  /// each valid one in order. Stops at the first problem, which the verdict names; what follows the last valid
  /// frame at the very end (a torn or damaged tail) is described in `tail`, not visited. An exception from
  /// `visit` stops the walk as a refusal at that frame. `up_to` limits the walk to a prefix (a writer's end).
  template <class Visit>
  JournalLoad read(const std::optional<JournalFormat>& expected, Visit&& visit,
                   std::optional<std::uint64_t> up_to = std::nullopt) const {
    using V = JournalVerdict::Kind;
    JournalLoad r;
    const std::span<const unsigned char> all(bytes_.data(),
                                             up_to ? std::min<std::size_t>(*up_to, bytes_.size()) : bytes_.size());
    const HeaderDecode h = decode_header(all);
    r.version = h.version;
    if (!h.format) {
      r.verdict = h.refusal;
      return r;
    }
    r.written = *h.format;
    r.header_bytes = r.valid_bytes = h.bytes;
    if (expected) {
      if (std::string why = detail::format_mismatch(*h.format, *expected); !why.empty()) {
        r.verdict = {V::Refused, 0, std::move(why)};
        return r;
      }
    }
    detail::HistoryCheck history;
    std::vector<float> values;
    std::size_t off = h.bytes;
    while (off < all.size()) {
      FrameDecode d = decode_frame(all.subspan(off), h.format->dimension, h.version, values);
      if (d.status == V::Ok) {
        d.event.offset = off;
        std::string why = history.apply(d.event);
        if (why.empty()) {
          try {
            visit(static_cast<const JournalEvent&>(d.event));
          } catch (const std::bad_alloc&) {
            throw;
          } catch (const std::exception& ex) {
            why = std::string("the record cannot be applied: ") + ex.what();
          }
        }
        if (!why.empty()) {
          r.verdict = {V::Refused, off, std::move(why)};
          return r;
        }
        count(r, d.event);
        off += d.bytes;
        r.valid_bytes = off;
        continue;
      }
      r.verdict = {d.status, off, std::move(d.reason)};
      if (d.status != V::Refused) {
        r.tail.kind = d.status == V::Torn ? JournalTail::Kind::Torn : JournalTail::Kind::Damaged;
        r.tail.offset = off;
        r.tail.bytes = all.size() - off;
        if (d.status == V::Damaged && d.decoded) {
          r.tail.event = d.event.kind;
          r.tail.id = d.event.id;
          if (d.event.kind != JournalEvent::Kind::Evidence) r.tail.label = d.event.label;
        }
      }
      return r;
    }
    return r;
  }
  JournalLoad read(const std::optional<JournalFormat>& expected = std::nullopt) const {
    return read(expected, [](const JournalEvent&) {});
  }

  /// Complete frames from `offset` on whose payload CRC fails, as long as their lengths can be trusted (verify
  /// counts every one past the first).
  std::size_t damaged_frames_from(std::uint64_t offset, std::size_t dimension) const {
    namespace L = journal_layout;
    std::size_t n = 0;
    for (std::size_t off = offset; off + 8 <= bytes_.size();) {
      const unsigned char* f = bytes_.data() + off;
      const std::uint32_t len = detail::get_u32(f);
      if (crc32(f, 4) != detail::get_u32(f + 4) || len < L::kMinPayloadBytes || len > L::max_payload_bytes(dimension) ||
          bytes_.size() - off < len + L::kFrameOverhead)
        break;
      n += crc32(f + 8, len) != detail::get_u32(f + 8 + len);
      off += len + L::kFrameOverhead;
    }
    return n;
  }

 private:
  BasicJournalReader(std::string name, std::vector<unsigned char> bytes)
      : path_(std::move(name)), bytes_(std::move(bytes)) {}

  static void count(JournalLoad& r, const JournalEvent& e) {
    using K = JournalEvent::Kind;
    ++r.frames;
    r.adds += e.kind == K::Add;
    r.relabels += e.kind == K::Relabel;
    r.removes += e.kind == K::Remove;
    r.evidence += e.kind == K::Evidence;
    if (e.kind != K::ReserveIds) r.latest = std::max(r.latest, e.time);
  }

  std::string path_;
  std::vector<unsigned char> bytes_;
};

using JournalReader = BasicJournalReader<>;

/// The header of the journal at `path` (no frame is read; the file is not modified). Throws JournalError for a
/// file whose header the reader refuses.
template <FileSystem FS = PosixFileSystem>
JournalFormat read_journal_format(const std::string& path, FS fs = {}) {
  const HeaderDecode h = BasicJournalReader<FS>(path, fs).header();
  if (!h.format) throw JournalError(path, h.refusal);
  return *h.format;
}

/// Reads the journal at `path`, checks its header against `expected` and calls `visit` for every valid frame in
/// order (BasicJournalReader::read). A torn or damaged tail is reported in the result; a refusal throws
/// JournalError with the verdict. The file is not modified.
template <FileSystem FS = PosixFileSystem, class Visit>
JournalLoad scan_journal(const std::string& path, const JournalFormat& expected, Visit&& visit, FS fs = {}) {
  JournalLoad r = BasicJournalReader<FS>(path, fs).read(expected, std::forward<Visit>(visit));
  if (r.verdict.kind == JournalVerdict::Kind::Refused) throw JournalError(path, r.verdict);
  return r;
}

}  // namespace feeler
