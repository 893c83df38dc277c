// What a recall answers and the paper's vote that produces it: similarities summed per label (paper II.D).
#pragma once

#include <cstddef>
#include <vector>

#include "feeler/core/label.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

struct Neighbor {
  RecordId id = 0;
  Label label = Label::NotTraversable;
  float similarity = 0.0f;  ///< 1 - distance
  float distance = 1.0f;    ///< the metric's d in [0,1]
};

/// Result of `Memory::recall`.
struct Recall {
  Label label = Label::Unknown;  ///< Unknown only when the memory is empty
  /// Winning label's summed similarity / number of neighbours used (min(k, records)), in [0,1].
  /// Dividing by the neighbours actually used, not by k, keeps a small memory's confidence comparable.
  float confidence = 0.0f;
  std::vector<Neighbor> neighbors;     ///< nearest first; ties in distance ordered by lowest id
  float novelty = 1.0f;                ///< distance to the nearest record (1 for an empty memory)
  float traversable_score = 0.0f;      ///< summed similarity of traversable neighbours
  float not_traversable_score = 0.0f;  ///< summed similarity of not-traversable neighbours
  std::size_t k_requested = 0;
  bool tie = false;  ///< equal sums: resolved to NotTraversable, the safe side
};

/// The paper's rule over `neighbors` (nearest first): larger summed similarity wins; a tie is NotTraversable;
/// no neighbours is Unknown with confidence 0.
inline Recall vote(std::vector<Neighbor> neighbors, std::size_t k_requested) {
  Recall r;
  r.k_requested = k_requested;
  r.neighbors = std::move(neighbors);
  if (r.neighbors.empty()) return r;
  for (const Neighbor& n : r.neighbors)
    (n.label == Label::Traversable ? r.traversable_score : r.not_traversable_score) += n.similarity;
  r.tie = r.traversable_score == r.not_traversable_score;
  r.label = r.traversable_score > r.not_traversable_score ? Label::Traversable : Label::NotTraversable;
  const float win = r.label == Label::Traversable ? r.traversable_score : r.not_traversable_score;
  r.confidence = win / static_cast<float>(r.neighbors.size());
  r.novelty = r.neighbors.front().distance;
  return r;
}

}  // namespace feeler
