// Write your own memory index: a scan that abandons a record as soon as its partial distance exceeds the k-th
// best found so far (early abandoning; it pays for long descriptors). A MemoryIndex is built once over the
// memory's store and metric, is told of every change (sync), and writes the nearest live records into the
// caller's span, nearest first, equal distances by lowest id. custom_index.cpp runs it in a memory;
// conformance_test.cpp runs the library's index conformance suite on it.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <tuple>

#include "feeler/memory/index.hpp"
#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/store.hpp"

template <feeler::SeparableMetric M>  // partial sums need the metric's per-dimension terms
class EarlyAbandonIndex {
 public:
  static constexpr const char* name = "early_abandon";
  struct Settings {};
  EarlyAbandonIndex(const feeler::RecordStore& store, const M& metric, const Settings& = {})
      : store_(&store), metric_(&metric) {}
  void sync() {}  // nothing cached: every search reads the store as it is now

  std::size_t search(const float* q, std::span<feeler::Neighbor> out, std::size_t skip = feeler::kNoSlot) const {
    // out[0, n) is a max-heap on (accumulated terms, id): out[0] is the worst of the best so far.
    const auto before = [](const feeler::Neighbor& a, const feeler::Neighbor& b) {
      return std::tie(a.distance, a.id) < std::tie(b.distance, b.id);
    };
    const std::size_t dim = store_->dim();
    std::size_t n = 0;
    for (std::size_t s = 0; s < store_->slots(); ++s) {
      if (!store_->alive(s) || s == skip) continue;
      // The running sum of terms rounds differently from the metric's accumulate() (by up to about dim x 6e-8
      // of the sum), so only a record beyond the k-th best by a 1e-3 margin is abandoned.
      const float bound = n == out.size() ? out[0].distance * (1 + 1e-3f) : INFINITY;
      const float* row = store_->descriptor(s);
      float partial = 0;
      for (std::size_t i = 0; i < dim && partial <= bound; ++i) partial += metric_->term(q[i], row[i], i);
      if (partial > bound) continue;
      // Survivors are ranked by accumulate(), whose to_distance is the metric's distance: the ranking the
      // contract asks for. (Ranked by the running sum, near ties came out in another order than distance()'s:
      // the index conformance suite, conformance_test.cpp, found it.)
      const feeler::Neighbor candidate{store_->id(s), store_->label(s), 0.0f, metric_->accumulate(q, row, dim)};
      if (n < out.size()) {
        out[n++] = candidate;
        std::push_heap(out.begin(), out.begin() + n, before);
      } else if (before(candidate, out[0])) {
        std::pop_heap(out.begin(), out.begin() + n, before);
        out[n - 1] = candidate;
        std::push_heap(out.begin(), out.begin() + n, before);
      }
    }
    std::sort_heap(out.begin(), out.begin() + n, before);
    for (std::size_t i = 0; i < n; ++i) out[i].distance = metric_->to_distance(out[i].distance);
    return n;
  }

 private:
  const feeler::RecordStore* store_;
  const M* metric_;
};
static_assert(feeler::MemoryIndex<EarlyAbandonIndex<feeler::ScaledL1>, feeler::ScaledL1>);
