// The k best candidates of a search, kept in a buffer the caller owns, ordered by (rank, id) so ties go
// to the lowest id (paper II.D). No allocation: k is the buffer's size.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <utility>

#include "feeler/memory/recall.hpp"

namespace feeler::detail {

/// While searching, a Neighbor's `distance` holds the index's rank value (the metric's accumulated sum for a
/// separable metric); `finish` converts the winners to distances.
class TopK {
 public:
  explicit TopK(std::span<Neighbor> buffer) : best_(buffer) {}

  std::size_t k() const { return best_.size(); }
  std::size_t size() const { return size_; }
  bool full() const { return size_ == best_.size(); }
  /// Any candidate ranked above this cannot enter; equal ones may (lower id).
  float threshold() const {
    return full() && size_ > 0 ? best_[size_ - 1].distance : std::numeric_limits<float>::infinity();
  }

  void offer(float rank, RecordId id, Label label) {
    if (best_.empty()) return;
    if (full()) {
      if (!better(rank, id, best_[size_ - 1])) return;
      --size_;
    }
    std::size_t i = size_++;
    best_[i] = Neighbor{id, label, 0.0f, rank};
    // Insertion sort: k is small (the paper's recalls use a handful of neighbours).
    while (i > 0 && better(best_[i].distance, best_[i].id, best_[i - 1])) {
      std::swap(best_[i], best_[i - 1]);
      --i;
    }
  }

  /// Applies `to_distance` to every kept rank and returns how many were kept.
  template <class ToDistance>
  std::size_t finish(ToDistance&& to_distance) {
    for (std::size_t i = 0; i < size_; ++i) best_[i].distance = to_distance(best_[i].distance);
    return size_;
  }

 private:
  static bool better(float rank, RecordId id, const Neighbor& than) {
    return rank < than.distance || (rank == than.distance && id < than.id);
  }

  std::span<Neighbor> best_;
  std::size_t size_ = 0;
};

}  // namespace feeler::detail
