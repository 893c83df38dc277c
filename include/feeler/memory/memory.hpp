// The experience memory: records, k-NN recall by the paper's vote, corrections, bounded capacity (paper II.D).
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/memory/brute_force_index.hpp"
#include "feeler/memory/detail/rank.hpp"
#include "feeler/memory/detail/top_k.hpp"
#include "feeler/memory/metric.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

/// What `Memory::add` did.
struct AddResult {
  RecordId id = 0;                  ///< the new record
  std::optional<RecordId> evicted;  ///< the record dropped to respect the capacity, if any
};

/// `Metric` ranks records; `Index` (BruteForceIndex or KdTreeIndex) finds the k nearest. Move-only.
/// Const members (recall, leave-one-out) may run concurrently; changes may not overlap with anything.
template <Metric M = WeightedL1, template <class> class Index = BruteForceIndex>
class Memory {
 public:
  using MetricType = M;
  using IndexType = Index<M>;

  struct Settings {
    std::size_t dim = 56;  ///< descriptor dimension, 4 x lines (paper: 16 x 14 grid -> 56)
    std::size_t k = 5;     ///< neighbours per recall (not in the paper)
    /// 0 keeps every record (the paper). Otherwise at most `capacity` records (>= 2): before a record is added
    /// to a full memory, the oldest (lowest id) record of the label that would then hold more records is evicted;
    /// on equal counts the older of the two labels' oldest records goes. Both labels stay represented as long as
    /// both were ever added. (Not in the paper.)
    std::size_t capacity = 0;
    typename IndexType::Settings index{};
  };

  Memory() : Memory(Settings{}) {}
  explicit Memory(const Settings& s) requires std::constructible_from<M, std::size_t> : Memory(s, M(s.dim)) {}
  Memory(const Settings& s, M metric)
      : settings_(validated(s)),
        core_(std::make_unique<Core>(Core{RecordStore(s.dim), std::move(metric)})),
        index_(core_->store, core_->metric, s.index) {}

  const Settings& settings() const { return settings_; }
  const M& metric() const { return core_->metric; }
  const RecordStore& store() const { return core_->store; }
  const IndexType& index() const { return index_; }
  std::size_t dim() const { return settings_.dim; }
  std::size_t size() const { return core_->store.size(); }
  bool empty() const { return size() == 0; }
  std::size_t count(Label l) const { return core_->store.count(l); }
  /// The id the next `add` will assign.
  RecordId next_id() const { return next_id_; }

  /// The record that `add(..., label)` would evict now, if any (the journal writes it down first).
  std::optional<RecordId> eviction_victim(Label label) const {
    const RecordStore& st = core_->store;
    if (settings_.capacity == 0 || st.size() < settings_.capacity) return std::nullopt;
    return victim_for(st.count(Label::Traversable) + (label == Label::Traversable),
                      st.count(Label::NotTraversable) + (label == Label::NotTraversable));
  }
  /// The record the eviction rule drops first from the records as they are (used to trim a reloaded memory
  /// whose capacity shrank); nullopt when empty.
  std::optional<RecordId> surplus_victim() const {
    if (empty()) return std::nullopt;
    return victim_for(count(Label::Traversable), count(Label::NotTraversable));
  }

  /// Stores a checked descriptor (dim values in [0,1]) with a label that is not Unknown.
  AddResult add(std::span<const float> descriptor, Label label, double timestamp_s, Source source = Source::Probe) {
    detail::check_descriptor(descriptor, dim(), "Memory::add");
    FEELER_CHECK(label != Label::Unknown, "Memory::add", "cannot store a record labelled Unknown");
    AddResult r;
    r.evicted = eviction_victim(label);
    if (r.evicted) remove_slot(*core_->store.find(*r.evicted));
    r.id = next_id_;
    restore(Provenance{next_id_, timestamp_s, source, 0}, descriptor, label);
    return r;
  }

  /// Correction (e.g. the robot got stuck in something judged traversable): same id, new label.
  /// Throws when `id` is not a live record.
  void relabel(RecordId id, Label label) {
    FEELER_CHECK(label != Label::Unknown, "Memory::relabel", "cannot relabel to Unknown");
    const auto slot = core_->store.find(id);
    FEELER_CHECK(slot.has_value(), "Memory::relabel", "no record with id " + std::to_string(id));
    core_->store.set_label(*slot, label);
  }

  /// Forgets record `id`; throws when it is not a live record.
  void remove(RecordId id) {
    const auto slot = core_->store.find(id);
    FEELER_CHECK(slot.has_value(), "Memory::remove", "no record with id " + std::to_string(id));
    remove_slot(*slot);
  }

  std::optional<Record> find(RecordId id) const {
    const auto slot = core_->store.find(id);
    if (!slot) return std::nullopt;
    return core_->store.record(*slot);
  }

  /// Re-inserts a record with its original provenance (journal replay): ids must increase, no eviction.
  void restore(const Provenance& p, std::span<const float> descriptor, Label label) {
    core_->store.append(descriptor, label, p);
    next_id_ = std::max(next_id_, p.id + 1);
    index_.sync();
  }
  /// Never hands out ids below `id` (ids of evicted records stay retired across compaction).
  void reserve_ids(RecordId id) { next_id_ = std::max(next_id_, id); }

  Recall recall(std::span<const float> query) const { return recall(query, settings_.k); }

  /// The k nearest records voted by the paper's rule (see `vote`). k = 0 is refused.
  Recall recall(std::span<const float> query, std::size_t k) const {
    detail::check_descriptor(query, dim(), "Memory::recall");
    FEELER_CHECK(k >= 1, "Memory::recall", "k must be >= 1");
    return recall_unchecked(query.data(), k, IndexType::no_slot);
  }

  /// Recall as if record at `slot` were absent (leave-one-out); the query is trusted to be valid.
  Recall recall_unchecked(const float* query, std::size_t k, std::size_t skip_slot) const {
    detail::TopK top(k);
    index_.search(core_->store, core_->metric, query, top, skip_slot);
    std::vector<Neighbor> neighbors;
    neighbors.reserve(top.sorted().size());
    for (const detail::Candidate& c : top.sorted()) {
      const float d = detail::rank_to_distance(core_->metric, c.acc);
      neighbors.push_back(Neighbor{c.id, core_->store.label(c.slot), 1.0f - d, d});
    }
    return vote(std::move(neighbors), k);
  }

 private:
  struct Core {
    RecordStore store;
    M metric;
  };

  static const Settings& validated(const Settings& s) {
    DescriptorLayout{s.dim}.validate("Memory");
    FEELER_CHECK(s.k >= 1, "Memory", "k must be >= 1");
    FEELER_CHECK(s.capacity == 0 || s.capacity >= 2, "Memory",
                 "capacity must be 0 (keep everything) or >= 2 (room for both labels)");
    return s;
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

  void remove_slot(std::size_t slot) {
    core_->store.remove(slot);
    core_->store.compact_if_sparse();
    index_.sync();
  }

  Settings settings_;
  std::unique_ptr<Core> core_;  // on the heap: the index points into it, moves must not
  IndexType index_;
  RecordId next_id_ = 1;
};

}  // namespace feeler
