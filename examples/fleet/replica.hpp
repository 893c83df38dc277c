// One robot's share of the fleet's memory: its PersistentMemory journal (origin = the robot) holds what it learned
// and what it merged from its peers, with MemoryMerge's semantics (paper II.D; docs/fleet.md).
//
// Identity is (origin, origin_id). Each event is journalled once: a redelivered or repeated event (same record,
// same clock) changes nothing, so merging is idempotent, and the label is the latest event's by hybrid logical
// clock, so the order of arrival does not matter. The file stays one PersistentMemory replays in file order:
// a relabel that arrives before its record waits (in memory) for the record's Add, and a relabel older than the
// record's label is followed by a copy of the winning event (same clock: MemoryMerge counts it once), so the
// last label event in the file is the winner. Removals are not shared: a record forgotten in this journal (by
// feeler_memory forget) stays forgotten here, and its later events are ignored. Not thread-safe: one writer.
//
// A thin layer over PersistentMemory, which holds the journal's writer lock for the replica's whole life, ticks
// the one clock, checks every event as the journal's reader would and writes it before it is applied.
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

#include <feeler/memory/memory.hpp>
#include <feeler/persistence/codec.hpp>
#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>

#include "fleet_message.hpp"

namespace feeler::fleet {

using Identity = std::pair<std::string, RecordId>;

class Replica {
 public:
  using Persistent = PersistentMemory<>;
  using MemoryType = Persistent::MemoryType;
  /// Forgotten: the record was removed from this journal (feeler_memory forget): its later events are ignored.
  enum class Merged { Applied, Duplicate, Pending, Refused, Forgotten };
  struct MergeResult {
    Merged what = Merged::Applied;
    std::string why{};  ///< Refused: the reason
  };

  /// Opens (creating it when absent) the journal of robot `origin` at `path` for descriptors of `layout`, as a
  /// PersistentMemory: a torn tail is set aside, a journal of another robot or layout (or one the reader
  /// refuses) throws JournalError with the reader's verdict, and the writer lock is held until the replica is
  /// destroyed.
  Replica(const std::string& path, const std::string& origin, const DescriptorLayout& layout)
      : pm_(Persistent::open(path, {.memory = {.layout = layout}, .origin = origin})) {
    FEELER_CHECK(pm_.write_failure().empty(), "fleet::Replica", "journal '" + path + "': " + pm_.write_failure());
    fingerprint_ = format_fingerprint(pm_.format());
    pm_.read_events([this](const JournalEvent& e) { index(e); });
  }

  const std::string& origin() const { return pm_.origin(); }
  const std::string& path() const { return pm_.path(); }
  const JournalFormat& format() const { return pm_.format(); }
  std::uint32_t fingerprint() const { return fingerprint_; }
  const MemoryType& memory() const { return pm_.memory(); }
  const Persistent& journal() const { return pm_; }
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
    const AddResult a = pm_.add(descriptor, label, timestamp_s, Source::Probe);
    const RecordJournalInfo info = *pm_.journal_info(a.id);
    const FleetEvent e{.kind = JournalEvent::Kind::Add,
                       .label = label,
                       .timestamp_s = timestamp_s,
                       .origin = info.origin,
                       .origin_id = info.origin_id,
                       .time = info.label_time,
                       .descriptor = {descriptor.begin(), descriptor.end()}};
    note_add(e, a.id);
    return e;
  }

  /// A correction of record `local` (this robot's or a peer's), journalled and synced before it returns.
  FleetEvent correct(RecordId local, Label label, double timestamp_s, Source source = Source::Stuck) {
    const auto id = identity_of(local);
    FEELER_CHECK(id.has_value(), "fleet::Replica::correct", "no record with local id " + std::to_string(local));
    pm_.relabel(local, label, timestamp_s, source);
    const FleetEvent e{.kind = JournalEvent::Kind::Relabel,
                       .label = label,
                       .source = source,
                       .timestamp_s = timestamp_s,
                       .origin = id->first,
                       .origin_id = id->second,
                       .time = pm_.journal_info(local)->label_time};
    note_label(records_.at(*id), e);
    return e;
  }

  /// Merges a peer's event (see the file comment). Refuses this robot's own name (its journal is the truth for
  /// its own events), an event the journal could not hold, and an Add that disagrees with the one held (two
  /// robots with one name), before anything is written.
  MergeResult merge(const FleetEvent& e) {
    if (e.time.origin == origin()) return {Merged::Refused, "an event made under this robot's own name"};
    if (const std::string bad = invalid(e); !bad.empty()) return {Merged::Refused, bad};
    const Identity id{e.origin, e.origin_id};
    Record& r = records_[id];
    const auto same_clock = [&](const FleetEvent& p) { return p.time == e.time; };
    if (std::count(r.seen.begin(), r.seen.end(), e.time) ||
        std::any_of(r.pending.begin(), r.pending.end(), same_clock)) {
      if (e.kind == JournalEvent::Kind::Add && r.has_add && !same_add(r.add, e)) return {Merged::Refused, conflict(id)};
      return {Merged::Duplicate};
    }
    pm_.observe(e.time);
    if (r.removed) return {Merged::Forgotten};
    if (e.kind == JournalEvent::Kind::Relabel) {
      if (!r.has_add) {
        r.pending.push_back(e);
        return {Merged::Pending};
      }
      std::vector<FleetEvent> frames{e};
      if (!later(e, r.winner)) frames.push_back(reassert(r.winner));
      append(frames, r.local);
      note_label(r, e);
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
    const RecordId local = pm_.memory().next_id();
    append(frames, local);
    std::vector<FleetEvent> waiting = std::move(r.pending);
    r.pending.clear();
    note_add(e, local);
    for (const FleetEvent& p : waiting) note_label(records_.at(id), p);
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
  // What the journal would refuse to hold, checked before anything is written: the journal's own rules for one
  // event (event_problem), and the memory's for a new record.
  std::string invalid(const FleetEvent& e) const {
    if (e.kind != JournalEvent::Kind::Add && e.kind != JournalEvent::Kind::Relabel)
      return "only adds and relabels merge";
    if (e.kind == JournalEvent::Kind::Relabel && !e.descriptor.empty()) return "an invalid relabel";
    const JournalEvent j = e.journal_event(0);
    if (std::string p = event_problem(j, pm_.memory().dim()); !p.empty())
      return e.kind == JournalEvent::Kind::Relabel ? "an invalid relabel" : p;
    if (!std::isfinite(e.timestamp_s)) return "a timestamp that is not finite";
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
    pm_.append(events);
  }

  // The replica's index of its journal's records (the memory itself is the PersistentMemory's).
  void note_add(const FleetEvent& e, RecordId local) {
    Record& r = records_[{e.origin, e.origin_id}];
    r.local = local;
    r.has_add = true;
    r.add = e;
    r.winner = reassert(e);
    r.seen.push_back(e.time);
    locals_[local] = {e.origin, e.origin_id};
    note_authored(e);
  }

  void note_label(Record& r, const FleetEvent& e) {
    if (std::count(r.seen.begin(), r.seen.end(), e.time) == 0) r.seen.push_back(e.time);
    note_authored(e);
    if (later(e, r.winner)) r.winner = reassert(e);
  }

  void note_authored(const FleetEvent& e) {
    if (e.time.origin != origin()) return;
    auto& list = authored_[{e.origin, e.origin_id}];
    if (std::none_of(list.begin(), list.end(), [&](const FleetEvent& x) { return x.time == e.time; }))
      list.push_back(e);
  }

  // One event of the journal as it was opened (the reader checked it: a relabel or removal names a held record).
  void index(const JournalEvent& j) {
    if (j.kind == JournalEvent::Kind::ReserveIds || j.kind == JournalEvent::Kind::Evidence) return;
    const FleetEvent e = FleetEvent::of(j);
    if (j.kind == JournalEvent::Kind::Remove) {
      records_.at({e.origin, e.origin_id}).removed = true;
      locals_.erase(j.id);
      return;
    }
    if (j.kind == JournalEvent::Kind::Add) return note_add(e, j.id);
    note_label(records_.at({e.origin, e.origin_id}), e);
  }

  Persistent pm_;
  std::uint32_t fingerprint_ = 0;
  std::map<Identity, Record> records_;
  std::map<RecordId, Identity> locals_;
  std::map<Identity, std::vector<FleetEvent>> authored_;
};

}  // namespace feeler::fleet
