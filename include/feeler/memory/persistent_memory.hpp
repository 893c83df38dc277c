// A Memory backed by its journal: changes are written before they are applied, open replays (paper II.D).
#pragma once

// DESIGN.md: a persistent memory never loses an acknowledged record.

#include <concepts>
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
template <Metric M = WeightedL1, template <class> class Index = BruteForceIndex>
class PersistentMemory {
 public:
  using MemoryType = Memory<M, Index>;
  struct Settings {
    typename MemoryType::Settings memory{};
    JournalWriter::Settings journal{};
    /// Written into the journal header and compared on load (e.g. feeler::kLineDescriptorLayout from
    /// descriptor/layout.hpp); empty by default. Not in the paper.
    std::string layout_tag{};
  };

  /// Opens the journal at `path`, creating it when absent, and replays it. A torn final frame is cut off the
  /// file and reported in `load_report()`; any other damage, or a journal for another layout or metric, throws
  /// JournalError. If the memory's capacity is below what the file holds, the excess is evicted (and journalled).
  static PersistentMemory open(const std::string& path,
                               const Settings& s) requires std::constructible_from<M, std::size_t> {
    return open(path, s, M(s.memory.dim));
  }
  static PersistentMemory open(const std::string& path, const Settings& s, M metric) {
    MemoryType memory(s.memory, std::move(metric));
    const JournalFormat format{s.memory.dim, DescriptorLayout::layout_code, std::string(M::name), s.layout_tag};
    if (!detail::file_exists(path)) JournalWriter::create(path, format);
    const JournalLoad load = scan_journal(path, format, [&](const JournalEvent& e) { replay(memory, e); });
    detail::File file = detail::File::open_existing(path);
    if (load.torn_tail) {
      file.truncate(load.valid_bytes);  // appending after garbage would bury every later record
      file.sync();
    }
    PersistentMemory pm(path, format, std::move(memory), JournalWriter(std::move(file), s.memory.dim, s.journal), load);
    pm.trim_to_capacity();
    return pm;
  }

  const MemoryType& memory() const { return memory_; }
  const JournalLoad& load_report() const { return load_; }
  const std::string& path() const { return path_; }
  std::size_t size() const { return memory_.size(); }

  Recall recall(std::span<const float> q) const { return memory_.recall(q); }
  Recall recall(std::span<const float> q, std::size_t k) const { return memory_.recall(q, k); }

  /// Journals then stores the record (and, for a full bounded memory, the eviction it causes).
  AddResult add(std::span<const float> descriptor, Label label, double timestamp_s, Source source = Source::Probe) {
    detail::check_descriptor(descriptor, memory_.dim(), "PersistentMemory::add");
    FEELER_CHECK(label != Label::Unknown, "PersistentMemory::add", "cannot store a record labelled Unknown");
    const RecordId id = memory_.next_id();
    const std::optional<RecordId> victim = memory_.eviction_victim(label);
    // Add before Remove: a crash between the two leaves one record too many, which the next open evicts again.
    writer_.append(JournalEvent{.kind = JournalEvent::Kind::Add,
                                .id = id,
                                .label = label,
                                .source = source,
                                .timestamp_s = timestamp_s,
                                .descriptor = descriptor});
    if (victim)
      writer_.append(JournalEvent{.kind = JournalEvent::Kind::Remove, .id = *victim, .timestamp_s = timestamp_s});
    const AddResult r = memory_.add(descriptor, label, timestamp_s, source);
    FEELER_ASSERT(r.id == id && r.evicted == victim);
    return r;
  }

  /// A correction, journalled with its time and cause (by default the robot got stuck); the record keeps its id.
  void relabel(RecordId id, Label label, double timestamp_s, Source source = Source::Stuck) {
    FEELER_CHECK(label != Label::Unknown, "PersistentMemory::relabel", "cannot relabel to Unknown");
    FEELER_CHECK(memory_.find(id).has_value(), "PersistentMemory::relabel", "no record with id " + std::to_string(id));
    writer_.append(JournalEvent{
        .kind = JournalEvent::Kind::Relabel, .id = id, .label = label, .source = source, .timestamp_s = timestamp_s});
    memory_.relabel(id, label);
  }

  void remove(RecordId id, double timestamp_s) {
    FEELER_CHECK(memory_.find(id).has_value(), "PersistentMemory::remove", "no record with id " + std::to_string(id));
    writer_.append(JournalEvent{.kind = JournalEvent::Kind::Remove, .id = id, .timestamp_s = timestamp_s});
    memory_.remove(id);
  }

  /// Forces written frames to stable storage (matters for FsyncPolicy::EveryN / Never).
  void sync() { writer_.sync(); }

  /// Rewrites the journal as one Add per live record (current label, relabel count kept) plus the next id, via
  /// temp file + fsync + rename. The history of corrections and removals is dropped from the file.
  void compact() {
    const RecordStore& st = memory_.store();
    std::vector<JournalEvent> events;
    events.reserve(st.size() + 1);
    events.push_back(JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = memory_.next_id()});
    for (std::size_t s = 0; s < st.slots(); ++s) {
      if (!st.alive(s)) continue;
      const Provenance& p = st.provenance(s);
      events.push_back(JournalEvent{.kind = JournalEvent::Kind::Add,
                                    .id = p.id,
                                    .label = st.label(s),
                                    .source = p.source,
                                    .relabels = p.relabels,
                                    .timestamp_s = p.timestamp_s,
                                    .descriptor = {st.descriptor(s), st.dim()}});
    }
    writer_.sync();
    JournalWriter::write_atomically(path_, format_, events);
    writer_ = JournalWriter(detail::File::open_existing(path_), memory_.dim(), writer_.settings());
  }

 private:
  PersistentMemory(std::string path, JournalFormat format, MemoryType memory, JournalWriter writer,
                   const JournalLoad& load)
      : path_(std::move(path)),
        format_(std::move(format)),
        memory_(std::move(memory)),
        writer_(std::move(writer)),
        load_(load) {}

  static void replay(MemoryType& m, const JournalEvent& e) {
    switch (e.kind) {
      case JournalEvent::Kind::Add:
        m.restore(Provenance{e.id, e.timestamp_s, e.source, e.relabels}, e.descriptor, e.label);
        break;
      case JournalEvent::Kind::Relabel:
        m.relabel(e.id, e.label);
        break;
      case JournalEvent::Kind::Remove:
        m.remove(e.id);
        break;
      case JournalEvent::Kind::ReserveIds:
        m.reserve_ids(e.id);
        break;
    }
  }

  void trim_to_capacity() {
    const std::size_t cap = memory_.settings().capacity;
    while (cap != 0 && memory_.size() > cap) {
      const RecordId victim = *memory_.surplus_victim();
      writer_.append(JournalEvent{.kind = JournalEvent::Kind::Remove, .id = victim});
      memory_.remove(victim);
    }
  }

  std::string path_;
  JournalFormat format_;
  MemoryType memory_;
  JournalWriter writer_;
  JournalLoad load_;
};

}  // namespace feeler
