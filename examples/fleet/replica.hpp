// One robot's share of the fleet's memory: its journal (a PersistentMemory journal, format 2, origin = the robot)
// holds what it learned and what it merged from its peers, with MemoryMerge's semantics (paper II.D; docs/fleet.md).
//
// Identity is (origin, origin_id). Each event is journalled once: a redelivered or repeated event (same record,
// same clock) changes nothing, so merging is idempotent, and the label is the latest event's by hybrid logical
// clock, so the order of arrival does not matter. The file stays one PersistentMemory replays in file order:
// a relabel that arrives before its record waits (in memory) for the record's Add, and a relabel older than the
// record's label is followed by a copy of the winning event (same clock: MemoryMerge counts it once), so the
// last label event in the file is the winner. Removals are not shared: a record forgotten in this journal (by
// feeler_memory forget) stays forgotten here, and its later events are ignored. Not thread-safe: one writer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <feeler/memory/journal.hpp>
#include <feeler/memory/memory.hpp>
#include <feeler/memory/merge.hpp>
#include <feeler/memory/persistent_memory.hpp>

#include "fleet_message.hpp"

namespace feeler::fleet {

using Identity = std::pair<std::string, RecordId>;

class Replica {
 public:
  using MemoryType = Memory<>;
  /// Forgotten: the record was removed from this journal (feeler_memory forget): its later events are ignored.
  enum class Merged { Applied, Duplicate, Pending, Refused, Forgotten };
  struct MergeResult {
    Merged what = Merged::Applied;
    std::string why{};  ///< Refused: the reason
  };

  /// Opens (creating it when absent) the journal of robot `origin` at `path` for descriptors of `layout`. It
  /// is first opened as a PersistentMemory: that sets a torn tail aside and refuses a journal of another robot
  /// or layout, and proves the file replays. Then it is locked for this writer.
  Replica(const std::string& path, const std::string& origin, const DescriptorLayout& layout)
      : path_(path), origin_(origin), memory_(MemoryType::Settings{.layout = layout}) {
    {
      PersistentMemory<> pm = PersistentMemory<>::open(path, {.memory = {.layout = layout}, .origin = origin});
      FEELER_CHECK(pm.write_failure().empty(), "fleet::Replica", "journal '" + path + "': " + pm.write_failure());
    }
    lock_ = detail::WriterLock<>::acquire(path);
    format_ = read_journal_format(path);
    fingerprint_ = format_fingerprint(format_);
    detail::MemoryAccess::hold_fits(memory_);
    const JournalLoad load = scan_journal(path, format_, [this](const JournalEvent& e) { replay(e); });
    detail::MemoryAccess::release_fits(memory_);
    FEELER_CHECK(load.tail.kind == JournalTail::Kind::None, "fleet::Replica",
                 "journal '" + path + "' changed while it was opened");
    writer_.emplace(detail::File<>::open_existing(path), load.valid_bytes, format_.dimension, JournalWriterSettings{});
  }

  const std::string& origin() const { return origin_; }
  const std::string& path() const { return path_; }
  const JournalFormat& format() const { return format_; }
  std::uint32_t fingerprint() const { return fingerprint_; }
  const MemoryType& memory() const { return memory_; }
  /// Label events of records whose Add has not arrived yet (kept in memory only: the broker's retained copy
  /// brings them back after a crash).
  std::size_t pending() const {
    std::size_t n = 0;
    for (const auto& [id, r] : records_) n += r.pending.size();
    return n;
  }
  std::optional<Identity> identity_of(RecordId local) const {
    const auto it = locals_.find(local);
    return it == locals_.end() ? std::nullopt : std::optional<Identity>(it->second);
  }
  /// This robot's own events (its author), per record, in the order it made them: what it publishes.
  const std::map<Identity, std::vector<FleetEvent>>& authored() const { return authored_; }

  /// A record this robot learned: journalled and synced before it returns (the local acknowledgement).
  FleetEvent learn(std::span<const float> descriptor, Label label, double timestamp_s) {
    detail::MemoryAccess::check_new(memory_, descriptor, label, timestamp_s, Source::Probe, "fleet::Replica::learn");
    const RecordId local = next_id_;
    const FleetEvent e{.kind = JournalEvent::Kind::Add,
                       .label = label,
                       .timestamp_s = timestamp_s,
                       .origin = origin_,
                       .origin_id = local,
                       .time = tick(timestamp_s),
                       .descriptor = {descriptor.begin(), descriptor.end()}};
    const JournalEvent j = e.journal_event(local);
    writer_->append(j);
    apply_add(e, local);
    return e;
  }

  /// A correction of record `local` (this robot's or a peer's), journalled and synced before it returns.
  FleetEvent correct(RecordId local, Label label, double timestamp_s, Source source = Source::Stuck) {
    const auto id = identity_of(local);
    FEELER_CHECK(id.has_value(), "fleet::Replica::correct", "no record with local id " + std::to_string(local));
    FEELER_CHECK(is_record_label(label) && is_valid(source), "fleet::Replica::correct", "invalid label or source");
    const FleetEvent e{.kind = JournalEvent::Kind::Relabel,
                       .label = label,
                       .source = source,
                       .timestamp_s = timestamp_s,
                       .origin = id->first,
                       .origin_id = id->second,
                       .time = tick(timestamp_s)};
    writer_->append(e.journal_event(local));
    apply_label(records_.at(*id), e);
    return e;
  }

  /// Merges a peer's event (see the file comment). Refuses this robot's own name (its journal is the truth for
  /// its own events) and an Add that disagrees with the one held (two robots with one name).
  MergeResult merge(const FleetEvent& e) {
    if (e.time.origin == origin_) return {Merged::Refused, "an event made under this robot's own name"};
    if (const std::string bad = invalid(e); !bad.empty()) return {Merged::Refused, bad};
    const Identity id{e.origin, e.origin_id};
    Record& r = records_[id];
    const auto same_clock = [&](const FleetEvent& p) { return p.time == e.time; };
    if (std::count(r.seen.begin(), r.seen.end(), e.time) ||
        std::any_of(r.pending.begin(), r.pending.end(), same_clock)) {
      if (e.kind == JournalEvent::Kind::Add && r.has_add && !same_add(r.add, e)) return {Merged::Refused, conflict(id)};
      return {Merged::Duplicate};
    }
    observe(e.time);
    if (r.removed) return {Merged::Forgotten};
    if (e.kind == JournalEvent::Kind::Relabel) {
      if (!r.has_add) {
        r.pending.push_back(e);
        return {Merged::Pending};
      }
      std::vector<FleetEvent> frames{e};
      if (!later(e, r.winner)) frames.push_back(reassert(r.winner));
      append(frames, r.local);
      apply_label(r, e);
      return {Merged::Applied};
    }
    if (r.has_add) return {Merged::Refused, conflict(id)};  // an Add of a held record with another clock
    std::vector<FleetEvent> frames{e};
    std::sort(r.pending.begin(), r.pending.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
    FleetEvent best = e;
    for (const FleetEvent& p : r.pending) {
      frames.push_back(p);
      if (later(p, best)) best = p;
    }
    if (frames.back().time != best.time) frames.push_back(reassert(best));
    const RecordId local = next_id_;
    append(frames, local);
    std::vector<FleetEvent> waiting = std::move(r.pending);
    r.pending.clear();
    apply_add(e, local);
    for (const FleetEvent& p : waiting) apply_label(records_.at(id), p);
    return {Merged::Applied};
  }

  /// MemoryMerge's canonical dump of the journal at `path` (read-only): equal dumps, equal memories.
  static std::string canonical_dump(const std::string& path) {
    MemoryMerge m;
    m.add_journal(path);
    return m.canonical_dump();
  }

 private:
  struct Record {
    RecordId local = 0;
    bool has_add = false;
    bool removed = false;  // forgotten here; removals are not shared
    FleetEvent add{};
    FleetEvent winner{};            // the label event that sets the label (without descriptor)
    std::vector<EventTime> seen{};  // clocks of its events in the journal
    std::vector<FleetEvent> pending{};
  };

  // MemoryMerge's order of label events: the later clock; at one clock, NotTraversable (the safe side).
  static bool later(const FleetEvent& a, const FleetEvent& b) {
    if (a.time != b.time) return b.time < a.time;
    return a.label == Label::NotTraversable && b.label == Label::Traversable;
  }
  static bool same_add(const FleetEvent& a, const FleetEvent& b) {
    return a.source == b.source && a.timestamp_s == b.timestamp_s && a.descriptor == b.descriptor;
  }
  // What the journal would refuse to hold, checked before anything is written.
  std::string invalid(const FleetEvent& e) const {
    if (e.kind != JournalEvent::Kind::Add && e.kind != JournalEvent::Kind::Relabel)
      return "only adds and relabels merge";
    if (e.origin.empty() || e.origin.size() > detail::kMaxOriginBytes || e.time.origin.empty() ||
        e.time.origin.size() > detail::kMaxOriginBytes)
      return "an origin must be 1 to 255 bytes";
    if (e.kind == JournalEvent::Kind::Relabel)
      return is_record_label(e.label) && is_valid(e.source) && !std::isnan(e.timestamp_s) && e.descriptor.empty()
                 ? ""
                 : "an invalid relabel";
    try {
      detail::MemoryAccess::check_new(memory_, e.descriptor, e.label, e.timestamp_s, e.source, "fleet::Replica::merge");
    } catch (const InvalidArgument& x) {
      return x.what();
    }
    return {};
  }
  static std::string conflict(const Identity& id) {
    return "record (" + id.first + ", " + std::to_string(id.second) + ") arrived with another Add than the one held";
  }
  static FleetEvent reassert(const FleetEvent& w) {
    return {.kind = JournalEvent::Kind::Relabel,
            .label = w.label,
            .source = w.source,
            .timestamp_s = w.timestamp_s,
            .origin = w.origin,
            .origin_id = w.origin_id,
            .time = w.time};
  }

  void append(const std::vector<FleetEvent>& frames, RecordId local) {
    std::vector<JournalEvent> events;
    for (const FleetEvent& f : frames) events.push_back(f.journal_event(local));
    writer_->append(events);
  }

  void apply_add(const FleetEvent& e, RecordId local) {
    Record& r = records_[{e.origin, e.origin_id}];
    r.local = local;
    r.has_add = true;
    r.add = e;
    r.winner = reassert(e);
    r.seen.push_back(e.time);
    locals_[local] = {e.origin, e.origin_id};
    next_id_ = std::max(next_id_, local + 1);
    detail::MemoryAccess::restore(memory_, Provenance{local, e.timestamp_s, e.source, e.relabels}, e.descriptor,
                                  e.label);
    note_authored(e);
  }

  void apply_label(Record& r, const FleetEvent& e) {
    if (std::count(r.seen.begin(), r.seen.end(), e.time) == 0) r.seen.push_back(e.time);
    note_authored(e);
    if (!later(e, r.winner)) return;
    r.winner = reassert(e);
    memory_.relabel(r.local, e.label, e.timestamp_s, e.source);
  }

  void note_authored(const FleetEvent& e) {
    if (e.time.origin != origin_) return;
    auto& list = authored_[{e.origin, e.origin_id}];
    if (std::none_of(list.begin(), list.end(), [&](const FleetEvent& x) { return x.time == e.time; }))
      list.push_back(e);
  }

  void replay(const JournalEvent& j) {
    observe(j.time);
    if (j.kind == JournalEvent::Kind::ReserveIds) {
      next_id_ = std::max(next_id_, j.id);
      return;
    }
    const FleetEvent e = FleetEvent::of(j);
    if (j.kind == JournalEvent::Kind::Remove) {  // PersistentMemory checked that it names a live record
      records_.at({e.origin, e.origin_id}).removed = true;
      locals_.erase(j.id);
      memory_.remove(j.id);
      return;
    }
    if (j.kind == JournalEvent::Kind::Add) return apply_add(e, j.id);
    apply_label(records_.at({e.origin, e.origin_id}), e);
  }

  // The hybrid logical clock: as PersistentMemory's, and it never runs behind an event it has seen, so a
  // correction made after seeing a peer's label is later than that label.
  EventTime tick(double timestamp_s) {
    const std::int64_t now = detail::to_wall_ns(timestamp_s);
    if (now > clock_.wall_ns) {
      clock_.wall_ns = now;
      clock_.counter = 0;
    } else if (++clock_.counter == 0) {
      ++clock_.wall_ns;
    }
    return {clock_.wall_ns, clock_.counter, origin_};
  }
  void observe(const EventTime& t) {
    if (t.wall_ns > clock_.wall_ns || (t.wall_ns == clock_.wall_ns && t.counter > clock_.counter))
      clock_ = {t.wall_ns, t.counter, {}};
  }

  std::string path_;
  std::string origin_;
  MemoryType memory_;
  detail::WriterLock<> lock_;  // before the writer: released after its last sync
  std::optional<JournalWriter> writer_;
  JournalFormat format_;
  std::uint32_t fingerprint_ = 0;
  std::map<Identity, Record> records_;
  std::map<RecordId, Identity> locals_;
  std::map<Identity, std::vector<FleetEvent>> authored_;
  RecordId next_id_ = 1;
  EventTime clock_{};
};

}  // namespace feeler::fleet
