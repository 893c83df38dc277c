// A nanoflann kd-tree index over the memory that accepts records as they arrive (paper II.D).
#pragma once

// The tree covers a prefix of the slots, newer records form a brute-forced tail, and the tree is rebuilt
// when the tail grows.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "feeler/core/check.hpp"
#include "feeler/core/nanoflann.hpp"
#include "feeler/memory/brute_force_index.hpp"
#include "feeler/memory/detail/top_k.hpp"
#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

namespace detail {

/// nanoflann's dataset adaptor over the first `count` slots of a store.
struct StoreSource {
  const RecordStore* store = nullptr;
  std::size_t count = 0;
  std::size_t kdtree_get_point_count() const { return count; }
  float kdtree_get_pt(std::size_t slot, std::size_t d) const { return store->descriptor(slot)[d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

/// nanoflann's metric adaptor (evalMetric / accum_dist) over a SeparableMetric; extra tree
/// constructor arguments reach it, which is how the metric's weights get in.
template <class M>
struct NanoflannMetric {
  using ElementType = float;
  using DistanceType = float;
  const StoreSource& source;
  const M* metric;
  NanoflannMetric(const StoreSource& s, const M* m) : source(s), metric(m) {}
  float evalMetric(const float* a, std::uint32_t slot, std::size_t dim) const {
    return metric->accumulate(a, source.store->descriptor(slot), dim);
  }
  template <class U, class V>
  float accum_dist(U a, V b, std::size_t i) const {
    return metric->term(static_cast<float>(a), static_cast<float>(b), i);
  }
};

/// nanoflann result set feeding a TopK: skips removed slots, and widens the pruning bound by a relative
/// 1e-4 so rounding in nanoflann's incremental bounds never drops a record tied with the k-th.
struct TreeResults {
  using DistanceType = float;  // DistanceType, IndexType and sort(): what nanoflann >= 1.5 asks of a result set
  using IndexType = std::uint32_t;
  TopK& top;
  const RecordStore& store;
  std::size_t skip_slot;
  float worstDist() const {
    const float t = top.threshold();
    return std::isinf(t) ? std::numeric_limits<float>::max() : t + 1e-4f * t + 1e-30f;
  }
  bool addPoint(float acc, std::uint32_t slot) {
    if (store.alive(slot) && slot != skip_slot) top.offer(acc, store.id(slot), store.label(slot));
    return true;
  }
  bool full() const { return top.full(); }
  void sort() {}  // the TopK is kept sorted
};

}  // namespace detail

template <Metric M>
class KdTreeIndex {
  static_assert(SeparableMetric<M>,
                "feeler::KdTreeIndex needs a SeparableMetric (term, accumulate, to_distance): a kd-tree prunes with "
                "per-dimension terms. Use feeler::BruteForceIndex with this metric.");

 public:
  static constexpr const char* name = "kdtree";
  struct Settings {
    /// Rebuild when the unindexed tail exceeds max(min_tail, tail_fraction x indexed records)
    /// (not in the paper; amortises the O(n log n) build against the tail's brute-force cost).
    std::size_t min_tail = 256;
    float tail_fraction = 0.125f;
    std::size_t leaf_max_size = 16;  ///< nanoflann leaf size (not in the paper)

    void validate() const {
      FEELER_CHECK(std::isfinite(tail_fraction) && tail_fraction > 0.0f, "KdTreeIndex", "tail_fraction must be > 0");
      FEELER_CHECK(leaf_max_size >= 1, "KdTreeIndex", "leaf_max_size must be >= 1");
    }
  };

  /// `store` and `metric` must outlive the index and stay at their addresses (the Memory keeps them on the heap).
  KdTreeIndex(const RecordStore& store, const M& metric, const Settings& s = {}) : settings_(s), metric_(&metric) {
    s.validate();
    FEELER_CHECK(store.slots() < std::numeric_limits<std::uint32_t>::max(), "KdTreeIndex", "too many records");
    tree_ = std::make_unique<Tree>();
    tree_->source.store = &store;
    sync();
  }

  std::size_t indexed() const { return tree_->source.count; }
  std::size_t rebuilds() const { return rebuilds_; }
  /// Heap bytes of the tree itself (nodes and index permutation); the descriptors stay in the store.
  std::size_t tree_bytes() const { return tree_->kd ? tree_->kd->usedMemory(*tree_->kd) : 0; }

  /// Called after every change to the store: rebuilds when slots moved or the tail grew too long.
  void sync() {
    const RecordStore& store = *tree_->source.store;
    FEELER_CHECK(store.slots() < std::numeric_limits<std::uint32_t>::max(), "KdTreeIndex", "too many records");
    const std::size_t n = store.slots();
    const std::size_t tail = n - std::min(n, tree_->source.count);
    const auto limit =
        std::max(settings_.min_tail, static_cast<std::size_t>(settings_.tail_fraction * static_cast<float>(indexed())));
    if (store.generation() == generation_ && n >= indexed() && tail <= limit) return;
    rebuild();
  }

  void rebuild() {
    const RecordStore& store = *tree_->source.store;
    tree_->source.count = store.slots();
    generation_ = store.generation();
    tree_->kd =
        std::make_unique<KdTree>(store.dim(), tree_->source, nano::tree_parameters(settings_.leaf_max_size), metric_);
    ++rebuilds_;
  }

  /// The MemoryIndex search. nanoflann allocates its per-search distance vector for a run-time dimension,
  /// so unlike the brute-force index this one allocates once per search.
  std::size_t search(const float* query, std::span<Neighbor> out, std::size_t skip_slot = kNoSlot) const {
    const RecordStore& store = *tree_->source.store;
    detail::TopK top(out);
    if (top.k() == 0) return 0;
    if (indexed() > 0) {
      detail::TreeResults results{top, store, skip_slot};
      tree_->kd->findNeighbors(results, query, nano::search_parameters());
    }
    detail::scan_records(store, *metric_, query, top, indexed(), store.slots(), skip_slot);
    return top.finish([this](float rank) { return metric_->to_distance(rank); });
  }

 private:
  using KdTree =
      nanoflann::KDTreeSingleIndexAdaptor<detail::NanoflannMetric<M>, detail::StoreSource, -1, std::uint32_t>;
  struct Tree {
    detail::StoreSource source;  // the tree keeps a reference to it: heap-allocated so moves keep it valid
    std::unique_ptr<KdTree> kd;
  };

  Settings settings_;
  const M* metric_;
  std::unique_ptr<Tree> tree_;
  std::uint64_t generation_ = 0;
  std::size_t rebuilds_ = 0;
};

}  // namespace feeler
