// What a recall answers and the paper's vote that produces it: similarities summed per label (paper II.D).
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "feeler/core/label.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// One of the k nearest records.
struct Neighbor {
  RecordId id = 0;
  Label label = Label::NotTraversable;
  float similarity = 0.0f;  ///< in [0, 1], from the memory's similarity policy
  float distance = 0.0f;    ///< the metric's d >= 0
};

/// Result of `Memory::recall`.
struct Recall {
  Label label = Label::Unknown;  ///< Unknown only when the memory is empty
  /// Winning label's summed similarity / number of neighbours used (min(k, records)), in [0,1].
  /// Dividing by the neighbours actually used, not by k, keeps a small memory's confidence comparable.
  float confidence = 0.0f;
  std::vector<Neighbor> neighbors;  ///< nearest first; ties in distance ordered by lowest id
  /// Distance to the nearest record over the memory's spread: about 1 for an object like those the memory
  /// holds, large for one unlike them; 0 for a duplicate; +infinity for an empty memory, and for anything but a
  /// duplicate while the memory has no spread yet (fewer than two distinct records).
  float novelty = std::numeric_limits<float>::infinity();
  float spread = 0.0f;                 ///< the memory's spread when it answered (see Memory::spread; 0: none yet)
  float traversable_score = 0.0f;      ///< summed similarity of traversable neighbours
  float not_traversable_score = 0.0f;  ///< summed similarity of not-traversable neighbours
  std::size_t k_requested = 0;
  bool tie = false;  ///< equal sums: resolved to NotTraversable, the safe side
};

/// The paper's rule over `r.neighbors` (nearest first, similarities filled in): larger summed similarity wins;
/// a tie is NotTraversable; no neighbours is Unknown with confidence 0. Sets label, scores, tie, confidence.
inline void vote(Recall& r) {
  r.label = Label::Unknown;
  r.traversable_score = r.not_traversable_score = 0.0f;
  r.confidence = 0.0f;
  r.tie = false;
  if (r.neighbors.empty()) return;
  for (const Neighbor& n : r.neighbors)
    (n.label == Label::Traversable ? r.traversable_score : r.not_traversable_score) += n.similarity;
  r.tie = r.traversable_score == r.not_traversable_score;
  r.label = r.traversable_score > r.not_traversable_score ? Label::Traversable : Label::NotTraversable;
  const float win = r.label == Label::Traversable ? r.traversable_score : r.not_traversable_score;
  r.confidence = win / static_cast<float>(r.neighbors.size());
}

}  // namespace feeler
