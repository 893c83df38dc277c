// Picks the metric weights (N, W, P, rho) by leave-one-out accuracy on a memory (paper II.D).
#pragma once

// The paper: the weights "ideally would be learned from data".

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/memory/detail/top_k.hpp"
#include "feeler/memory/evaluation.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"

namespace feeler {

struct WeightTuning {
  struct Settings {
    float step = 0.05f;  ///< grid spacing on the simplex w_n + w_w + w_p + w_rho = 1; 1/step must be an integer
    std::size_t k = 5;   ///< neighbours per recall
    /// The search keeps 4 x n^2 / 2 per-metric distances in memory; larger memories are refused.
    std::size_t max_records = 2000;
  };
  MetricWeights weights{};  ///< the winner
  double accuracy = 0.0;    ///< its leave-one-out accuracy in the grid search
  std::size_t candidates = 0;
  LeaveOneOut evaluation;  ///< the winner re-evaluated with WeightedL1 itself
};

/// Grid search over the weight simplex. Winner: highest leave-one-out accuracy; ties go to the weights
/// closest (L1) to equal weights, then to the first in grid order (w_n outermost, ascending) — deterministic.
template <class MemoryT>
WeightTuning tune_weights(const MemoryT& memory, const WeightTuning::Settings& s) {
  const float divisions_f = 1.0f / s.step;
  FEELER_CHECK(std::isfinite(divisions_f) && s.step > 0.0f && s.step <= 1.0f &&
                   std::fabs(divisions_f - std::round(divisions_f)) < 1e-3f,
               "tune_weights", "step must divide 1 into a whole number of parts, got " + std::to_string(s.step));
  FEELER_CHECK(s.k >= 1, "tune_weights", "k must be >= 1");
  const auto& store = memory.store();
  FEELER_CHECK(store.size() <= s.max_records, "tune_weights",
               "memory holds " + std::to_string(store.size()) + " records, more than max_records");
  const std::size_t dim = store.dim(), lines = dim / kDescriptorMetrics;

  // Per-metric L1 sums for every pair, computed once; each candidate then costs 4 multiply-adds per pair.
  std::vector<std::size_t> live;
  for (std::size_t slot = 0; slot < store.slots(); ++slot)
    if (store.alive(slot)) live.push_back(slot);
  const std::size_t n = live.size();
  std::vector<float> part(n * n * kDescriptorMetrics, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t m = 0; m < kDescriptorMetrics; ++m) {
        const float* a = store.descriptor(live[i]) + m * lines;
        const float* b = store.descriptor(live[j]) + m * lines;
        const float v = detail::abs_sum(a, b, lines) / static_cast<float>(lines);
        part[(i * n + j) * kDescriptorMetrics + m] = part[(j * n + i) * kDescriptorMetrics + m] = v;
      }

  WeightTuning best;
  double best_spread = 1e9;
  const int parts = static_cast<int>(std::round(divisions_f));
  for (int a = 0; a <= parts; ++a)
    for (int b = 0; a + b <= parts; ++b)
      for (int c = 0; a + b + c <= parts; ++c) {
        const int d = parts - a - b - c;
        const float w[4] = {a / divisions_f, b / divisions_f, c / divisions_f, d / divisions_f};
        std::size_t correct = 0;
        for (std::size_t i = 0; i < n; ++i) {
          detail::TopK top(s.k);
          for (std::size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            const float* p = &part[(i * n + j) * kDescriptorMetrics];
            top.offer(w[0] * p[0] + w[1] * p[1] + w[2] * p[2] + w[3] * p[3], store.id(live[j]), live[j]);
          }
          std::vector<Neighbor> nb;
          for (const auto& cand : top.sorted())
            nb.push_back(Neighbor{cand.id, store.label(cand.slot), 1.0f - cand.acc, cand.acc});
          if (vote(std::move(nb), s.k).label == store.label(live[i])) ++correct;
        }
        ++best.candidates;
        const double acc = n ? static_cast<double>(correct) / static_cast<double>(n) : 0.0;
        double spread = 0.0;
        for (float wi : w) spread += std::fabs(wi - 0.25f);
        if (best.candidates == 1 || acc > best.accuracy || (acc == best.accuracy && spread < best_spread - 1e-9)) {
          best.accuracy = acc;
          best_spread = spread;
          best.weights = MetricWeights{w[0], w[1], w[2], w[3]};
        }
      }
  // Re-evaluate with the real metric (its rounding can differ from the grid's in the last bit on exact ties).
  Memory<WeightedL1> check(typename Memory<WeightedL1>::Settings{.dim = dim, .k = s.k},
                           WeightedL1(dim, WeightedL1::Settings{best.weights}));
  for (std::size_t slot : live) check.restore(store.provenance(slot), {store.descriptor(slot), dim}, store.label(slot));
  best.evaluation = leave_one_out(check, s.k);
  return best;
}

}  // namespace feeler
