// The k best candidates of a recall, ordered by (distance, id) so ties go to the lowest id (paper II.D).
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "feeler/memory/record.hpp"

namespace feeler::detail {

struct Candidate {
  float acc;  ///< the metric's accumulated sum (monotone in the distance)
  RecordId id;
  std::size_t slot;  ///< position in the RecordStore
};

inline bool better(const Candidate& a, float acc, RecordId id) { return a.acc < acc || (a.acc == acc && a.id < id); }

class TopK {
 public:
  explicit TopK(std::size_t k) : k_(k) { best_.reserve(k); }

  std::size_t k() const { return k_; }
  bool full() const { return best_.size() == k_; }
  /// Any candidate with acc above this cannot enter; equal ones may (lower id).
  float threshold() const { return full() && k_ > 0 ? best_.back().acc : std::numeric_limits<float>::infinity(); }

  void offer(float acc, RecordId id, std::size_t slot) {
    if (k_ == 0) return;
    if (full()) {
      if (!better(Candidate{acc, id, slot}, best_.back().acc, best_.back().id)) return;
      best_.pop_back();
    }
    std::size_t i = best_.size();
    best_.push_back(Candidate{acc, id, slot});
    // Insertion sort: k is small (the paper's recalls use a handful of neighbours).
    while (i > 0 && better(best_[i], best_[i - 1].acc, best_[i - 1].id)) {
      std::swap(best_[i], best_[i - 1]);
      --i;
    }
  }
  const std::vector<Candidate>& sorted() const { return best_; }

 private:
  std::size_t k_;
  std::vector<Candidate> best_;
};

}  // namespace feeler::detail
