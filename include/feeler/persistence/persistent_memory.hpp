// A Memory backed by its journal: changes are written before they are applied, open replays (paper II.D).
// A persistent memory never loses an acknowledged record (docs/decisions.md "Write discipline").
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
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/persistence/codec.hpp"
#include "feeler/persistence/compaction.hpp"
#include "feeler/persistence/detail/file.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/hybrid_clock.hpp"
#include "feeler/persistence/reader.hpp"
#include "feeler/persistence/replay.hpp"
#include "feeler/persistence/writer.hpp"
#include "feeler/persistence/writer_lock.hpp"

namespace feeler {

/// Same recall as Memory; add / relabel / remove (and add_evidence, append) return only after their frames are
/// written (and fsync'd as the policy says), and change the memory only then. When a change is not stored it
/// throws JournalError and the memory and the file are as before; every record acknowledged before or after is
/// kept (docs/decisions.md "Write discipline"). One writer per file (a lock, held while it is open); any number
/// of read-only openings beside it. Move-only. Changes are not thread-safe; const recalls may run concurrently.
/// `FS` is the file-system policy (tests fail its calls).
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

  /// Opens the journal at `path` for writing, creating it when absent, and replays it. `path` may be a symlink:
  /// the lock and every side file are named from the file it points to, which is the file a compaction
  /// replaces. Refused (JournalError) while another process writes the file (naming it), for a journal with
  /// more than one hard link, and, with the reader's verdict, for any damage before the last frame or a journal
  /// of another layout, metric, similarity or robot; a path with a NUL byte is InvalidArgument. A torn or
  /// damaged tail (load_report().tail) is moved to a side file next to the journal and cut off (a damaged final
  /// frame's safe reading is applied and journalled anew: docs/journal.md); if it cannot be saved the file is
  /// left as it is and writes are refused. A format 2 journal is converted to format 3 (the original kept as
  /// `<path>.v2`). If the memory's capacity is below what the file holds, the excess is evicted (and
  /// journalled).
  static PersistentMemory open(const std::string& path,
                               const Settings& s) requires std::constructible_from<M, const DescriptorLayout&> {
    return open(path, s, M(s.memory.layout), Sim{});
  }
  static PersistentMemory open(const std::string& path, const Settings& s, M metric, Sim similarity = Sim{},
                               FS fs = {}) {
    PersistentMemory pm(path, s, MemoryType(s.memory, std::move(metric), std::move(similarity)), fs);
    pm.open_for_writing(false);
    return pm;
  }

  /// As open, for a journal that exists, with the header's layout, metric, similarity and origin whatever they
  /// are (the dimension must be the memory's): for tools that correct or compact any journal without recalling
  /// from it (`feeler_memory`). Recalls use this memory's metric and similarity, not the file's.
  static PersistentMemory open_as_written(const std::string& path, const Settings& s, M metric, Sim similarity = Sim{},
                                          FS fs = {}) {
    PersistentMemory pm(path, s, MemoryType(s.memory, std::move(metric), std::move(similarity)), fs);
    pm.open_for_writing(true);
    return pm;
  }

  /// Opens an existing journal for inspection or evaluation, beside its writer: no lock, nothing written, a
  /// torn or damaged tail reported but left in place (its safe reading applied in memory only); every change
  /// throws JournalError. The same verdict as open on the same bytes.
  static PersistentMemory open_read_only(
      const std::string& path, const Settings& s) requires std::constructible_from<M, const DescriptorLayout&> {
    return open_read_only(path, s, M(s.memory.layout), Sim{});
  }
  static PersistentMemory open_read_only(const std::string& path, const Settings& s, M metric, Sim similarity = Sim{},
                                         FS fs = {}) {
    PersistentMemory pm(path, s, MemoryType(s.memory, std::move(metric), std::move(similarity)), fs);
    detail::check_path(path, "PersistentMemory::open_read_only");
    if (!detail::file_exists(path)) throw JournalError("no memory journal at '" + path + "'");
    pm.real_path_ = detail::real_path(path);
    pm.replay(BasicJournalReader<FS>(pm.real_path_, pm.fs_), pm.format_);
    pm.failure_ = "it was opened read-only";
    if (const auto s2 = pm.replayer().salvage(pm.load_.tail)) {
      JournalEvent e = *s2;
      e.time = pm.clock_.tick(0.0);
      pm.apply({&e, 1});
      pm.load_.tail.salvaged = true;
    }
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
  const JournalLoad& load_report() const { return load_; }
  const std::string& path() const { return path_; }
  /// The file the journal is (every symlink resolved): the name of its lock and side files.
  const std::string& real_path() const { return real_path_; }
  const std::string& origin() const { return format_.origin; }
  const JournalFormat& format() const { return format_; }
  const DescriptorLayout& layout() const { return memory_.layout(); }
  std::size_t size() const { return memory_.size(); }
  /// Why changes are refused (empty while they are accepted): opened read-only, a tail that could not be set
  /// aside, or a failure the writer could not recover from. Reopen to go on.
  const std::string& write_failure() const { return failure_; }
  /// The journal's hybrid logical clock: the last reading it made or saw.
  const HybridClock& clock() const { return clock_; }
  /// Who made live record `id` and when its current label was set; nullopt when it is not live.
  std::optional<RecordJournalInfo> journal_info(RecordId id) const { return ledger_.info(id); }

  Recall recall(std::span<const float> q) const { return memory_.recall(q); }
  Recall recall(std::span<const float> q, std::size_t k) const { return memory_.recall(q, k); }
  void recall_into(std::span<const float> q, Recall& out) const { memory_.recall_into(q, out); }

  /// Journals then stores the record (and, for a full bounded memory, the eviction it causes: both frames in
  /// one write).
  AddResult add(std::span<const float> descriptor, Label label, double timestamp_s, Source source = Source::Probe) {
    memory_.check_add(descriptor, label, timestamp_s, source, "PersistentMemory::add");
    const RecordId id = memory_.next_id();
    const std::optional<RecordId> victim = memory_.eviction_for(label);
    HybridClock clock = clock_;
    JournalEvent events[2] = {JournalEvent{.kind = JournalEvent::Kind::Add,
                                           .id = id,
                                           .label = label,
                                           .source = source,
                                           .timestamp_s = timestamp_s,
                                           .origin = format_.origin,
                                           .origin_id = id,
                                           .time = clock.tick(timestamp_s),
                                           .descriptor = descriptor}};
    // Add before Remove: a crash between the two leaves one record too many, which the next open evicts again.
    if (victim) events[1] = removal(*victim, timestamp_s, clock.tick(timestamp_s));
    commit(std::span(events, victim ? 2 : 1), "record " + std::to_string(id), clock);
    return AddResult{id, victim};
  }

  /// A correction, journalled with its time and cause (by default the robot got stuck); the record keeps its id.
  void relabel(RecordId id, Label label, double timestamp_s, Source source = Source::Stuck) {
    FEELER_CHECK(
        is_record_label(label), "PersistentMemory::relabel",
        "a record's label must be Traversable or NotTraversable, got " + std::to_string(static_cast<unsigned>(label)));
    FEELER_CHECK(is_valid(source), "PersistentMemory::relabel",
                 "source must be Probe, Stuck or External, got " + std::to_string(static_cast<unsigned>(source)));
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::relabel", "timestamp_s must not be NaN");
    const auto info = ledger_.info(id);
    FEELER_CHECK(info.has_value(), "PersistentMemory::relabel", "no record with id " + std::to_string(id));
    HybridClock clock = clock_;
    const JournalEvent e{.kind = JournalEvent::Kind::Relabel,
                         .id = id,
                         .label = label,
                         .source = source,
                         .timestamp_s = timestamp_s,
                         .origin = info->origin,
                         .origin_id = info->origin_id,
                         .time = clock.tick(timestamp_s)};
    commit(std::span(&e, 1), "the relabel of record " + std::to_string(id), clock);
  }

  void remove(RecordId id, double timestamp_s) {
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::remove", "timestamp_s must not be NaN");
    FEELER_CHECK(ledger_.live(id), "PersistentMemory::remove", "no record with id " + std::to_string(id));
    HybridClock clock = clock_;
    const JournalEvent e = removal(id, timestamp_s, clock.tick(timestamp_s));
    commit(std::span(&e, 1), "the removal of record " + std::to_string(id), clock);
  }

  /// Journals what a probe showed against memory's prediction (docs/journal.md "Evidence") and returns it with
  /// its clock reading. An empty context origin is this robot's; another is refused, as is a record that is not
  /// live. Evidence is history, not state: it changes no record, compaction keeps it, replay_evidence reads it.
  Evidence add_evidence(Evidence e, double timestamp_s) {
    if (e.context.origin.empty()) e.context.origin = format_.origin;
    FEELER_CHECK(
        e.context.origin == format_.origin, "PersistentMemory::add_evidence",
        "the context's origin '" + e.context.origin + "' is not this journal's robot '" + format_.origin + "'");
    if (const std::string p = detail::evidence_problem(e); !p.empty())
      throw InvalidArgument("PersistentMemory::add_evidence: " + p);
    FEELER_CHECK(!std::isnan(timestamp_s), "PersistentMemory::add_evidence", "timestamp_s must not be NaN");
    std::optional<RecordJournalInfo> info;
    if (e.record) {
      info = ledger_.info(*e.record);
      FEELER_CHECK(info.has_value(), "PersistentMemory::add_evidence",
                   "no record with id " + std::to_string(*e.record));
    }
    HybridClock clock = clock_;
    e.time = clock.tick(timestamp_s);
    const JournalEvent j = evidence_event(e, info ? info->origin : std::string(), info ? info->origin_id : 0);
    commit(std::span(&j, 1), "the evidence", clock);
    return e;
  }

  /// Events made elsewhere (a peer's record, its corrections: the fleet's replica), journalled in one write and
  /// then applied as a replay applies them; their clock readings are observed, so later events here are later.
  /// Every event is checked first as the reader would check it in the file (event_problem, the history's rules,
  /// and the memory's own: an Add's id at least next_id()); one that fails throws InvalidArgument naming it and
  /// nothing is written. A bounded memory then evicts down to its capacity (journalled).
  void append(std::span<const JournalEvent> events) {
    if (events.empty()) return;
    RecordId next = memory_.next_id();
    for (std::size_t i = 0; i < events.size(); ++i) {
      const JournalEvent& e = events[i];
      const std::string where = "PersistentMemory::append: event " + std::to_string(i);
      if (const std::string p = event_problem(e, memory_.dim()); !p.empty()) throw InvalidArgument(where + ": " + p);
      if (e.kind == JournalEvent::Kind::Add) {
        FEELER_CHECK(e.id >= next, where.c_str(),
                     "an Add with id " + std::to_string(e.id) + " below the next id " + std::to_string(next));
        next = e.id + 1;
      }
      if (e.kind == JournalEvent::Kind::ReserveIds) next = std::max(next, e.id);
    }
    if (const auto [at, why] = history_.check(events); at < events.size())
      throw InvalidArgument("PersistentMemory::append: event " + std::to_string(at) + ": " + why);
    HybridClock clock = clock_;
    for (const JournalEvent& e : events)
      if (e.kind != JournalEvent::Kind::ReserveIds) clock.observe(e.time);
    commit(events, std::to_string(events.size()) + " appended events", clock);
    trim_to_capacity();
  }

  /// Makes every later event of this journal later than `t` (a peer's reading it saw without journalling it).
  /// Throws InvalidArgument for a reading beyond the format's range.
  void observe(const EventTime& t) { clock_.observe(t); }

  /// The Evidence events of the journal, in order (what a reliability model is rebuilt from after a restart).
  std::size_t evidence_count() const { return evidence_count_; }
  template <class Sink>
  void replay_evidence(Sink&& sink) const {
    for_each_evidence_event([&](const JournalEvent& e) { sink(evidence_of(e)); });
  }

  /// Reads the journal's events again from the file, in order, as far as this memory has read or written it
  /// (the fleet's replica indexes them). Throws JournalError when the file no longer reads as it did.
  template <class Visit>
  void read_events(Visit&& visit) const {
    const std::uint64_t end = writer_ && writer_->is_open() ? writer_->end() : load_.valid_bytes;
    const JournalLoad l = BasicJournalReader<FS>(real_path_, fs_).read(format_, std::forward<Visit>(visit), end);
    if (l.verdict.kind != JournalVerdict::Kind::Ok) throw JournalError(path_, l.verdict);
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

  /// Rewrites the journal (compaction.hpp): a ReserveIds, one Add per live record (current label, relabel count,
  /// origin and the time of its current label kept), then every Evidence event, via temp file + fsync + rename.
  /// The history of corrections and removals is dropped from the file; the header takes the current settings
  /// texts. A failure before the rename throws and changes nothing; after it the writer follows the new file,
  /// and if the directory sync fails it refuses writes until the memory is reopened (the rename might not
  /// survive a power cut).
  void compact() {
    refuse_if_failed("a compaction");
    if (!replace_file()) throw JournalError("compaction of '" + path_ + "': " + failure_);
  }

 private:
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
    clock_ = HybridClock(format_.origin);
  }

  MemoryReplay<MemoryType> replayer() { return MemoryReplay<MemoryType>(memory_, ledger_); }

  // Lock, create when absent, check the file, replay, convert format 2, set a tail aside, salvage, trim.
  void open_for_writing(bool as_written) {
    detail::check_path(path_, "PersistentMemory::open");
    real_path_ = detail::real_path(path_);
    lock_ = BasicJournalLock<FS>::acquire(real_path_, fs_);  // before creating: two creators would race
    detail::remove_stale_temps(real_path_);
    if (!detail::file_exists(real_path_)) {
      if (as_written) throw JournalError("no memory journal at '" + path_ + "'");
      Writer::create(real_path_, format_, fs_);
    }
    detail::File<FS> file = detail::File<FS>::open_journal(real_path_, fs_);  // a regular file with one link
    BasicJournalReader<FS> reader(real_path_, fs_);
    if (as_written) {
      const HeaderDecode h = reader.header();
      if (!h.format) throw JournalError(path_, h.refusal);
      if (h.format->dimension != memory_.dim())
        throw JournalError(path_, JournalVerdict{JournalVerdict::Kind::Refused, journal_layout::kDimensionAt,
                                                 detail::format_mismatch(*h.format, format_)});
      format_ = *h.format;
      clock_ = HybridClock(format_.origin);
    }
    replay(reader, format_);
    detail::sync_parent_dir(fs_, real_path_);  // a compaction whose directory sync failed: its rename lasts from here
    std::string refusal;
    if (load_.tail.kind != JournalTail::Kind::None) refusal = set_tail_aside(reader);
    std::uint64_t end = load_.valid_bytes;
    if (refusal.empty() && load_.version < kJournalVersion) {
      file.close();
      auto converted = convert(reader);
      file = std::move(converted.file);
      end = converted.end;
    } else if (refusal.empty() && load_.tail.kind != JournalTail::Kind::None) {
      refusal = cut_tail(file);
    }
    writer_.emplace(std::move(file), end, memory_.dim(), journal_);
    const auto salvage = replayer().salvage(load_.tail);
    if (!refusal.empty()) {
      failure_ = refusal;
      if (salvage) {  // in memory only: nothing is written behind a tail left in place
        JournalEvent e = *salvage;
        e.time = clock_.tick(0.0);
        apply({&e, 1});
        load_.tail.salvaged = true;
      }
      return;
    }
    if (salvage) {
      HybridClock clock = clock_;
      JournalEvent e = *salvage;
      if (e.kind != JournalEvent::Kind::ReserveIds) e.time = clock.tick(0.0);
      commit(std::span(&e, 1), "the damaged tail's " + std::string(to_string(e.kind)), clock);
      load_.tail.salvaged = true;
    }
    trim_to_capacity();
  }

  // Replays what the reader accepts into the memory, fitted once; throws with the verdict when it refuses.
  void replay(const BasicJournalReader<FS>& reader, const JournalFormat& expected) {
    MemoryReplay<MemoryType> r = replayer();
    memory_.batch([&] {
      load_ = reader.read(expected, [&](const JournalEvent& e) {
        if (e.kind == JournalEvent::Kind::Evidence)
          keep_evidence(e);
        else
          r.apply(e);
        history_.apply(e);
      });
    });
    if (load_.verdict.kind == JournalVerdict::Kind::Refused) throw JournalError(path_, load_.verdict);
    clock_.observe(load_.latest);
  }

  template <class F>
  void for_each_evidence_event(F&& f) const {
    std::vector<float> values;
    for (std::size_t off = 0; off < evidence_frames_.size();) {
      const FrameDecode d =
          decode_frame(std::span(evidence_frames_).subspan(off), memory_.dim(), kJournalVersion, values);
      FEELER_ASSERT(d.status == JournalVerdict::Kind::Ok);
      f(d.event);
      off += d.bytes;
    }
  }

  void keep_evidence(const JournalEvent& e) {
    append_frame(evidence_frames_, e);
    ++evidence_count_;
  }

  // Applies checked, journalled events to the memory, the ledger, the history and the evidence. Adds and removals
  // change what the memory is fitted to, and each may refit it (an add with probability about fit_sample / size
  // once the memory holds more): when there are more of them than size / fit_sample, one fit at the end, as a
  // replay does, costs less (a peer's thousand records are not a thousand fits). One of them, or relabels and
  // evidence, keep the incremental update. Either way, the same memory.
  void apply(std::span<const JournalEvent> events) {
    MemoryReplay<MemoryType> r = replayer();
    const auto each = [&] {
      for (const JournalEvent& e : events) {
        if (e.kind == JournalEvent::Kind::Evidence)
          keep_evidence(e);
        else
          r.apply(e);
        history_.apply(e);
      }
    };
    const auto changes =
        static_cast<std::size_t>(std::count_if(events.begin(), events.end(), [](const JournalEvent& e) {
          return e.kind == JournalEvent::Kind::Add || e.kind == JournalEvent::Kind::Remove;
        }));
    if (changes > 1 && changes >= (memory_.size() + changes) / memory_.settings().fit_sample)
      memory_.batch(each);
    else
      each();
  }

  // ---- write discipline: validate, append (and sync), then apply -------------------------------------------
  void refuse_if_failed(const std::string& what) const {
    if (!failure_.empty())
      throw JournalError(what + " was not stored: memory journal '" + path_ + "' refuses writes since " + failure_ +
                         "; reopen it");
  }

  // Writes one change's frames, then applies them and moves the clock to `clock`. When the writer could not cut
  // a failed write back, or a sync failed, the journal is rewritten from the memory, which does not hold the
  // change yet; failing that, writes stop.
  void commit(std::span<const JournalEvent> events, const std::string& what, const HybridClock& clock) {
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
    apply(events);
    clock_ = clock;
  }

  void rewrite_after(const std::string& cause) {
    try {
      if (!replace_file()) failure_ = cause + ", and then " + failure_;
    } catch (const JournalError& e) {
      failure_ = cause + ", and rewriting the journal from the memory failed: " + e.what();
    }
  }

  // Writes the compaction of the memory (and the evidence) to a new file renamed over the journal, and follows
  // it. Throws when nothing changed; false (and writes refused) when the rename happened but the directory sync
  // failed.
  bool replace_file() {
    const std::vector<JournalEvent> events = compaction_events(memory_, ledger_);
    auto r = Writer::write_atomically_bytes(real_path_, encode_header(format_), events, evidence_frames_, fs_);
    writer_->abandon();  // the old file is unlinked: syncing it would buy nothing
    writer_.emplace(std::move(r.file), r.end, memory_.dim(), journal_);
    history_ = {};
    for (const JournalEvent& e : events) history_.apply(e);
    for_each_evidence_event([&](const JournalEvent& e) { history_.apply(e); });
    if (r.directory_error.empty()) return true;
    failure_ = "the journal was replaced but " + r.directory_error + " (the rename might not survive a power cut)";
    return false;
  }

  // Moves what follows the last valid frame to a side file (a zero-filled tail holds nothing to keep). Returns
  // why writes must be refused, or nothing. A side file that could not be written whole is removed.
  std::string set_tail_aside(const BasicJournalReader<FS>& reader) {
    JournalTail& t = load_.tail;
    const std::span<const unsigned char> bytes = reader.bytes().subspan(t.offset);
    if (detail::all_zero(bytes.data(), bytes.size())) return {};
    detail::File<FS> q;
    try {
      q = detail::File<FS>::create_numbered(real_path_, ".quarantine-" + std::to_string(t.offset), fs_);
      q.write_all(bytes.data(), bytes.size());
      q.sync();
      detail::sync_parent_dir(fs_, q.path());
      t.quarantine_path = q.path();
    } catch (const JournalError& e) {
      t.quarantine_error = e.what();
      if (q.is_open()) {
        const std::string partial = q.path();
        q.close();
        detail::remove_file(fs_, partial);
      }
      return "the journal's tail at byte " + std::to_string(t.offset) + " could not be set aside (" +
             t.quarantine_error + "), so it is left in place";
    }
    return {};
  }

  std::string cut_tail(detail::File<FS>& file) {
    try {
      file.truncate(load_.tail.offset);  // appending after it would bury every later record
      file.sync();
    } catch (const JournalError& e) {
      return "the journal's tail at byte " + std::to_string(load_.tail.offset) + " could not be cut off (" +
             std::string(e.what()) + ")";
    }
    return {};
  }

  // Format 2 to format 3: the original is kept as `<path>.v2` (a hard link, or a copy), then the journal is
  // replaced by the same frames behind a format 3 header (without the tail, which was set aside).
  typename Writer::Replacement convert(const BasicJournalReader<FS>& reader) {
    const std::string original = real_path_ + ".v" + std::to_string(load_.version);
    if (detail::file_exists(original))
      throw JournalError("converting '" + path_ + "' to format 3: '" + original +
                         "' exists already; move it away first");
    if (::link(real_path_.c_str(), original.c_str()) != 0) {
      detail::File<FS> copy = detail::File<FS>::create_new(original, fs_);
      if (!copy.is_open()) throw JournalError("cannot create '" + original + "'");
      copy.write_all(reader.bytes().data(), reader.bytes().size());
      copy.sync();
    }
    detail::sync_parent_dir(fs_, original);
    const auto frames = reader.bytes().subspan(load_.header_bytes, load_.valid_bytes - load_.header_bytes);
    auto r = Writer::write_atomically_bytes(real_path_, encode_header(format_), {}, frames, fs_);
    if (!r.directory_error.empty()) throw JournalError(r.directory_error);
    load_.original = original;
    return r;
  }

  JournalEvent removal(RecordId id, double timestamp_s, const EventTime& time) const {
    const auto info = ledger_.info(id);
    return JournalEvent{.kind = JournalEvent::Kind::Remove,
                        .id = id,
                        .timestamp_s = timestamp_s,
                        .origin = info->origin,
                        .origin_id = info->origin_id,
                        .time = time};
  }

  void trim_to_capacity() {
    const std::size_t cap = memory_.settings().capacity;
    while (cap != 0 && memory_.size() > cap) {
      const RecordId victim = *memory_.eviction_for_trim();
      HybridClock clock = clock_;
      const JournalEvent e = removal(victim, 0.0, clock.tick(0.0));
      commit(std::span(&e, 1), "the eviction of record " + std::to_string(victim), clock);
    }
  }

  std::string path_, real_path_;
  JournalFormat format_;
  MemoryType memory_;
  JournalWriterSettings journal_;
  FS fs_;
  BasicJournalLock<FS> lock_;  // declared before the writer: released after its last sync
  std::optional<Writer> writer_;
  std::string failure_;
  JournalLoad load_;
  JournalLedger ledger_;
  detail::HistoryCheck history_;  // what the reader would check next: the file's history as written
  HybridClock clock_;
  std::vector<unsigned char> evidence_frames_;  // every Evidence frame, encoded: compaction copies them
  std::size_t evidence_count_ = 0;
};

}  // namespace feeler
