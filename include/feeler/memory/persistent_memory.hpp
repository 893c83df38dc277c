// A Memory backed by its journal: changes are written before they are applied, open replays (paper II.D).
// A persistent memory never loses an acknowledged record (docs/decisions.md "Journal").
#pragma once

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/memory/brute_force_index.hpp"
#include "feeler/memory/journal.hpp"
#include "feeler/memory/memory.hpp"

namespace feeler {

/// Same recall as Memory; add / relabel / remove return only after their frame is written (and fsync'd as the
/// policy says). Move-only. Changes are not thread-safe; const recalls may run concurrently.
template <Metric M = ScaledL1, template <class> class Index = BruteForceIndex, Similarity Sim = ExponentialSimilarity>
class PersistentMemory {
 public:
  using MemoryType = Memory<M, Index, Sim>;
  struct Settings {
    typename MemoryType::Settings memory{};  ///< its layout is the descriptor's: the journal refuses any other
    JournalWriter::Settings journal{};
    std::string origin = "local";  ///< this robot's name, in the header and in every record it makes (<= 255 bytes)
  };

  /// Opens the journal at `path`, creating it when absent, and replays it. A torn final frame is cut off the
  /// file and reported in `load_report()`; any other damage, or a journal for another layout, metric,
  /// similarity or robot, throws JournalError. If the memory's capacity is below what the file holds, the
  /// excess is evicted (and journalled).
  static PersistentMemory open(const std::string& path,
                               const Settings& s) requires std::constructible_from<M, const DescriptorLayout&> {
    return open(path, s, M(s.memory.layout), Sim{});
  }
  static PersistentMemory open(const std::string& path, const Settings& s, M metric, Sim similarity = Sim{}) {
    MemoryType memory(s.memory, std::move(metric), std::move(similarity));
    const JournalFormat format{memory.dim(),
                               memory.layout().id(),
                               std::string(M::name),
                               metric_settings_id(memory.metric()),
                               std::string(Sim::name),
                               memory.similarity().settings_id(),
                               s.origin};
    detail::check_format(format);
    if (!detail::file_exists(path)) JournalWriter::create(path, format);
    PersistentMemory pm(path, format, std::move(memory));
    detail::MemoryAccess::hold_fits(pm.memory_);
    pm.load_ = scan_journal(path, format, [&pm](const JournalEvent& e) { pm.replay(e); });
    detail::MemoryAccess::release_fits(pm.memory_);
    pm.clock_ = pm.load_.latest;
    detail::File file = detail::File::open_existing(path);
    if (pm.load_.torn_tail) {
      file.truncate(pm.load_.valid_bytes);  // appending after garbage would bury every later record
      file.sync();
    }
    pm.writer_.emplace(std::move(file), pm.memory_.dim(), s.journal);
    pm.trim_to_capacity();
    return pm;
  }

  const MemoryType& memory() const { return memory_; }
  const JournalLoad& load_report() const { return load_; }
  const std::string& path() const { return path_; }
  const std::string& origin() const { return format_.origin; }
  std::size_t size() const { return memory_.size(); }

  Recall recall(std::span<const float> q) const { return memory_.recall(q); }
  Recall recall(std::span<const float> q, std::size_t k) const { return memory_.recall(q, k); }
  void recall_into(std::span<const float> q, Recall& out) const { memory_.recall_into(q, out); }

  /// Journals then stores the record (and, for a full bounded memory, the eviction it causes).
  AddResult add(std::span<const float> descriptor, Label label, double timestamp_s, Source source = Source::Probe) {
    detail::check_descriptor(descriptor, memory_.dim(), "PersistentMemory::add");
    detail::check_record_label(label, "PersistentMemory::add");
    detail::check_source(source, "PersistentMemory::add");
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::add", "timestamp_s must not be NaN");
    const RecordId id = memory_.next_id();
    const std::optional<RecordId> victim = detail::MemoryAccess::eviction_victim(memory_, label);
    const EventTime time = tick(timestamp_s);
    // Add before Remove: a crash between the two leaves one record too many, which the next open evicts again.
    writer_->append(JournalEvent{.kind = JournalEvent::Kind::Add,
                                 .id = id,
                                 .label = label,
                                 .source = source,
                                 .timestamp_s = timestamp_s,
                                 .origin = format_.origin,
                                 .origin_id = id,
                                 .time = time,
                                 .descriptor = descriptor});
    if (victim) writer_->append(removal(*victim, timestamp_s, tick(timestamp_s)));
    const AddResult r = memory_.add(descriptor, label, timestamp_s, source);
    FEELER_ASSERT(r.id == id && r.evicted == victim);
    if (victim) forget_meta(*victim);
    meta_.push_back({id, 0, id, intern(time)});
    return r;
  }

  /// A correction, journalled with its time and cause (by default the robot got stuck); the record keeps its id.
  void relabel(RecordId id, Label label, double timestamp_s, Source source = Source::Stuck) {
    detail::check_record_label(label, "PersistentMemory::relabel");
    detail::check_source(source, "PersistentMemory::relabel");
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::relabel", "timestamp_s must not be NaN");
    RecordMeta* m = find_meta(id);
    FEELER_CHECK(m != nullptr, "PersistentMemory::relabel", "no record with id " + std::to_string(id));
    const EventTime time = tick(timestamp_s);
    writer_->append(JournalEvent{.kind = JournalEvent::Kind::Relabel,
                                 .id = id,
                                 .label = label,
                                 .source = source,
                                 .timestamp_s = timestamp_s,
                                 .origin = origin_name(m->origin),
                                 .origin_id = m->origin_id,
                                 .time = time});
    memory_.relabel(id, label, timestamp_s, source);
    m->time = intern(time);
  }

  void remove(RecordId id, double timestamp_s) {
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::remove", "timestamp_s must not be NaN");
    FEELER_CHECK(find_meta(id) != nullptr, "PersistentMemory::remove", "no record with id " + std::to_string(id));
    writer_->append(removal(id, timestamp_s, tick(timestamp_s)));
    memory_.remove(id);
    forget_meta(id);
  }

  /// Forces written frames to stable storage (matters for FsyncPolicy::EveryN / Never).
  void sync() { writer_->sync(); }

  /// Rewrites the journal as one Add per live record (current label, relabel count, origin and the time of its
  /// current label kept) plus the next id, via temp file + fsync + rename. The history of corrections and
  /// removals is dropped from the file; the header takes the current settings texts.
  void compact() {
    const RecordStore& st = memory_.store();
    std::vector<JournalEvent> events;
    events.reserve(st.size() + 1);
    events.push_back(JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = memory_.next_id()});
    for (std::size_t s = 0; s < st.slots(); ++s) {
      if (!st.alive(s)) continue;
      const Provenance& p = st.provenance(s);
      const RecordMeta& m = *find_meta(p.id);
      events.push_back(JournalEvent{.kind = JournalEvent::Kind::Add,
                                    .id = p.id,
                                    .label = st.label(s),
                                    .source = p.source,
                                    .relabels = p.relabels,
                                    .timestamp_s = p.timestamp_s,
                                    .origin = origin_name(m.origin),
                                    .origin_id = m.origin_id,
                                    .time = time_of(m.time),
                                    .descriptor = {st.descriptor(s), st.dim()}});
    }
    writer_->sync();
    JournalWriter::write_atomically(path_, format_, events);
    writer_.emplace(detail::File::open_existing(path_), memory_.dim(), writer_->settings());
  }

 private:
  // Who made a record, and when its current label was set; origins are interned (0 = this robot).
  struct InternedTime {
    std::int64_t wall_ns = 0;
    std::uint32_t counter = 0;
    std::uint32_t origin = 0;
  };
  struct RecordMeta {
    RecordId id = 0;
    std::uint32_t origin = 0;
    RecordId origin_id = 0;
    InternedTime time;
  };

  PersistentMemory(std::string path, JournalFormat format, MemoryType memory)
      : path_(std::move(path)), format_(std::move(format)), memory_(std::move(memory)), origins_{format_.origin} {}

  std::uint32_t intern_origin(const std::string& name) {
    const auto it = std::find(origins_.begin(), origins_.end(), name);
    if (it != origins_.end()) return static_cast<std::uint32_t>(it - origins_.begin());
    origins_.push_back(name);
    return static_cast<std::uint32_t>(origins_.size() - 1);
  }
  const std::string& origin_name(std::uint32_t i) const { return origins_[i]; }
  InternedTime intern(const EventTime& t) { return {t.wall_ns, t.counter, intern_origin(t.origin)}; }
  EventTime time_of(const InternedTime& t) const { return {t.wall_ns, t.counter, origins_[t.origin]}; }

  RecordMeta* find_meta(RecordId id) {
    const auto it =
        std::lower_bound(meta_.begin(), meta_.end(), id, [](const RecordMeta& m, RecordId x) { return m.id < x; });
    return it != meta_.end() && it->id == id ? &*it : nullptr;
  }
  const RecordMeta* find_meta(RecordId id) const { return const_cast<PersistentMemory*>(this)->find_meta(id); }
  void forget_meta(RecordId id) {
    if (RecordMeta* m = find_meta(id)) meta_.erase(meta_.begin() + (m - meta_.data()));
  }

  // The hybrid logical clock: the caller's time unless the clock already passed it, then a counter.
  EventTime tick(double timestamp_s) {
    const std::int64_t now = detail::to_wall_ns(timestamp_s);
    if (now > clock_.wall_ns) {
      clock_.wall_ns = now;
      clock_.counter = 0;
    } else if (++clock_.counter == 0) {
      ++clock_.wall_ns;  // four billion events in one nanosecond: borrow the next one
    }
    return {clock_.wall_ns, clock_.counter, format_.origin};
  }

  JournalEvent removal(RecordId id, double timestamp_s, const EventTime& time) const {
    const RecordMeta& m = *find_meta(id);
    return JournalEvent{.kind = JournalEvent::Kind::Remove,
                        .id = id,
                        .timestamp_s = timestamp_s,
                        .origin = origin_name(m.origin),
                        .origin_id = m.origin_id,
                        .time = time};
  }

  void replay(const JournalEvent& e) {
    switch (e.kind) {
      case JournalEvent::Kind::Add:
        detail::MemoryAccess::restore(memory_, Provenance{e.id, e.timestamp_s, e.source, e.relabels}, e.descriptor,
                                      e.label);
        meta_.push_back({e.id, intern_origin(e.origin), e.origin_id, intern(e.time)});
        break;
      case JournalEvent::Kind::Relabel:
        memory_.relabel(e.id, e.label, e.timestamp_s, e.source);
        find_meta(e.id)->time = intern(e.time);
        break;
      case JournalEvent::Kind::Remove:
        memory_.remove(e.id);
        forget_meta(e.id);
        break;
      case JournalEvent::Kind::ReserveIds:
        detail::MemoryAccess::reserve_ids(memory_, e.id);
        break;
    }
  }

  void trim_to_capacity() {
    const std::size_t cap = memory_.settings().capacity;
    while (cap != 0 && memory_.size() > cap) {
      const RecordId victim = *detail::MemoryAccess::surplus_victim(memory_);
      writer_->append(removal(victim, 0.0, tick(0.0)));
      memory_.remove(victim);
      forget_meta(victim);
    }
  }

  std::string path_;
  JournalFormat format_;
  MemoryType memory_;
  std::optional<JournalWriter> writer_;
  JournalLoad load_;
  std::vector<std::string> origins_;
  std::vector<RecordMeta> meta_;  // one per live record, ascending ids
  EventTime clock_{};
};

}  // namespace feeler
