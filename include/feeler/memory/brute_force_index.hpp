// Exact k-nearest-neighbour search by one pass over the contiguous descriptors, the default index (paper II.D).
#pragma once

#include <cstddef>
#include <limits>

#include "feeler/memory/detail/accumulate.hpp"
#include "feeler/memory/detail/rank.hpp"
#include "feeler/memory/detail/top_k.hpp"
#include "feeler/memory/metric.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

/// Works with any Metric. At 56 dimensions it is as fast as the kd-tree or faster (see bench/memory.cpp):
/// the pass is bound by memory bandwidth, so a recall costs about one streaming read of the descriptors.
template <Metric M>
class BruteForceIndex {
 public:
  static constexpr const char* name = "brute_force";
  struct Settings {};
  static constexpr std::size_t no_slot = std::numeric_limits<std::size_t>::max();

  BruteForceIndex() = default;
  BruteForceIndex(const RecordStore&, const M&, const Settings&) {}

  /// Called after every change to the store; nothing to maintain.
  void sync() {}

  /// Offers every live record except `skip_slot` to `top`.
  void search(const RecordStore& store, const M& metric, const float* query, detail::TopK& top,
              std::size_t skip_slot = no_slot) const {
    search_range(store, metric, query, top, 0, store.slots(), skip_slot);
  }

  /// The same over slots [first, last); the kd-tree index uses it for its unindexed tail.
  static void search_range(const RecordStore& store, const M& metric, const float* query, detail::TopK& top,
                           std::size_t first, std::size_t last, std::size_t skip_slot = no_slot) {
    const std::size_t dim = store.dim();
    const float* row = store.data() + first * dim;
    float threshold = top.threshold();
    // Rare path: only candidates that can enter the k best touch the side arrays.
    auto consider = [&](float r, std::size_t s) {
      if (r <= threshold && store.alive(s) && s != skip_slot) {
        top.offer(r, store.id(s), s);
        threshold = top.threshold();
      }
    };
    // Software prefetch ~16 records ahead: measured 15-20 % faster than leaving it to the hardware
    // prefetcher once the descriptors no longer fit in L2 (bench/memory.cpp).
    constexpr std::size_t ahead = 16;
    std::size_t s = first;
    if constexpr (PairedMetric<M>) {
      for (; s + 2 <= last; s += 2, row += 2 * dim) {
        if (s + ahead + 2 <= last) detail::prefetch(row + ahead * dim, 2 * dim);
        float r0, r1;
        metric.accumulate_pair(query, row, row + dim, dim, r0, r1);
        consider(r0, s);
        consider(r1, s + 1);
      }
    }
    for (; s < last; ++s, row += dim) {
      if (s + ahead + 1 <= last) detail::prefetch(row + ahead * dim, dim);
      consider(detail::rank_value(metric, query, row, dim), s);
    }
  }
};

}  // namespace feeler
