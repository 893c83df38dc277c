// Replaying a journal's events into a memory (paper II.D persistence): the concept a memory meets to be rebuilt
// from its history, the ledger of who made each live record, and the replay itself, read-only.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "feeler/memory/agent_memory.hpp"
#include "feeler/memory/event_time.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/journal_error.hpp"
#include "feeler/persistence/reader.hpp"

namespace feeler {

namespace detail {
struct NoChanges {
  void operator()() const {}
};
struct IgnoreEvidence {
  void operator()(const Evidence&) const {}
};
}  // namespace detail

/// A memory a journal can be replayed into: an AgentMemory that also takes records under their own ids and
/// provenance (`restore`), forgets them (`remove`), keeps ids it must never hand out (`reserve_ids`), names the
/// next id (`next_id`) and fits once after many changes (`batch`). Memory is one.
template <class M>
concept RestorableMemory = AgentMemory<M> &&
    requires(M& m, const M& cm, const Provenance& p, std::span<const float> d, Label l, RecordId id) {
  m.restore(p, d, l);
  m.remove(id);
  m.reserve_ids(id);
  { cm.next_id() } -> std::convertible_to<RecordId>;
  m.batch(detail::NoChanges{});
};

/// Who made a live record (its identity across robots) and the clock reading of its current label.
struct RecordJournalInfo {
  std::string origin;
  RecordId origin_id = 0;
  EventTime label_time{};
};

/// What a journal knows of each live record beyond what a memory holds: its identity and the clock of its label.
/// Origins are interned; one entry per live record, ascending ids.
class JournalLedger {
 public:
  void add(RecordId id, const std::string& origin, RecordId origin_id, const EventTime& t) {
    FEELER_ASSERT(entries_.empty() || entries_.back().id < id);
    entries_.push_back({id, intern(origin), origin_id, t.wall_ns, t.counter, intern(t.origin)});
  }
  void relabel(RecordId id, const EventTime& t) {
    Entry& e = *find(id);
    e.wall_ns = t.wall_ns, e.counter = t.counter, e.clock_origin = intern(t.origin);
  }
  void remove(RecordId id) {
    if (const Entry* e = find(id)) entries_.erase(entries_.begin() + (e - entries_.data()));
  }
  bool live(RecordId id) const { return find(id) != nullptr; }
  std::optional<RecordJournalInfo> info(RecordId id) const {
    const Entry* e = find(id);
    if (!e) return std::nullopt;
    return RecordJournalInfo{origins_[e->origin], e->origin_id, {e->wall_ns, e->counter, origins_[e->clock_origin]}};
  }
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    RecordId id;
    std::uint32_t origin;
    RecordId origin_id;
    std::int64_t wall_ns;
    std::uint32_t counter;
    std::uint32_t clock_origin;
  };
  const Entry* find(RecordId id) const {
    const auto it =
        std::lower_bound(entries_.begin(), entries_.end(), id, [](const Entry& m, RecordId x) { return m.id < x; });
    return it != entries_.end() && it->id == id ? &*it : nullptr;
  }
  Entry* find(RecordId id) { return const_cast<Entry*>(std::as_const(*this).find(id)); }
  std::uint32_t intern(const std::string& s) {
    const auto it = std::find(origins_.begin(), origins_.end(), s);
    if (it != origins_.end()) return static_cast<std::uint32_t>(it - origins_.begin());
    origins_.push_back(s);
    return static_cast<std::uint32_t>(origins_.size() - 1);
  }
  std::vector<Entry> entries_;
  std::vector<std::string> origins_;
};

/// Applies a journal's events, as the reader hands them over (checked), to a memory and its ledger. Evidence is
/// not memory state: `apply` leaves it to the caller.
template <RestorableMemory M>
class MemoryReplay {
 public:
  MemoryReplay(M& memory, JournalLedger& ledger) : memory_(memory), ledger_(ledger) {}

  void apply(const JournalEvent& e) {
    switch (e.kind) {
      case JournalEvent::Kind::Add:
        memory_.restore(Provenance{e.id, e.timestamp_s, e.source, e.relabels}, e.descriptor, e.label);
        ledger_.add(e.id, e.origin, e.origin_id, e.time);
        break;
      case JournalEvent::Kind::Relabel:
        memory_.relabel(e.id, e.label, e.timestamp_s, e.source);
        ledger_.relabel(e.id, e.time);
        break;
      case JournalEvent::Kind::Remove:
        memory_.remove(e.id);
        ledger_.remove(e.id);
        break;
      case JournalEvent::Kind::ReserveIds:
        memory_.reserve_ids(e.id);
        break;
      case JournalEvent::Kind::Evidence:
        break;
    }
  }

  /// The safe reading of a damaged final frame (docs/journal.md "A damaged final frame"), as an event to apply
  /// (without its clock reading, which the caller gives it), or nothing. A removal of a live record is applied
  /// (the worst a wrong reading does is make the robot probe that object again); a correction of a live record to
  /// NotTraversable (the safe side), never one to Traversable; reserved ids that raise the next id (ids are never
  /// reused, gaps are harmless). A damaged Add (its values) or Evidence is lost and reported.
  std::optional<JournalEvent> salvage(const JournalTail& t) const {
    if (t.kind != JournalTail::Kind::Damaged || !t.event || !t.id) return std::nullopt;
    switch (*t.event) {
      case JournalEvent::Kind::Remove:
      case JournalEvent::Kind::Relabel: {
        const auto info = ledger_.info(*t.id);
        if (!info) return std::nullopt;
        if (*t.event == JournalEvent::Kind::Relabel && t.label != Label::NotTraversable) return std::nullopt;
        return JournalEvent{.kind = *t.event,
                            .id = *t.id,
                            .label = Label::NotTraversable,
                            .source = Source::External,
                            .origin = info->origin,
                            .origin_id = info->origin_id};
      }
      case JournalEvent::Kind::ReserveIds:
        if (*t.id <= memory_.next_id() || *t.id == kLastRecordId) return std::nullopt;
        return JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = *t.id};
      case JournalEvent::Kind::Add:
      case JournalEvent::Kind::Evidence:
        return std::nullopt;
    }
    return std::nullopt;
  }

 private:
  M& memory_;
  JournalLedger& ledger_;
};

/// Replays the journal at `path` into `memory` (read-only: the file is not changed, a torn or damaged tail is
/// left where it is): every record with its own id and provenance, the corrections, removals and reserved ids,
/// fitted once at the end; `on_evidence(evidence)` for every Evidence event, in order, so a reliability model can
/// be rebuilt. A damaged final frame's safe reading is applied to the memory (load.tail.salvaged). `expected`
/// (when given) must match the header. Throws JournalError with the reader's verdict when it refuses the file.
/// `memory` should be empty (ids must increase).
template <RestorableMemory M, class OnEvidence = detail::IgnoreEvidence, FileSystem FS = PosixFileSystem>
JournalLoad replay_journal(const std::string& path, M& memory, const std::optional<JournalFormat>& expected,
                           OnEvidence&& on_evidence = {}, FS fs = {}) {
  JournalLedger ledger;
  MemoryReplay<M> replay(memory, ledger);
  JournalLoad load;
  memory.batch([&] {
    load = BasicJournalReader<FS>(path, fs).read(expected, [&](const JournalEvent& e) {
      if (e.kind == JournalEvent::Kind::Evidence)
        on_evidence(evidence_of(e));
      else
        replay.apply(e);
    });
    if (load.verdict.kind == JournalVerdict::Kind::Refused) return;
    if (const auto s = replay.salvage(load.tail)) {
      replay.apply(*s);
      load.tail.salvaged = true;
    }
  });
  if (load.verdict.kind == JournalVerdict::Kind::Refused) throw JournalError(path, load.verdict);
  return load;
}

}  // namespace feeler
