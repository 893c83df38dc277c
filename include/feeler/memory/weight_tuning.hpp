// Picks the block weights of a weighted metric by grouped leave-one-out balanced accuracy (paper II.D: the
// weights "ideally would be learned from data"), with a seeded coordinate search over the blocks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/random.hpp"
#include "feeler/memory/evaluation.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"

namespace feeler {

struct WeightTuning {
  /// Bounds of the search, so a setting can neither overflow the weights nor run for hours: each factor is one
  /// candidate per block per round, and a factor multiplies a weight (above 1000 one block alone decides).
  static constexpr std::size_t kMaxFactors = 100;
  static constexpr float kMaxFactor = 1000.0f;
  /// The pair table holds records * (records - 1) / 2 * blocks floats: at most 2^28 (1 GiB), else it is refused
  /// rather than aborting on allocation.
  static constexpr std::size_t kMaxPairValues = std::size_t{1} << 28;

  struct Settings {
    std::size_t k = 5;       ///< neighbours per recall
    std::size_t rounds = 4;  ///< passes over the blocks; the search stops earlier when a pass changes nothing
    /// Each pass tries these multiples of one block's weight (a zero weight tries the mean weight instead);
    /// at most kMaxFactors of them, each in [0, kMaxFactor].
    std::vector<float> factors{0.0f, 0.25f, 0.5f, 2.0f, 4.0f};
    std::uint64_t seed = 1;  ///< the order in which each pass visits the blocks
    /// The search keeps one distance per block for every pair of records; larger memories are refused.
    std::size_t max_records = 2000;
  };
  std::vector<float> weights;      ///< the winner, normalised, one per block in layout order
  double balanced_accuracy = 0.0;  ///< its grouped leave-one-out balanced accuracy in the search
  std::size_t candidates = 0;      ///< weight vectors evaluated
  /// The winner re-evaluated by leave_one_out with the real metric (every fold refitted). The weights were
  /// chosen on these same records, so this is a training score: evaluate on held-out data.
  LeaveOneOut evaluation;
};

namespace detail {
template <class M>
constexpr bool is_block_weighted = std::is_same_v<M, WeightedL1> || std::is_same_v<M, ScaledL1>;
}

/// Coordinate search from the metric's current weights. Each candidate is scored by grouped leave-one-out
/// (`group_of(id)`, as in leave_one_out) balanced accuracy; the metric's scales and the memory's spread rule
/// are those of the whole memory (refitting them per fold and candidate would cost a fit per pair). Ties keep
/// the weights closest (L1) to the start, then the earlier candidate: deterministic for a seed.
template <class MemoryT, class GroupOf>
WeightTuning tune_weights(const MemoryT& memory, const WeightTuning::Settings& s, GroupOf&& group_of) {
  using M = typename MemoryT::MetricType;
  static_assert(detail::is_block_weighted<M>, "tune_weights needs a block-weighted metric: WeightedL1 or ScaledL1");
  const char* where = "tune_weights";
  FEELER_CHECK(s.k >= 1 && s.k <= kMaxNeighbors, where, "k must be in [1, 4096]");
  FEELER_CHECK(s.rounds >= 1 && s.rounds <= 100, where, "rounds must be in [1, 100]");
  FEELER_CHECK(s.factors.size() <= WeightTuning::kMaxFactors, where,
               "factors holds " + std::to_string(s.factors.size()) + " values, more than the 100 allowed");
  for (float f : s.factors) {
    FEELER_CHECK(std::isfinite(f) && f >= 0 && f <= WeightTuning::kMaxFactor, where,
                 "factors must be finite and in [0, 1000], got " + std::to_string(f));
  }
  const RecordStore& st = memory.store();
  FEELER_CHECK(st.size() <= s.max_records, where,
               "memory holds " + std::to_string(st.size()) + " records, more than max_records");
  const DescriptorLayout& layout = memory.layout();
  const std::size_t blocks = layout.blocks.size();
  const M& metric = memory.metric();
  // In double: the product may not fit 64 bits for absurd sizes.
  const double pair_values = double(st.size()) * (double(st.size()) - 1) / 2 * double(blocks);
  FEELER_CHECK(pair_values <= double(WeightTuning::kMaxPairValues), where,
               std::to_string(st.size()) + " records of " + std::to_string(blocks) +
                   " blocks need a pair table above 2^28 values (1 GiB): tune on fewer records");

  std::vector<std::size_t> live;
  std::vector<std::uint64_t> group;
  for (std::size_t slot = 0; slot < st.slots(); ++slot)
    if (st.alive(slot)) live.push_back(slot), group.push_back(static_cast<std::uint64_t>(group_of(st.id(slot))));
  const std::size_t n = live.size();

  // Per-block mean scaled differences for every pair, once; a candidate then costs one dot product per pair.
  const auto pair_index = [n](std::size_t i, std::size_t j) {
    if (i > j) std::swap(i, j);
    return (i * (2 * n - i - 1)) / 2 + (j - i - 1);
  };
  std::vector<float> part(n * (n > 0 ? n - 1 : 0) / 2 * blocks);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const float* a = st.descriptor(live[i]);
      const float* b = st.descriptor(live[j]);
      float* out = &part[pair_index(i, j) * blocks];
      for (std::size_t k = 0; k < blocks; ++k) {
        const DescriptorBlock& blk = layout.blocks[k];
        double sum = 0;
        for (std::size_t v = blk.offset; v < blk.offset + blk.size; ++v) {
          double scale = 1;
          if constexpr (std::is_same_v<M, ScaledL1>) scale = metric.scales()[v];
          sum += std::fabs(static_cast<double>(a[v]) - b[v]) / scale;
        }
        out[k] = static_cast<float>(sum / static_cast<double>(blk.size));
      }
    }

  // The memory's spread sample: the first spread_sample live records by their seeded key.
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
  for (std::size_t i = 0; i < n; ++i)
    keyed.push_back({detail::sample_key(st.id(live[i]), memory.settings().sample_seed), i});
  std::sort(keyed.begin(), keyed.end());
  keyed.resize(std::min(keyed.size(), memory.settings().spread_sample));

  std::vector<float> d(n);
  std::vector<Neighbor> buffer(s.k);
  std::vector<Prediction> predictions(n);
  const auto evaluate = [&](const std::vector<float>& w) {
    const auto dist = [&](std::size_t i, std::size_t j) {
      const float* p = &part[pair_index(i, j) * blocks];
      float acc = 0;
      for (std::size_t k = 0; k < blocks; ++k) acc += w[k] * p[k];
      return acc;
    };
    std::vector<float> nearest;
    for (const auto& e : keyed) {
      float best = std::numeric_limits<float>::infinity();
      for (std::size_t j = 0; j < n; ++j)
        if (j != e.second) best = std::min(best, dist(e.second, j));
      if (best > 0 && std::isfinite(best)) nearest.push_back(best);
    }
    float spread = 0;  // as Memory::spread: 0 means no scale, only duplicates are similar
    if (!nearest.empty() && n >= memory.settings().min_fit_records) {
      std::sort(nearest.begin(), nearest.end());
      const std::size_t mid = nearest.size() / 2;
      const float median = nearest.size() % 2 ? nearest[mid] : 0.5f * (nearest[mid - 1] + nearest[mid]);
      spread = std::max(median, memory.settings().min_spread);
    }
    for (std::size_t i = 0; i < n; ++i) {
      detail::TopK top(buffer);
      for (std::size_t j = 0; j < n; ++j)
        if (group[j] != group[i]) top.offer(dist(i, j), st.id(live[j]), st.label(live[j]));
      Recall r;
      r.neighbors.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(top.size()));
      for (Neighbor& nb : r.neighbors)
        nb.similarity = spread > 0 || !similarity_uses_spread_v<typename MemoryT::SimilarityType>
                            ? memory.similarity().similarity(nb.distance, spread > 0 ? spread : 1.0f)
                            : (nb.distance == 0 ? 1.0f : 0.0f);
      vote(r);
      predictions[i] = {st.id(live[i]), group[i], st.label(live[i]), r.label, r.confidence, 0.0f};
    }
    return score(predictions).balanced_accuracy;
  };
  const auto normalised = [](std::vector<float> w) {
    const double sum = std::accumulate(w.begin(), w.end(), 0.0);
    for (float& v : w) v = static_cast<float>(v / sum);
    return w;
  };
  const auto spread_from = [](const std::vector<float>& w, const std::vector<float>& from) {
    double l1 = 0;
    for (std::size_t k = 0; k < w.size(); ++k) l1 += std::fabs(w[k] - from[k]);
    return l1;
  };

  WeightTuning best;
  const std::vector<float> start(metric.weights().begin(), metric.weights().end());
  best.weights = start;
  best.balanced_accuracy = evaluate(start);
  best.candidates = 1;
  SplitMix64 rng(s.seed);
  std::vector<std::size_t> order(blocks);
  for (std::size_t round = 0; round < s.rounds; ++round) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t i = blocks; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);  // Fisher-Yates
    bool changed = false;
    for (std::size_t b : order) {
      const std::vector<float> base = best.weights;
      const float mean = 1.0f / static_cast<float>(blocks);
      for (float f : s.factors) {
        std::vector<float> w = base;
        w[b] = base[b] > 0 ? base[b] * f : mean * f;
        if (std::accumulate(w.begin(), w.end(), 0.0) <= 0 || w == base) continue;
        w = normalised(std::move(w));
        const double acc = evaluate(w);
        ++best.candidates;
        if (acc > best.balanced_accuracy ||
            (acc == best.balanced_accuracy && spread_from(w, start) < spread_from(best.weights, start) - 1e-9)) {
          best.balanced_accuracy = acc;
          best.weights = std::move(w);
          changed = true;
        }
      }
    }
    if (!changed) break;
  }

  typename M::Settings tuned = metric.settings();
  tuned.weights = best.weights;
  MemoryT check(memory.settings(), M(layout, tuned), memory.similarity());
  check.batch([&] {
    for (std::size_t slot : live) check.restore(st.provenance(slot), {st.descriptor(slot), st.dim()}, st.label(slot));
  });
  best.evaluation = leave_one_out(check, s.k, group_of);
  return best;
}

/// Tuning with every record its own group.
template <class MemoryT>
WeightTuning tune_weights(const MemoryT& memory, const WeightTuning::Settings& s) {
  return tune_weights(memory, s, [](RecordId id) { return id; });
}

}  // namespace feeler
