// The experience memory: records, k-NN recall by the paper's vote, corrections, bounded capacity (paper II.D).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/memory/brute_force_index.hpp"
#include "feeler/memory/index.hpp"
#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/memory/similarity.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

/// Upper bound on k (not in the paper): a typo must not ask for a gigabyte of neighbours.
inline constexpr std::size_t kMaxNeighbors = 4096;

namespace detail {

/// The seeded order in which records enter the fit samples: a hash of the id, so the sample is a function of
/// the set of live records, not of the order they came in.
inline std::uint64_t sample_key(RecordId id, std::uint64_t seed) {
  std::uint64_t z = id ^ (seed * 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}  // namespace detail

/// `Metric` ranks records, `Index` finds the k nearest (a MemoryIndex: BruteForceIndex, KdTreeIndex or yours),
/// `Sim` turns distances into the similarities the vote sums. The default is the robot's: a weighted L1 over
/// the descriptor's blocks with scales learned from the records, and an exponential similarity relative to the
/// memory's spread. `PaperMemory` below is the paper's (weighted L1, 1 - d). Move-only. Const members (recall)
/// may run concurrently; changes may not overlap with anything.
template <Metric M = ScaledL1, template <class> class Index = BruteForceIndex, Similarity Sim = ExponentialSimilarity>
class Memory {
  static_assert(MemoryIndex<Index<M>, M>, "Memory's Index<M> must model feeler::MemoryIndex (memory/index.hpp)");

 public:
  using MetricType = M;
  using IndexType = Index<M>;
  using SimilarityType = Sim;

  struct Settings {
    DescriptorLayout layout{};  ///< the descriptor's (`descriptor.layout()`): dimension and blocks; required
    std::size_t k = 5;          ///< neighbours per recall (paper: Table II uses 5; 1 to kMaxNeighbors)
    /// 0 keeps every record (the paper). Otherwise at most `capacity` records (>= 2): before a record is added
    /// to a full memory, the oldest (lowest id) record of the label that would then hold more records is evicted;
    /// on equal counts the older of the two labels' oldest records goes. Both labels stay represented as long as
    /// both were ever added. (Not in the paper.)
    std::size_t capacity = 0;
    typename IndexType::Settings index{};
    /// The spread and a FittedMetric are estimated from the live records whose seeded hash of the id is
    /// smallest: `fit_sample` of them fit the metric, the first `spread_sample` of those the spread (all
    /// records when there are fewer). Not in the paper.
    std::size_t fit_sample = 1024;
    std::size_t spread_sample = 64;
    /// Below this many live records the memory fits nothing: the metric keeps its nominal scales and there is no
    /// spread, so only exact duplicates are familiar (two or three records give no scale: their own distances
    /// would make everything else look near). Not in the paper.
    std::size_t min_fit_records = 8;
    std::uint64_t sample_seed = 1;
    float min_spread = 1e-6f;  ///< floor of the spread, in the metric's units (s > 0 even for duplicates)
  };

  explicit Memory(const DescriptorLayout& layout) requires std::constructible_from<M, const DescriptorLayout&>
      : Memory(Settings{.layout = layout}) {}
  explicit Memory(const Settings& s) requires std::constructible_from<M, const DescriptorLayout&>
      : Memory(s, M(validated(s).layout)) {}
  Memory(const Settings& s, M metric, Sim similarity = Sim{})
      : settings_(validated(s)),
        core_(std::make_unique<Core>(Core{RecordStore(s.layout.dimension), std::move(metric)})),
        index_(core_->store, core_->metric, s.index),
        similarity_(std::move(similarity)) {
    refit();
  }

  const Settings& settings() const { return settings_; }
  const DescriptorLayout& layout() const { return settings_.layout; }
  const M& metric() const { return core_->metric; }
  const Sim& similarity() const { return similarity_; }
  const RecordStore& store() const { return core_->store; }
  const IndexType& index() const { return index_; }
  std::size_t dim() const { return settings_.layout.dimension; }
  std::size_t size() const { return core_->store.size(); }
  bool empty() const { return size() == 0; }
  std::size_t count(Label l) const { return core_->store.count(l); }
  /// The id the next `add` will assign.
  RecordId next_id() const { return next_id_; }
  /// The median distance between a sampled record and its nearest other record (positive distances only,
  /// floored at min_spread): the unit of novelty and of a similarity relative to the spread. 0 until two distinct
  /// records exist: such a memory has no scale, so only an exact duplicate recalls with similarity 1 (the rest 0,
  /// novelty infinite) under a similarity that uses the spread. Updated by every add and remove; a function of
  /// the live records only.
  float spread() const { return spread_; }
  /// Whether recalls depend on more than the neighbours themselves (a fitted metric, or a similarity relative
  /// to the spread): leave-one-out must then refit without the held-out records.
  static constexpr bool fits_to_records = FittedMetric<M> || similarity_uses_spread_v<Sim>;

  /// Stores a checked descriptor (dim finite values) with a label that is Traversable or NotTraversable.
  AddResult add(std::span<const float> descriptor, Label label, double timestamp_s, Source source = Source::Probe) {
    check_new(descriptor, label, timestamp_s, source, "Memory::add");
    AddResult r;
    r.evicted = eviction_victim(label);
    if (r.evicted) remove_record(*r.evicted);
    r.id = next_id_;
    append(Provenance{next_id_, timestamp_s, source, 0}, descriptor, label);
    return r;
  }

  /// Many records at once (loading): the same records, ids and evictions as one `add` each, but the metric
  /// and the spread are fitted once at the end. `descriptors` holds labels.size() descriptors back to back.
  std::vector<AddResult> add_many(std::span<const float> descriptors, std::span<const Label> labels, double timestamp_s,
                                  Source source = Source::Probe) {
    FEELER_CHECK(descriptors.size() == labels.size() * dim(), "Memory::add_many",
                 "descriptors must hold labels.size() x dim values");
    for (std::size_t i = 0; i < labels.size(); ++i)
      check_new(descriptors.subspan(i * dim(), dim()), labels[i], timestamp_s, source, "Memory::add_many");
    std::vector<AddResult> out(labels.size());
    const bool was_held = std::exchange(held_, true);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      out[i].evicted = eviction_victim(labels[i]);
      if (out[i].evicted) remove_record(*out[i].evicted);
      out[i].id = next_id_;
      append(Provenance{next_id_, timestamp_s, source, 0}, descriptors.subspan(i * dim(), dim()), labels[i]);
    }
    held_ = was_held;
    refit();
    return out;
  }

  /// Correction (e.g. the robot got stuck in something judged traversable): same id, new label. The memory
  /// counts it in the record's provenance; a PersistentMemory also journals the time and the source.
  /// Throws when `id` is not a live record.
  void relabel(RecordId id, Label label, double timestamp_s, Source source = Source::Stuck) {
    detail::check_record_label(label, "Memory::relabel");
    detail::check_source(source, "Memory::relabel");
    FEELER_CHECK(!std::isnan(timestamp_s), "Memory::relabel", "timestamp_s must not be NaN");
    const auto slot = core_->store.find(id);
    FEELER_CHECK(slot.has_value(), "Memory::relabel", "no record with id " + std::to_string(id));
    core_->store.set_label(*slot, label);
  }

  /// Forgets record `id`; throws when it is not a live record.
  void remove(RecordId id) {
    FEELER_CHECK(core_->store.find(id).has_value(), "Memory::remove", "no record with id " + std::to_string(id));
    remove_record(id);
  }

  std::optional<Record> find(RecordId id) const {
    const auto slot = core_->store.find(id);
    if (!slot) return std::nullopt;
    return core_->store.record(*slot);
  }

  Recall recall(std::span<const float> query) const { return recall(query, settings_.k); }

  /// The k nearest records voted by the paper's rule (see `vote`). k must be in [1, kMaxNeighbors].
  Recall recall(std::span<const float> query, std::size_t k) const {
    Recall r;
    recall_into(query, r, k);
    return r;
  }

  /// As recall(), into `out`: once `out` has held k neighbours, a recall allocates nothing (brute force).
  void recall_into(std::span<const float> query, Recall& out) const { recall_into(query, out, settings_.k); }
  void recall_into(std::span<const float> query, Recall& out, std::size_t k) const {
    detail::check_descriptor(query, dim(), "Memory::recall");
    check_k(k, "Memory::recall");
    recall_skipping(query.data(), k, kNoSlot, out);
  }

  /// As recall_into, as if the record in store slot `skip_slot` were absent (leave-one-out without a copy; kNoSlot
  /// skips nothing). The fits (scales, spread) are the memory's, held-out record included.
  void recall_without(std::span<const float> query, std::size_t skip_slot, Recall& out, std::size_t k) const {
    detail::check_descriptor(query, dim(), "Memory::recall_without");
    check_k(k, "Memory::recall_without");
    recall_skipping(query.data(), k, skip_slot, out);
  }

  // ---- what a journal's replay and an evaluation's folds need (persistence/replay.hpp) --------------------

  /// Throws InvalidArgument (naming `where`) when `add` would refuse these arguments; changes nothing.
  void check_add(std::span<const float> descriptor, Label label, double timestamp_s, Source source,
                 const char* where = "Memory::add") const {
    check_new(descriptor, label, timestamp_s, source, where);
  }
  /// The record `add(..., label)` would evict now to respect the capacity, if any (a journal writes the
  /// eviction down before the add).
  std::optional<RecordId> eviction_for(Label label) const { return eviction_victim(label); }
  /// The record the eviction rule drops first from the records as they are (to trim a memory whose capacity is
  /// below its size); nullopt when empty.
  std::optional<RecordId> eviction_for_trim() const { return surplus_victim(); }

  /// Stores a record under its own id and provenance (a replayed or copied record): ids must increase and stay
  /// below kLastRecordId; the descriptor, label and source are checked as `add` checks them. No eviction: a
  /// replay applies the evictions its journal holds.
  void restore(const Provenance& p, std::span<const float> descriptor, Label label) {
    FEELER_CHECK(p.id < kLastRecordId, "Memory::restore",
                 "record id " + std::to_string(p.id) + " leaves no id for the next");
    FEELER_CHECK(!std::isnan(p.timestamp_s), "Memory::restore", "timestamp_s must not be NaN");
    append(p, descriptor, label);
  }
  /// Ids below `next` are never handed out (they were, in a history this memory was rebuilt from).
  void reserve_ids(RecordId next) { next_id_ = std::max(next_id_, next); }
  /// Runs `changes` (any adds, restores, relabels and removals) and fits the metric and the spread once at the
  /// end instead of after each change: the same memory, in one fit (replay, evaluation folds). Nested batches
  /// fit once, at the end of the outermost.
  template <class F>
  void batch(F&& changes) {
    const bool was_held = std::exchange(held_, true);
    try {
      changes();
    } catch (...) {
      held_ = was_held;
      if (!held_) refit();
      throw;
    }
    held_ = was_held;
    if (!held_) refit();
  }

 private:
  struct Core {
    RecordStore store;
    M metric;
  };

  static const Settings& validated(const Settings& s) {
    s.layout.validate("Memory::Settings::layout (pass the descriptor's layout())");
    check_k(s.k, "Memory");
    FEELER_CHECK(s.capacity == 0 || s.capacity >= 2, "Memory",
                 "capacity must be 0 (keep everything) or >= 2 (room for both labels)");
    FEELER_CHECK(s.fit_sample >= 2 && s.spread_sample >= 1 && s.spread_sample <= s.fit_sample, "Memory",
                 "need fit_sample >= 2 and 1 <= spread_sample <= fit_sample");
    FEELER_CHECK(s.min_fit_records >= 2 && s.min_fit_records <= s.fit_sample, "Memory",
                 "need 2 <= min_fit_records <= fit_sample");
    FEELER_CHECK(std::isfinite(s.min_spread) && s.min_spread > 0, "Memory", "min_spread must be finite and > 0");

    return s;
  }
  static void check_k(std::size_t k, const char* where) {
    FEELER_CHECK(k >= 1 && k <= kMaxNeighbors, where, "k must be in [1, 4096], got " + std::to_string(k));
  }
  void check_new(std::span<const float> d, Label label, double timestamp_s, Source source, const char* where) const {
    detail::check_descriptor(d, dim(), where);
    detail::check_record_label(label, where);
    detail::check_source(source, where);
    FEELER_CHECK(!std::isnan(timestamp_s), where, "timestamp_s must not be NaN");
    FEELER_CHECK(next_id_ < kLastRecordId, where, "record ids are exhausted");
  }

  void recall_skipping(const float* query, std::size_t k, std::size_t skip_slot, Recall& out) const {
    out.k_requested = k;
    out.neighbors.resize(k);
    const std::size_t n = index_.search(query, std::span<Neighbor>(out.neighbors), skip_slot);
    out.neighbors.resize(n);
    constexpr float inf = std::numeric_limits<float>::infinity();
    const bool scaled = spread_ > 0;  // see spread(): without one, only duplicates are known
    for (Neighbor& nb : out.neighbors) {
      if (scaled || !similarity_uses_spread_v<Sim>)
        nb.similarity = similarity_.similarity(nb.distance, scaled ? spread_ : 1.0f);
      else
        nb.similarity = nb.distance == 0 ? 1.0f : 0.0f;
    }
    out.spread = spread_;
    const float nearest = n ? out.neighbors.front().distance : inf;
    out.novelty = nearest == 0 ? 0.0f : scaled ? nearest / spread_ : inf;
    vote(out);
  }

  // The record that `add(..., label)` would evict now, if any (the journal writes it down first).
  std::optional<RecordId> eviction_victim(Label label) const {
    const RecordStore& st = core_->store;
    if (settings_.capacity == 0 || st.size() < settings_.capacity) return std::nullopt;
    return victim_for(st.count(Label::Traversable) + (label == Label::Traversable),
                      st.count(Label::NotTraversable) + (label == Label::NotTraversable));
  }
  // The record the eviction rule drops first from the records as they are (trims a reloaded memory whose
  // capacity shrank); nullopt when empty.
  std::optional<RecordId> surplus_victim() const {
    if (empty()) return std::nullopt;
    return victim_for(count(Label::Traversable), count(Label::NotTraversable));
  }
  // Oldest record of the label with more records (t traversable, n not); equal counts: the older of the two.
  RecordId victim_for(std::size_t t, std::size_t n) const {
    const RecordStore& st = core_->store;
    std::optional<std::size_t> slot;
    if (t != n) {
      slot = st.oldest(t > n ? Label::Traversable : Label::NotTraversable);
    } else {
      const auto a = st.oldest(Label::Traversable), b = st.oldest(Label::NotTraversable);
      slot = !a ? b : !b ? a : (st.id(*a) < st.id(*b) ? a : b);
    }
    FEELER_ASSERT(slot.has_value());
    return st.id(*slot);
  }

  // ---- records, and what is fitted to them ---------------------------------------------------------------
  // The fit sample is the live records with the smallest sample keys (at most fit_sample); its first
  // spread_sample records are the spread members, each with the distance to its nearest other live record.
  // Every change updates them so that they equal a refit from scratch (tests/memory/spread.cpp checks it):
  // cheaply when the change leaves the sample alone, by a refit otherwise (probability ~sample / size).

  void append(const Provenance& p, std::span<const float> descriptor, Label label) {
    const std::size_t slot = core_->store.append(descriptor, label, p);
    next_id_ = std::max(next_id_, p.id + 1);
    index_.sync();
    if (held_) return;
    if (size() <= settings_.min_fit_records) return refit();  // too few before, or just enough now
    const std::uint64_t key = detail::sample_key(p.id, settings_.sample_seed);
    const bool enters = sample_.size() < settings_.fit_sample || key < sample_.back().first;
    if (enters && FittedMetric<M>) return refit();  // the metric changes: every distance does
    const float* x = core_->store.descriptor(slot);
    for (SpreadMember& m : members_) {
      const float d = core_->metric.distance(core_->store.descriptor(*core_->store.find(m.id)), x, dim());
      if (d < m.nearest || (d == m.nearest && p.id < m.nearest_id)) m.nearest = d, m.nearest_id = p.id;
    }
    if (enters) {
      const auto at = std::lower_bound(sample_.begin(), sample_.end(), std::pair{key, p.id});
      const auto rank = static_cast<std::size_t>(at - sample_.begin());
      sample_.insert(at, {key, p.id});
      if (sample_.size() > settings_.fit_sample) sample_.pop_back();
      if (rank < settings_.spread_sample) {
        members_.insert(members_.begin() + static_cast<std::ptrdiff_t>(rank), nearest_of(p.id));
        if (members_.size() > settings_.spread_sample) members_.pop_back();
      }
    }
    update_spread();
  }

  void remove_record(RecordId id) {
    RecordStore& st = core_->store;
    st.remove(*st.find(id));
    st.compact_if_sparse();
    index_.sync();
    if (held_) return;
    if (size() < settings_.min_fit_records) return refit();
    const std::uint64_t key = detail::sample_key(id, settings_.sample_seed);
    if (std::binary_search(sample_.begin(), sample_.end(), std::pair{key, id})) return refit();  // a new one enters
    for (SpreadMember& m : members_)
      if (m.nearest_id == id) m = nearest_of(m.id);
    update_spread();
  }

  struct SpreadMember {
    RecordId id = 0;
    float nearest = std::numeric_limits<float>::infinity();  ///< distance to the nearest other live record
    RecordId nearest_id = 0;
  };

  SpreadMember nearest_of(RecordId id) const {
    const std::size_t slot = *core_->store.find(id);
    Neighbor nb;
    SpreadMember m{id};
    if (index_.search(core_->store.descriptor(slot), std::span<Neighbor>(&nb, 1), slot) == 1)
      m.nearest = nb.distance, m.nearest_id = nb.id;
    return m;
  }

  // Fits the metric on the sample and measures the spread from scratch.
  void refit() {
    if (held_) return;
    const RecordStore& st = core_->store;
    sample_.clear();
    members_.clear();
    if (st.size() < settings_.min_fit_records) {  // nothing to fit yet: nominal scales, no spread
      if constexpr (FittedMetric<M>) core_->metric.fit(std::span<const float* const>{});
      spread_ = 0;
      return;
    }
    for (std::size_t s = 0; s < st.slots(); ++s)
      if (st.alive(s)) sample_.push_back({detail::sample_key(st.id(s), settings_.sample_seed), st.id(s)});
    const std::size_t m = std::min(sample_.size(), settings_.fit_sample);
    std::partial_sort(sample_.begin(), sample_.begin() + static_cast<std::ptrdiff_t>(m), sample_.end());
    sample_.resize(m);
    if constexpr (FittedMetric<M>) {
      std::vector<const float*> rows;
      rows.reserve(m);
      for (const auto& e : sample_) rows.push_back(st.descriptor(*st.find(e.second)));
      core_->metric.fit(rows);
    }
    for (std::size_t j = 0; j < std::min(m, settings_.spread_sample); ++j)
      members_.push_back(nearest_of(sample_[j].second));
    update_spread();
  }

  // The median of the members' positive, finite nearest distances, floored at min_spread; 0 when there is none.
  void update_spread() {
    std::vector<float>& d = scratch_;
    d.clear();
    for (const SpreadMember& m : members_)
      if (m.nearest > 0 && std::isfinite(m.nearest)) d.push_back(m.nearest);
    spread_ = 0;
    if (d.empty()) return;
    const std::size_t mid = d.size() / 2;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(mid), d.end());
    float median = d[mid];
    if (d.size() % 2 == 0) {
      const float lo = *std::max_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(mid));
      median = static_cast<float>(0.5 * (static_cast<double>(lo) + static_cast<double>(median)));
    }
    spread_ = std::max(median, settings_.min_spread);
  }

  Settings settings_;
  std::unique_ptr<Core> core_;  // on the heap: the index points into it, moves must not
  IndexType index_;
  Sim similarity_;
  RecordId next_id_ = 1;
  float spread_ = 0;
  bool held_ = false;                                       // inside batch(): fit once at the end
  std::vector<std::pair<std::uint64_t, RecordId>> sample_;  // the fit sample: (sample key, id), ascending
  std::vector<SpreadMember> members_;                       // the first spread_sample of it
  std::vector<float> scratch_;
};

/// The paper's memory: its weighted L1 (equal block weights by default) and similarity 1 - d. The paper's
/// experiments in the demo use it with the line histogram so their rows stay comparable.
template <template <class> class Index = BruteForceIndex>
using PaperMemory = Memory<WeightedL1, Index, OneMinusDistance>;

}  // namespace feeler
