// Exact k-nearest-neighbour search by one pass over the contiguous descriptors, the default index (paper II.D).
#pragma once

#include <cstddef>
#include <span>

#include "feeler/memory/detail/accumulate.hpp"
#include "feeler/memory/detail/rank.hpp"
#include "feeler/memory/detail/top_k.hpp"
#include "feeler/memory/index.hpp"
#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

namespace detail {

/// Offers every live record in slots [first, last) except `skip_slot` to `top`, ranked by `rank_value`.
template <Metric M>
void scan_records(const RecordStore& store, const M& metric, const float* query, TopK& top, std::size_t first,
                  std::size_t last, std::size_t skip_slot) {
  const std::size_t dim = store.dim();
  const float* row = store.data() + first * dim;
  float threshold = top.threshold();
  // Rare path: only candidates that can enter the k best touch the side arrays.
  auto consider = [&](float r, std::size_t s) {
    if (r <= threshold && store.alive(s) && s != skip_slot) {
      top.offer(r, store.id(s), store.label(s));
      threshold = top.threshold();
    }
  };
  // Software prefetch ~16 records ahead: measured 15-20 % faster than leaving it to the hardware
  // prefetcher once the descriptors no longer fit in L2 (bench/memory.cpp).
  constexpr std::size_t ahead = 16;
  std::size_t s = first;
  if constexpr (PairedMetric<M>) {
    for (; s + 2 <= last; s += 2, row += 2 * dim) {
      if (s + ahead + 2 <= last) prefetch(row + ahead * dim, 2 * dim);
      float r0, r1;
      metric.accumulate_pair(query, row, row + dim, dim, r0, r1);
      consider(r0, s);
      consider(r1, s + 1);
    }
  }
  for (; s < last; ++s, row += dim) {
    if (s + ahead + 1 <= last) prefetch(row + ahead * dim, dim);
    consider(rank_value(metric, query, row, dim), s);
  }
}

}  // namespace detail

/// Works with any Metric. At 56 dimensions it is as fast as the kd-tree or faster (see bench/memory.cpp):
/// the pass is bound by memory bandwidth, so a recall costs about one streaming read of the descriptors.
template <Metric M>
class BruteForceIndex {
 public:
  static constexpr const char* name = "brute_force";
  struct Settings {};

  BruteForceIndex(const RecordStore& store, const M& metric, const Settings& = {}) : store_(&store), metric_(&metric) {}

  /// Called after every change to the store; nothing to maintain.
  void sync() {}

  std::size_t search(const float* query, std::span<Neighbor> out, std::size_t skip_slot = kNoSlot) const {
    detail::TopK top(out);
    detail::scan_records(*store_, *metric_, query, top, 0, store_->slots(), skip_slot);
    return top.finish([this](float rank) { return detail::rank_to_distance(*metric_, rank); });
  }

 private:
  const RecordStore* store_;
  const M* metric_;
};

}  // namespace feeler
