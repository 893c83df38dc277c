// Leave-one-out evaluation of a memory (paper III.B): every record recalled from the others, with its whole
// group (every view of the same object) left out and everything the memory learns from its records refitted
// without them; balanced accuracy with a bootstrap interval over groups.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/core/random.hpp"
#include "feeler/memory/index.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/memory/recall.hpp"

namespace feeler {

/// One held-out record and what the memory without its group made of it.
struct Prediction {
  RecordId id = 0;
  std::uint64_t group = 0;
  Label truth = Label::NotTraversable;
  Label predicted = Label::Unknown;  ///< Unknown when nothing was left to recall from
  float confidence = 0.0f;
  float novelty = 0.0f;
};

/// Accuracy figures of a set of predictions.
struct ClassificationScore {
  std::size_t evaluated = 0;
  std::size_t correct = 0;
  double accuracy = 0.0;  ///< correct / evaluated (0 when nothing was evaluated)
  /// Mean over the labels present of the share of that label predicted right; Unknown counts as wrong.
  double balanced_accuracy = 0.0;
  /// confusion[truth][predicted]; rows NotTraversable, Traversable; columns NotTraversable, Traversable, Unknown.
  std::array<std::array<std::size_t, 3>, 2> confusion{};

  std::size_t at(Label truth, Label predicted) const {
    return confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(predicted)];
  }
};

inline ClassificationScore score(std::span<const Prediction> predictions) {
  ClassificationScore s;
  for (const Prediction& p : predictions) {
    ++s.confusion[static_cast<std::size_t>(p.truth)][static_cast<std::size_t>(p.predicted)];
    ++s.evaluated;
    s.correct += p.predicted == p.truth;
  }
  s.accuracy = s.evaluated ? static_cast<double>(s.correct) / static_cast<double>(s.evaluated) : 0.0;
  double recalls = 0;
  int present = 0;
  for (std::size_t t = 0; t < 2; ++t) {
    const std::size_t n = s.confusion[t][0] + s.confusion[t][1] + s.confusion[t][2];
    if (n == 0) continue;
    recalls += static_cast<double>(s.confusion[t][t]) / static_cast<double>(n);
    ++present;
  }
  s.balanced_accuracy = present ? recalls / present : 0.0;
  return s;
}

struct LeaveOneOut : ClassificationScore {
  std::size_t k = 0;
  std::size_t folds = 0;                ///< groups held out, one at a time
  std::vector<Prediction> predictions;  ///< in record id order
};

struct Interval {
  double low = 0, high = 0;
};

struct BootstrapSettings {
  std::size_t resamples = 1000;
  double level = 0.95;  ///< central coverage of the interval
  std::uint64_t seed = 1;
};

/// Percentile interval of the balanced accuracy over resamples of whole groups with replacement (views of one
/// object are not independent, so they are resampled together).
inline Interval bootstrap_balanced_accuracy(std::span<const Prediction> predictions, const BootstrapSettings& s = {}) {
  FEELER_CHECK(s.resamples >= 1 && s.level > 0 && s.level < 1, "bootstrap_balanced_accuracy",
               "need resamples >= 1 and level in (0, 1)");
  std::vector<std::pair<std::uint64_t, std::size_t>> by_group;  // (group, prediction index)
  for (std::size_t i = 0; i < predictions.size(); ++i) by_group.push_back({predictions[i].group, i});
  std::sort(by_group.begin(), by_group.end());
  std::vector<std::pair<std::size_t, std::size_t>> groups;  // [begin, end) in by_group
  for (std::size_t i = 0; i < by_group.size();) {
    std::size_t j = i;
    while (j < by_group.size() && by_group[j].first == by_group[i].first) ++j;
    groups.push_back({i, j});
    i = j;
  }
  if (groups.empty()) return {};
  SplitMix64 rng(s.seed);
  std::vector<double> values;
  std::vector<Prediction> sample;
  for (std::size_t r = 0; r < s.resamples; ++r) {
    sample.clear();
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const auto [b, e] = groups[rng.below(groups.size())];
      for (std::size_t i = b; i < e; ++i) sample.push_back(predictions[by_group[i].second]);
    }
    values.push_back(score(sample).balanced_accuracy);
  }
  std::sort(values.begin(), values.end());
  const double tail = 0.5 * (1 - s.level);
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
    return values[std::min(i, values.size() - 1)];
  };
  return {at(tail), at(1 - tail)};
}

namespace detail {
/// A memory like `memory` (same settings, metric and similarity) holding its live records except those for
/// which `leave_out(slot)` holds, fitted once.
template <class MemoryT, class LeaveOut>
MemoryT training_memory(const MemoryT& memory, LeaveOut&& leave_out) {
  MemoryT fold(memory.settings(), memory.metric(), memory.similarity());
  const RecordStore& st = memory.store();
  fold.batch([&] {
    for (std::size_t s = 0; s < st.slots(); ++s)
      if (st.alive(s) && !leave_out(s)) fold.restore(st.provenance(s), {st.descriptor(s), st.dim()}, st.label(s));
  });
  return fold;
}
}  // namespace detail

/// Recalls every live record of `memory` (a feeler::Memory) with k neighbours from a memory without every record
/// of its group (`group_of(id)`; the group of an object instance: all its views leave together). When the memory
/// fits anything to its records (scales, spread), each fold is a memory refitted on the training records only.
/// Cost: one fit per group plus one recall per record.
template <class MemoryT, class GroupOf>
LeaveOneOut leave_one_out(const MemoryT& memory, std::size_t k, GroupOf&& group_of) {
  FEELER_CHECK(k >= 1 && k <= kMaxNeighbors, "leave_one_out", "k must be in [1, 4096]");
  LeaveOneOut r;
  r.k = k;
  const RecordStore& st = memory.store();
  std::vector<std::pair<std::uint64_t, std::size_t>> order;  // (group, slot)
  for (std::size_t s = 0; s < st.slots(); ++s)
    if (st.alive(s)) order.push_back({static_cast<std::uint64_t>(group_of(st.id(s))), s});
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Prediction> predictions;
  Recall recall;
  const auto predict = [&](const auto& mem, std::size_t slot, std::uint64_t group, std::size_t skip) {
    mem.recall_without({st.descriptor(slot), st.dim()}, skip, recall, k);
    predictions.push_back({st.id(slot), group, st.label(slot), recall.label, recall.confidence, recall.novelty});
  };
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && order[j].first == order[i].first) ++j;
    ++r.folds;
    if (!MemoryT::fits_to_records && j == i + 1) {
      predict(memory, order[i].second, order[i].first, order[i].second);  // nothing to refit: skip the one slot
    } else {
      const std::uint64_t g = order[i].first;
      const MemoryT fold = detail::training_memory(
          memory, [&](std::size_t s) { return static_cast<std::uint64_t>(group_of(st.id(s))) == g; });
      for (std::size_t q = i; q < j; ++q) predict(fold, order[q].second, g, kNoSlot);
    }
    i = j;
  }
  std::sort(predictions.begin(), predictions.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  static_cast<ClassificationScore&>(r) = score(predictions);
  r.predictions = std::move(predictions);
  return r;
}

/// Leave-one-out with every record its own group.
template <class MemoryT>
LeaveOneOut leave_one_out(const MemoryT& memory, std::size_t k) {
  return leave_one_out(memory, k, [](RecordId id) { return id; });
}

}  // namespace feeler
