// Merging the journals of several memories (robots) into one canonical set of records (paper II.D persistence,
// shared experience). This comment states the semantics; tests/memory_tool/merge_properties.cpp checks them on
// seeded random histories against a brute-force oracle.
//
// - Identity. A record is (origin, origin_id): the robot that first learned it and its id there. Local ids
//   are the file's business and are not part of the merge. The same identity arriving several times (the
//   same journal twice, a record that reached a robot through another merge, a redelivered frame, a compacted
//   copy of it) is one record.
// - Latest by clock. A record's current label is the label of its latest Add or Relabel event by hybrid logical
//   clock (EventTime: wall ns, counter, origin: a total order).
// - Ties. Two label events at the same clock with different labels (only a damaged or hand-made input does
//   that) resolve to NotTraversable, the safe side.
// - Removals. A Remove is a tombstone with its own clock: the record is removed when its latest Remove is later
//   than its latest label event, and live again when a relabel is later than every removal.
// - The Add's part. Descriptor, source and timestamp_s are the record's (the Add's); two Adds of one identity
//   that disagree are a conflict: refused by default (InvalidArgument naming the record), or resolved to the
//   smaller one (by source, timestamp bits, descriptor bits) with Settings::on_conflict = KeepSmallest
//   (conflicts() lists them).
// - Relabel count. The most corrections any one input knew of: within one history, the count its Add carries
//   plus the distinct Relabel events later than that Add; across histories, the maximum (informational, a
//   lower bound when robots corrected a record concurrently; the label is what merges).
// - Evidence. An Evidence event is kept once per (origin, clock): its clock reading names it (the origin is
//   the clock's); two that disagree under one reading are a conflict like two Adds. The record it names is
//   written under that record's id in the output, or dropped from it when the output holds no such record.
// - Algebra. Every part of the state is a join (maximum, minimum or union) over its events, so merging is
//   idempotent, commutative and associative, and independent of the order of events inside a history: what
//   an at-least-once transport (the fleet's MQTT at QoS 1) needs.
// - Merge before compacting. Compaction drops removed records with their tombstones, so a compacted journal can
//   no longer tell a merge that a record was removed: merging it with an older copy that still holds the record
//   brings the record back. Merge first, or compact only the merged result.
// canonical_dump() is the byte-exact text of the state (sorted by origin, then origin_id; then the evidence by
// clock) that the tests compare. write_journal() writes the state as a format 3 journal that PersistentMemory
// opens (temp file, fsync, rename): reading it back gives the same canonical dump, so merged files merge on.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/persistence/codec.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/journal_error.hpp"
#include "feeler/persistence/reader.hpp"
#include "feeler/persistence/writer.hpp"
#include "feeler/persistence/writer_lock.hpp"

namespace feeler {

/// One record of a merge, as of every event seen.
struct MergedRecord {
  std::string origin;      ///< the robot that first learned it
  RecordId origin_id = 0;  ///< its id there
  Label label = Label::NotTraversable;
  EventTime label_time{};                   ///< the clock of the label event that set `label`
  std::optional<EventTime> removed_time{};  ///< the latest Remove, if any
  Source source = Source::Probe;            ///< of the Add
  double timestamp_s = 0.0;                 ///< of the Add (the caller's clock)
  std::uint32_t relabels = 0;
  std::vector<float> descriptor{};  ///< empty when no Add of it was seen (only a truncated history does that)
  bool has_add = false;
  RecordId local_id = 0;  ///< the smallest local id an Add of it had in an input (informational, not merged state)

  bool removed() const { return removed_time && label_time < *removed_time; }
  /// The clock of the event that decided its state (the Remove when removed, else the label event).
  const EventTime& latest() const { return removed() ? *removed_time : label_time; }
  /// The journal's Add event of this record under local id `id`, carrying its current label.
  JournalEvent add_event(RecordId id) const {
    return JournalEvent{.kind = JournalEvent::Kind::Add,
                        .id = id,
                        .label = label,
                        .source = source,
                        .relabels = relabels,
                        .timestamp_s = timestamp_s,
                        .origin = origin,
                        .origin_id = origin_id,
                        .time = label_time,
                        .descriptor = descriptor};
  }
};

/// Merges event histories (journals) into one canonical state; see the file comment for the semantics.
class MemoryMerge {
 public:
  struct Settings {
    enum class OnConflict : unsigned char {
      Refuse,        ///< two Adds of one record that disagree throw InvalidArgument naming it
      KeepSmallest,  ///< keep the smaller (by source, timestamp bits, descriptor bits); listed in conflicts()
    };
    OnConflict on_conflict = OnConflict::Refuse;
    void validate() const {
      FEELER_CHECK(on_conflict == OnConflict::Refuse || on_conflict == OnConflict::KeepSmallest, "MemoryMerge",
                   "on_conflict must be Refuse or KeepSmallest");
    }
  };
  using Identity = std::pair<std::string, RecordId>;

  MemoryMerge() : MemoryMerge(Settings{}) {}
  explicit MemoryMerge(const Settings& s) : s_(s) { s.validate(); }

  /// Adds every valid frame of the journal at `path` (read-only), through the journal reader: a torn or damaged
  /// tail is not read (the returned load report says what it is, with the reader's verdict); a file the reader
  /// refuses throws JournalError with that verdict. A journal of another dimension, layout, metric or
  /// similarity than the inputs so far throws naming both. (A damaged final frame's safe reading, which a replay
  /// into a memory applies, is not merged: the tool warns about the tail.)
  JournalLoad add_journal(const std::string& path) {
    const JournalReader reader(path);
    const HeaderDecode head = reader.header();
    if (!head.format) throw JournalError(path, head.refusal);
    const JournalFormat& f = *head.format;
    MemoryMerge h(s_);
    h.adopt_format(f, path);
    HistoryCounts counts;
    const JournalLoad load = reader.read(f, [&](const JournalEvent& e) { h.accumulate(e, f.origin, counts); });
    if (load.verdict.kind == JournalVerdict::Kind::Refused) throw JournalError(path, load.verdict);
    h.finish(counts);
    join(h);
    return load;
  }

  /// Adds one history: the events of a journal written with `format` (in any order; duplicates are harmless).
  /// `name` names it in errors. Every event must meet the journal's rules for one event (event_problem: names,
  /// the clock's range, ids, values; an Add holds `format.dimension` values), else InvalidArgument names it and
  /// nothing changes.
  void add_history(const JournalFormat& format, std::span<const JournalEvent> events, const std::string& name = "") {
    for (std::size_t i = 0; i < events.size(); ++i)
      if (const std::string p = event_problem(events[i], format.dimension); !p.empty())
        throw InvalidArgument("MemoryMerge: event " + std::to_string(i) + (name.empty() ? "" : " of '" + name + "'") +
                              ": " + p);
    MemoryMerge h(s_);
    h.adopt_format(format, name);
    HistoryCounts counts;
    for (const JournalEvent& e : events) h.accumulate(e, format.origin, counts);
    h.finish(counts);
    join(h);
  }

  /// Joins another merge into this one (the same as adding its inputs here).
  void join(const MemoryMerge& other) {
    if (!other.format_) return;
    adopt_format(*other.format_, other.format_name_);
    if (s_.on_conflict == Settings::OnConflict::Refuse) {  // refuse before changing anything
      for (const auto& [key, r] : other.records_) {
        const auto it = records_.find(key);
        if (it != records_.end() && it->second.has_add && r.has_add) check_agree(it->second, r);
      }
    }
    for (const auto& [key, r] : other.records_) {
      auto [it, fresh] = records_.try_emplace(key, r);
      if (!fresh) combine(it->second, r);
    }
    if (s_.on_conflict == Settings::OnConflict::Refuse) {
      for (const auto& [key, e] : other.evidence_) {
        const auto it = evidence_.find(key);
        if (it != evidence_.end()) check_agree(it->second, e);
      }
    }
    for (const auto& [key, e] : other.evidence_) {
      auto [it, fresh] = evidence_.try_emplace(key, e);
      if (!fresh) combine(it->second, e);
    }
    for (const auto& [origin, next] : other.next_ids_) next_ids_[origin] = std::max(next_ids_[origin], next);
    for (const Identity& c : other.conflicts_) note_conflict(c);
    for (const EventTime& t : other.evidence_conflicts_) {
      const auto at = std::lower_bound(evidence_conflicts_.begin(), evidence_conflicts_.end(), t);
      if (at == evidence_conflicts_.end() || *at != t) evidence_conflicts_.insert(at, t);
    }
  }

  bool empty() const { return records_.empty(); }
  std::size_t size() const { return records_.size(); }
  /// The format of the inputs (the first input's settings texts and origin); nullopt before any input.
  const std::optional<JournalFormat>& format() const { return format_; }
  /// Records by identity, in canonical order.
  const std::map<Identity, MergedRecord>& records() const { return records_; }
  /// Records whose Adds disagreed (with OnConflict::KeepSmallest), sorted.
  const std::vector<Identity>& conflicts() const { return conflicts_; }
  /// The next local id each robot's inputs would hand out (their ReserveIds and ids), by header origin.
  const std::map<std::string, RecordId>& next_ids() const { return next_ids_; }

  /// One Evidence event of a merge, and the identity of the record it names (empty without one).
  struct MergedEvidence {
    Evidence evidence;
    Identity record{};
  };
  /// The evidence by clock reading (whose origin is the robot that made it), in canonical order.
  const std::map<EventTime, MergedEvidence>& evidence() const { return evidence_; }
  /// Clock readings under which two different Evidence events arrived (with OnConflict::KeepSmallest), sorted.
  const std::vector<EventTime>& evidence_conflicts() const { return evidence_conflicts_; }

  /// Byte-exact text of the state: one line per record in (origin, origin_id) order, with its label, removed
  /// flag, latest event clock, label clock, source, timestamp bits, relabel count and descriptor bits.
  std::string canonical_dump() const {
    std::string out;
    for (const auto& [key, r] : records_) {
      out += escape(r.origin) + ' ' + std::to_string(r.origin_id) + ' ' + (r.label == Label::Traversable ? "T" : "N") +
             ' ' + (r.removed() ? "removed" : "live") + ' ' + clock(r.latest()) + ' ' + clock(r.label_time) + ' ' +
             std::to_string(static_cast<unsigned>(r.source)) + ' ' + hex(bits(r.timestamp_s)) + ' ' +
             std::to_string(r.relabels) + ' ';
      if (!r.has_add) out += '-';
      for (float v : r.descriptor) out += hex(bits(v));
      out += '\n';
    }
    for (const auto& [t, m] : evidence_) {
      const Evidence& e = m.evidence;
      out += "evidence " + clock(t) + ' ' +
             (e.record ? escape(m.record.first) + ' ' + std::to_string(m.record.second) : std::string("- -")) + ' ' +
             escape(e.context.origin) + ' ' + escape(e.context.place) + ' ' +
             std::to_string(static_cast<unsigned>(e.predicted)) + ' ' + hex(bits(e.confidence)) + ' ' +
             hex(bits(e.novelty)) + ' ' + (e.would_act_from_memory ? "act" : "probe") + ' ' +
             std::to_string(static_cast<unsigned>(e.outcome)) + ' ' + std::to_string(static_cast<unsigned>(e.source)) +
             '\n';
    }
    return out;
  }

  /// What write_journal wrote.
  struct Written {
    std::size_t records = 0;   ///< Add frames (live and removed records)
    std::size_t removed = 0;   ///< of which followed by their Remove
    std::size_t skipped = 0;   ///< records without an Add (no descriptor to write)
    std::size_t evidence = 0;  ///< Evidence events
    RecordId next_id = 1;
    std::string directory_error{};  ///< the rename happened but the directory sync failed: it may not last
  };

  /// The journal frames of the state for a memory of robot `origin`: a ReserveIds, then per record one Add
  /// (current label, its clock, the relabel count), followed by a Remove for a removed record, then the
  /// evidence by clock. Records of `origin` keep their ids as local ids; the others get ids above every id
  /// `origin` has handed out, in canonical order. Descriptor views point into this merge.
  std::vector<JournalEvent> journal_events(const std::string& origin, Written* report = nullptr) const {
    FEELER_CHECK(format_.has_value(), "MemoryMerge::journal_events", "nothing was merged");
    FEELER_CHECK(detail::name_fits(origin), "MemoryMerge::journal_events", "origin must be 1 to 255 bytes");
    Written w;
    RecordId next = 1;
    if (const auto it = next_ids_.find(origin); it != next_ids_.end()) next = std::max(next, it->second);
    for (const auto& [key, r] : records_)
      if (r.origin == origin && r.has_add) next = std::max(next, r.origin_id + 1);
    std::vector<const MergedRecord*> order;
    for (const auto& [key, r] : records_)
      if (r.has_add && r.origin == origin) order.push_back(&r);
    for (const auto& [key, r] : records_)
      if (r.has_add && r.origin != origin) order.push_back(&r);
    std::vector<JournalEvent> events;
    events.reserve(order.size() + evidence_.size() + 1);
    events.push_back(JournalEvent{.kind = JournalEvent::Kind::ReserveIds});
    std::map<Identity, RecordId> local;
    for (const MergedRecord* r : order) {
      const RecordId id = r->origin == origin ? r->origin_id : next++;
      FEELER_CHECK(next < kLastRecordId, "MemoryMerge::journal_events", "record ids are exhausted");
      local[{r->origin, r->origin_id}] = id;
      events.push_back(r->add_event(id));
      ++w.records;
      if (r->removed()) {
        events.push_back(JournalEvent{.kind = JournalEvent::Kind::Remove,
                                      .id = id,
                                      .timestamp_s = r->timestamp_s,
                                      .origin = r->origin,
                                      .origin_id = r->origin_id,
                                      .time = *r->removed_time});
        ++w.removed;
      }
    }
    for (const auto& [t, m] : evidence_) {
      Evidence e = m.evidence;
      const auto it = e.record ? local.find(m.record) : local.end();
      if (it == local.end()) e.record.reset();
      events.push_back(evidence_event(e, e.record ? m.record.first : std::string(), e.record ? m.record.second : 0));
      if (e.record) events.back().id = it->second;
      ++w.evidence;
    }
    w.skipped = records_.size() - order.size();
    w.next_id = next;
    events.front().id = next;
    if (report) *report = w;
    return events;
  }

  /// Writes the state to `path` as the journal of robot `origin` (journal_events), atomically: a new temp file
  /// beside it, fsync, rename, directory fsync, under `path`'s writer lock (refused while a robot has it open).
  /// The header is the inputs' format with that origin. Throws JournalError (and leaves `path` as it was) when
  /// the file cannot be written.
  Written write_journal(const std::string& path, const std::string& origin) const {
    Written w;
    const std::vector<JournalEvent> events = journal_events(origin, &w);
    JournalFormat f = *format_;
    f.origin = origin;
    const JournalLock lock = JournalLock::acquire(path);
    auto r = JournalWriter::write_atomically(path, f, events);
    w.directory_error = r.directory_error;
    return w;
  }

 private:
  // Within one history: the relabels its Adds carry (with their clocks) and its distinct Relabel clocks.
  struct Counts {
    std::vector<std::pair<EventTime, std::uint32_t>> adds;
    std::vector<EventTime> relabels;
  };
  using HistoryCounts = std::map<Identity, Counts>;

  static bool later_label(const EventTime& ta, Label la, const EventTime& tb, Label lb) {
    if (ta != tb) return tb < ta;
    return la == Label::NotTraversable && lb == Label::Traversable;
  }

  // The Add's part of a record, ordered for KeepSmallest; equal when the Adds agree.
  static int compare_add(const MergedRecord& a, const MergedRecord& b) {
    if (a.source != b.source) return a.source < b.source ? -1 : 1;
    if (bits(a.timestamp_s) != bits(b.timestamp_s)) return bits(a.timestamp_s) < bits(b.timestamp_s) ? -1 : 1;
    if (a.descriptor.size() != b.descriptor.size()) return a.descriptor.size() < b.descriptor.size() ? -1 : 1;
    for (std::size_t i = 0; i < a.descriptor.size(); ++i)
      if (bits(a.descriptor[i]) != bits(b.descriptor[i])) return bits(a.descriptor[i]) < bits(b.descriptor[i]) ? -1 : 1;
    return 0;
  }

  void adopt_format(const JournalFormat& f, const std::string& name) {
    detail::check_format(f);
    if (!format_) {
      format_ = f;
      format_name_ = name;
      return;
    }
    const auto refuse = [&](const char* what, const std::string& mine, const std::string& theirs) {
      throw JournalError("cannot merge '" + name + "' with '" + format_name_ + "': " + what + " '" + theirs +
                         "' against '" + mine + "'");
    };
    if (f.dimension != format_->dimension || f.layout != format_->layout)
      refuse("descriptors of layout", format_->layout, f.layout);
    if (f.metric != format_->metric) refuse("records for metric", format_->metric, f.metric);
    if (f.similarity != format_->similarity) refuse("records for similarity", format_->similarity, f.similarity);
  }

  void accumulate(const JournalEvent& e, const std::string& history_origin, HistoryCounts& counts) {
    RecordId& next = next_ids_[history_origin];
    if (e.kind == JournalEvent::Kind::ReserveIds) {
      next = std::max(next, e.id);
      return;
    }
    if (e.kind == JournalEvent::Kind::Evidence) {
      MergedEvidence m{evidence_of(e)};
      if (m.evidence.record) m.record = {e.origin, e.origin_id};
      auto [it, fresh] = evidence_.try_emplace(e.time, m);
      if (!fresh) combine(it->second, m);
      return;
    }
    next = std::max(next, e.id + 1);
    const Identity key{e.origin, e.origin_id};
    MergedRecord r;
    r.origin = e.origin;
    r.origin_id = e.origin_id;
    Counts& c = counts[key];
    switch (e.kind) {
      case JournalEvent::Kind::Add:
        FEELER_CHECK(e.descriptor.size() == format_->dimension, "MemoryMerge",
                     "an Add of record (" + e.origin + ", " + std::to_string(e.origin_id) + ") holds " +
                         std::to_string(e.descriptor.size()) + " values, the format " +
                         std::to_string(format_->dimension));
        r.has_add = true;
        r.descriptor.assign(e.descriptor.begin(), e.descriptor.end());
        r.source = e.source;
        r.timestamp_s = e.timestamp_s;
        r.local_id = e.id;
        r.label = e.label;
        r.label_time = e.time;
        c.adds.emplace_back(e.time, e.relabels);
        break;
      case JournalEvent::Kind::Relabel:
        r.label = e.label;
        r.label_time = e.time;
        c.relabels.push_back(e.time);
        break;
      case JournalEvent::Kind::Remove:
        // no label event: the lowest clock, so any label event wins the comparison
        r.label_time = EventTime{std::numeric_limits<std::int64_t>::min(), 0, {}};
        r.removed_time = e.time;
        break;
      case JournalEvent::Kind::ReserveIds:
      case JournalEvent::Kind::Evidence:
        break;
    }
    auto [it, fresh] = records_.try_emplace(key, std::move(r));
    if (!fresh) combine(it->second, r);
  }

  void finish(HistoryCounts& counts) {
    for (auto& [key, c] : counts) {
      std::sort(c.relabels.begin(), c.relabels.end());
      c.relabels.erase(std::unique(c.relabels.begin(), c.relabels.end()), c.relabels.end());
      std::size_t n = c.adds.empty() ? c.relabels.size() : 0;
      for (const auto& [t, carried] : c.adds) {
        const auto later =
            static_cast<std::size_t>(c.relabels.end() - std::upper_bound(c.relabels.begin(), c.relabels.end(), t));
        n = std::max(n, static_cast<std::size_t>(carried) + later);
      }
      records_.at(key).relabels = static_cast<std::uint32_t>(std::min<std::size_t>(n, UINT32_MAX));
    }
  }

  void combine(MergedRecord& a, const MergedRecord& b) {
    if (later_label(b.label_time, b.label, a.label_time, a.label)) {
      a.label = b.label;
      a.label_time = b.label_time;
    }
    if (b.removed_time && (!a.removed_time || *a.removed_time < *b.removed_time)) a.removed_time = b.removed_time;
    a.relabels = std::max(a.relabels, b.relabels);
    if (b.has_add) {
      if (!a.has_add) {
        a.has_add = true;
        a.descriptor = b.descriptor;
        a.source = b.source;
        a.timestamp_s = b.timestamp_s;
        a.local_id = b.local_id;
      } else {
        a.local_id = std::min(a.local_id, b.local_id);
        const int c = compare_add(a, b);
        if (c != 0) {
          check_agree(a, b);
          note_conflict({a.origin, a.origin_id});
          if (c > 0) {
            a.descriptor = b.descriptor;
            a.source = b.source;
            a.timestamp_s = b.timestamp_s;
          }
        }
      }
    }
  }

  void check_agree(const MergedRecord& a, const MergedRecord& b) const {
    FEELER_CHECK(s_.on_conflict == Settings::OnConflict::KeepSmallest || compare_add(a, b) == 0, "MemoryMerge",
                 "record (" + a.origin + ", " + std::to_string(a.origin_id) +
                     ") has two different Adds (descriptor, source or timestamp)" +
                     (format_name_.empty() ? std::string() : " (merging into '" + format_name_ + "')") +
                     "; two robots with one name, or a damaged input");
  }

  static bool same(const MergedEvidence& a, const MergedEvidence& b) {
    return a.record == b.record && bits(a.evidence.confidence) == bits(b.evidence.confidence) &&
           bits(a.evidence.novelty) == bits(b.evidence.novelty) && a.evidence.context == b.evidence.context &&
           a.evidence.predicted == b.evidence.predicted && a.evidence.outcome == b.evidence.outcome &&
           a.evidence.source == b.evidence.source &&
           a.evidence.would_act_from_memory == b.evidence.would_act_from_memory &&
           a.evidence.record.has_value() == b.evidence.record.has_value();
  }
  // The smaller of two Evidence events under one clock reading, by their canonical fields.
  static bool smaller(const MergedEvidence& a, const MergedEvidence& b) {
    const auto key = [](const MergedEvidence& m) {
      const Evidence& e = m.evidence;
      return std::tuple(m.record, e.context, static_cast<unsigned>(e.predicted), bits(e.confidence), bits(e.novelty),
                        e.would_act_from_memory, static_cast<unsigned>(e.outcome), static_cast<unsigned>(e.source));
    };
    return key(a) < key(b);
  }
  void check_agree(const MergedEvidence& a, const MergedEvidence& b) const {
    FEELER_CHECK(s_.on_conflict == Settings::OnConflict::KeepSmallest || same(a, b), "MemoryMerge",
                 "two different Evidence events at clock " + clock(a.evidence.time) +
                     (format_name_.empty() ? std::string() : " (merging into '" + format_name_ + "')") +
                     "; two robots with one name, or a damaged input");
  }
  void combine(MergedEvidence& a, const MergedEvidence& b) {
    if (same(a, b)) return;
    check_agree(a, b);
    const auto at = std::lower_bound(evidence_conflicts_.begin(), evidence_conflicts_.end(), a.evidence.time);
    if (at == evidence_conflicts_.end() || *at != a.evidence.time) evidence_conflicts_.insert(at, a.evidence.time);
    if (smaller(b, a)) a = b;
  }

  void note_conflict(const Identity& k) {
    const auto it = std::lower_bound(conflicts_.begin(), conflicts_.end(), k);
    if (it == conflicts_.end() || *it != k) conflicts_.insert(it, k);
  }

  static std::uint64_t bits(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    return b;
  }
  static std::uint32_t bits(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    return b;
  }
  template <class U>
  static std::string hex(U v) {
    static constexpr char digits[] = "0123456789abcdef";
    std::string s(2 * sizeof(U), '0');
    for (std::size_t i = s.size(); i-- > 0; v = static_cast<U>(v >> 4)) s[i] = digits[v & 0xf];
    return s;
  }
  // Origins are any bytes: everything but [A-Za-z0-9_.-] as %XX, so the dump stays one token per field.
  static std::string escape(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
      if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
          c == '-')
        out += static_cast<char>(c);
      else
        out += '%' + hex(static_cast<unsigned char>(c));
    }
    return out.empty() ? "%" : out;
  }
  static std::string clock(const EventTime& t) {
    return std::to_string(t.wall_ns) + ':' + std::to_string(t.counter) + ':' + escape(t.origin);
  }

  Settings s_;
  std::optional<JournalFormat> format_;
  std::string format_name_;
  std::map<Identity, MergedRecord> records_;
  std::map<std::string, RecordId> next_ids_;
  std::vector<Identity> conflicts_;
  std::map<EventTime, MergedEvidence> evidence_;
  std::vector<EventTime> evidence_conflicts_;
};

}  // namespace feeler
