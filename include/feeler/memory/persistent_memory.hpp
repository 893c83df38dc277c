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
#include "feeler/memory/detail/file.hpp"
#include "feeler/memory/file_system.hpp"
#include "feeler/memory/journal.hpp"
#include "feeler/memory/memory.hpp"

namespace feeler {

/// Same recall as Memory; add / relabel / remove return only after their frame is written (and fsync'd as the
/// policy says), and change the memory only then. When a change is not stored it throws JournalError and the
/// memory and the file are as before; every record acknowledged before or after is kept (docs/decisions.md
/// "Write discipline"). One writer per file (a lock); any number of read-only openings beside it. Move-only.
/// Changes are not thread-safe; const recalls may run concurrently. `FS` is the file-system policy (tests fail
/// its calls).
template <Metric M = ScaledL1, template <class> class Index = BruteForceIndex, Similarity Sim = ExponentialSimilarity,
          FileSystem FS = PosixFileSystem>
class PersistentMemory {
 public:
  using MemoryType = Memory<M, Index, Sim>;
  using Writer = BasicJournalWriter<FS>;
  struct Settings {
    typename MemoryType::Settings memory{};  ///< its layout is the descriptor's: the journal refuses any other
    JournalWriterSettings journal{};
    std::string origin = "local";  ///< this robot's name, in the header and in every record it makes (<= 255 bytes)
  };

  /// Opens the journal at `path` for writing, creating it when absent, and replays it. Another process writing
  /// the file is an error naming it. A torn or damaged tail (load_report().tail) is moved to a side file next
  /// to the journal and cut off; if it cannot be saved the file is left as it is and writes are refused. Any
  /// other damage, or a journal for another layout, metric, similarity or robot, throws JournalError. If the
  /// memory's capacity is below what the file holds, the excess is evicted (and journalled).
  static PersistentMemory open(const std::string& path,
                               const Settings& s) requires std::constructible_from<M, const DescriptorLayout&> {
    return open(path, s, M(s.memory.layout), Sim{});
  }
  static PersistentMemory open(const std::string& path, const Settings& s, M metric, Sim similarity = Sim{},
                               FS fs = {}) {
    PersistentMemory pm(path, s, MemoryType(s.memory, std::move(metric), std::move(similarity)), fs);
    pm.lock_ = detail::WriterLock<FS>::acquire(path, fs);  // before creating: two creators would race
    if (!detail::file_exists(path)) Writer::create(path, pm.format_, fs);
    pm.replay_file();
    detail::sync_parent_dir(fs, path);  // a compaction whose directory sync failed: its rename lasts from here
    detail::File<FS> file = detail::File<FS>::open_existing(path, fs);
    const std::string refusal = pm.load_.tail.kind == JournalTail::Kind::None ? "" : pm.set_tail_aside(file);
    pm.writer_.emplace(std::move(file), pm.load_.valid_bytes, pm.memory_.dim(), s.journal);
    if (!refusal.empty()) {
      pm.failure_ = refusal;
      return pm;
    }
    pm.trim_to_capacity();
    return pm;
  }

  /// Opens an existing journal for inspection or evaluation, beside its writer: no lock, nothing written, a
  /// torn tail reported but left in place; every change throws JournalError.
  static PersistentMemory open_read_only(
      const std::string& path, const Settings& s) requires std::constructible_from<M, const DescriptorLayout&> {
    return open_read_only(path, s, M(s.memory.layout), Sim{});
  }
  static PersistentMemory open_read_only(const std::string& path, const Settings& s, M metric, Sim similarity = Sim{},
                                         FS fs = {}) {
    PersistentMemory pm(path, s, MemoryType(s.memory, std::move(metric), std::move(similarity)), fs);
    if (!detail::file_exists(path)) throw JournalError("no memory journal at '" + path + "'");
    pm.replay_file();
    pm.failure_ = "it was opened read-only";
    return pm;
  }

  PersistentMemory(PersistentMemory&&) noexcept = default;
  PersistentMemory& operator=(PersistentMemory&&) noexcept = default;
  /// Closing syncs what the policy left pending, as sync() does (rewriting the journal if the sync fails).
  ~PersistentMemory() {
    if (!writer_ || !writer_->is_open() || writer_->pending() == 0 || !failure_.empty()) return;
    try {
      sync();
    } catch (...) {  // a destructor must not throw; call sync() first to hear about it
    }
  }

  const MemoryType& memory() const { return memory_; }
  const DescriptorLayout& layout() const { return memory_.layout(); }  ///< an AgentMemory: the Agent checks it
  const JournalLoad& load_report() const { return load_; }
  const std::string& path() const { return path_; }
  const std::string& origin() const { return format_.origin; }
  std::size_t size() const { return memory_.size(); }
  /// Why changes are refused (empty while they are accepted): opened read-only, a tail that could not be set
  /// aside, or a failure the writer could not recover from. Reopen to go on.
  const std::string& write_failure() const { return failure_; }

  Recall recall(std::span<const float> q) const { return memory_.recall(q); }
  Recall recall(std::span<const float> q, std::size_t k) const { return memory_.recall(q, k); }
  void recall_into(std::span<const float> q, Recall& out) const { memory_.recall_into(q, out); }

  /// Journals then stores the record (and, for a full bounded memory, the eviction it causes: both frames in
  /// one write).
  AddResult add(std::span<const float> descriptor, Label label, double timestamp_s, Source source = Source::Probe) {
    detail::MemoryAccess::check_new(memory_, descriptor, label, timestamp_s, source, "PersistentMemory::add");
    const RecordId id = memory_.next_id();
    const std::optional<RecordId> victim = detail::MemoryAccess::eviction_victim(memory_, label);
    JournalEvent events[2] = {JournalEvent{.kind = JournalEvent::Kind::Add,
                                           .id = id,
                                           .label = label,
                                           .source = source,
                                           .timestamp_s = timestamp_s,
                                           .origin = format_.origin,
                                           .origin_id = id,
                                           .time = tick(timestamp_s),
                                           .descriptor = descriptor}};
    // Add before Remove: a crash between the two leaves one record too many, which the next open evicts again.
    if (victim) events[1] = removal(*victim, timestamp_s, tick(timestamp_s));
    commit(std::span(events, victim ? 2 : 1), "record " + std::to_string(id));
    const AddResult r = memory_.add(descriptor, label, timestamp_s, source);
    FEELER_ASSERT(r.id == id && r.evicted == victim);
    if (victim) forget_meta(*victim);
    meta_.push_back({id, 0, id, intern(events[0].time)});
    return r;
  }

  /// A correction, journalled with its time and cause (by default the robot got stuck); the record keeps its id.
  void relabel(RecordId id, Label label, double timestamp_s, Source source = Source::Stuck) {
    detail::check_record_label(label, "PersistentMemory::relabel");
    detail::check_source(source, "PersistentMemory::relabel");
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::relabel", "timestamp_s must not be NaN");
    RecordMeta* m = find_meta(id);
    FEELER_CHECK(m != nullptr, "PersistentMemory::relabel", "no record with id " + std::to_string(id));
    const JournalEvent e{.kind = JournalEvent::Kind::Relabel,
                         .id = id,
                         .label = label,
                         .source = source,
                         .timestamp_s = timestamp_s,
                         .origin = origin_name(m->origin),
                         .origin_id = m->origin_id,
                         .time = tick(timestamp_s)};
    commit(std::span(&e, 1), "the relabel of record " + std::to_string(id));
    memory_.relabel(id, label, timestamp_s, source);
    find_meta(id)->time = intern(e.time);
  }

  void remove(RecordId id, double timestamp_s) {
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::remove", "timestamp_s must not be NaN");
    FEELER_CHECK(find_meta(id) != nullptr, "PersistentMemory::remove", "no record with id " + std::to_string(id));
    const JournalEvent e = removal(id, timestamp_s, tick(timestamp_s));
    commit(std::span(&e, 1), "the removal of record " + std::to_string(id));
    memory_.remove(id);
    forget_meta(id);
  }

  /// Forces written frames to stable storage (matters for FsyncPolicy::EveryN / Never). If the sync fails the
  /// journal is rewritten from the memory (temp file, fsync, rename): it returns normally when that worked.
  void sync() {
    refuse_if_failed("a sync");
    try {
      writer_->sync();
    } catch (const JournalError& e) {
      rewrite_after(e.what());
      refuse_if_failed("a sync");
    }
  }

  /// Rewrites the journal as one Add per live record (current label, relabel count, origin and the time of its
  /// current label kept) plus the next id, via temp file + fsync + rename. The history of corrections and
  /// removals is dropped from the file; the header takes the current settings texts. A failure before the
  /// rename throws and changes nothing; after it the writer follows the new file, and if the directory sync
  /// fails it refuses writes until the memory is reopened (the rename might not survive a power cut).
  void compact() {
    refuse_if_failed("a compaction");
    if (!replace_file()) throw JournalError("compaction of '" + path_ + "': " + failure_);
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

  PersistentMemory(std::string path, const Settings& s, MemoryType memory, FS fs)
      : path_(std::move(path)), memory_(std::move(memory)), journal_(s.journal), fs_(std::move(fs)) {
    s.journal.validate();
    format_ = {memory_.dim(),
               memory_.layout().id(),
               std::string(M::name),
               metric_settings_id(memory_.metric()),
               std::string(Sim::name),
               memory_.similarity().settings_id(),
               s.origin};
    detail::check_format(format_);
    origins_ = {format_.origin};
  }

  void replay_file() {
    detail::MemoryAccess::hold_fits(memory_);
    load_ = scan_journal<FS>(
        path_, format_, [this](const JournalEvent& e) { replay(e); }, fs_);
    detail::MemoryAccess::release_fits(memory_);
    clock_ = load_.latest;
  }

  // ---- write discipline: validate, append (and sync), then apply -------------------------------------------
  void refuse_if_failed(const std::string& what) const {
    if (!failure_.empty())
      throw JournalError(what + " was not stored: memory journal '" + path_ + "' refuses writes since " + failure_ +
                         "; reopen it");
  }

  // Writes one change's frames. When the writer could not cut a failed write back, or a sync failed, the
  // journal is rewritten from the memory, which does not hold the change yet; failing that, writes stop.
  void commit(std::span<const JournalEvent> events, const std::string& what) {
    refuse_if_failed(what);
    try {
      writer_->append(events);
    } catch (const JournalError& e) {
      const std::string cause = e.what();
      if (!writer_->failed()) throw JournalError(what + " was not stored: " + cause);
      rewrite_after(cause);
      throw JournalError(what + " was not stored: " + cause +
                         (failure_.empty() ? "; the journal was rewritten from the memory, which keeps every "
                                             "acknowledged record"
                                           : "; the memory refuses writes from now on: " + failure_));
    }
  }

  void rewrite_after(const std::string& cause) {
    try {
      if (!replace_file()) failure_ = cause + ", and then " + failure_;
    } catch (const JournalError& e) {
      failure_ = cause + ", and rewriting the journal from the memory failed: " + e.what();
    }
  }

  // Writes the live records to a new file renamed over the journal, and follows it. Throws when nothing
  // changed; false (and writes refused) when the rename happened but the directory sync failed.
  bool replace_file() {
    auto r = Writer::write_atomically(path_, format_, snapshot(), fs_);
    writer_->abandon();  // the old file is unlinked: syncing it would buy nothing
    writer_.emplace(std::move(r.file), r.end, memory_.dim(), journal_);
    if (r.directory_error.empty()) return true;
    failure_ = "the journal was replaced but " + r.directory_error + " (the rename might not survive a power cut)";
    return false;
  }

  // One Add per live record with its provenance, after the next id to hand out.
  std::vector<JournalEvent> snapshot() const {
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
    return events;
  }

  // Moves what follows the last valid frame to a side file (a zero-filled tail holds nothing to keep), then cuts
  // it off. Returns why writes must be refused, or nothing.
  std::string set_tail_aside(detail::File<FS>& file) {
    JournalTail& t = load_.tail;
    const std::string where = " tail at byte " + std::to_string(t.offset);
    try {
      const std::vector<unsigned char> bytes = file.read_all(t.offset);
      if (!detail::all_zero(bytes.data(), bytes.size())) {
        std::string side = path_ + ".quarantine-" + std::to_string(t.offset);
        for (int n = 2; detail::file_exists(side); ++n)
          side = path_ + ".quarantine-" + std::to_string(t.offset) + "-" + std::to_string(n);
        detail::File<FS> q = detail::File<FS>::create(side, fs_);
        q.write_all(bytes.data(), bytes.size());
        q.sync();
        detail::sync_parent_dir(fs_, side);
        t.quarantine_path = side;
      }
    } catch (const JournalError& e) {
      t.quarantine_error = e.what();
      return "the journal's" + where + " could not be set aside (" + t.quarantine_error + "), so it is left in place";
    }
    try {
      file.truncate(t.offset);  // appending after it would bury every later record
      file.sync();
    } catch (const JournalError& e) {
      return "the journal's" + where + " could not be cut off (" + std::string(e.what()) + ")";
    }
    return {};
  }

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
      const JournalEvent e = removal(victim, 0.0, tick(0.0));
      commit(std::span(&e, 1), "the eviction of record " + std::to_string(victim));
      memory_.remove(victim);
      forget_meta(victim);
    }
  }

  std::string path_;
  JournalFormat format_;
  MemoryType memory_;
  JournalWriterSettings journal_;
  FS fs_;
  detail::WriterLock<FS> lock_;  // declared before the writer: released after its last sync
  std::optional<Writer> writer_;
  std::string failure_;
  JournalLoad load_;
  std::vector<std::string> origins_;
  std::vector<RecordMeta> meta_;  // one per live record, ascending ids
  EventTime clock_{};
};

}  // namespace feeler
