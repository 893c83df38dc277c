// Leave-one-out evaluation of a memory: every record recalled from all the others (paper II.D, Table I style).
#pragma once

#include <array>
#include <cstddef>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"

namespace feeler {

struct LeaveOneOut {
  std::size_t k = 0;
  std::size_t evaluated = 0;  ///< live records, each recalled once with itself left out
  std::size_t correct = 0;
  double accuracy = 0.0;  ///< correct / evaluated (0 for an empty memory)
  /// confusion[truth][predicted]; rows NotTraversable, Traversable; columns NotTraversable, Traversable,
  /// Unknown (Unknown only when the memory holds a single record).
  std::array<std::array<std::size_t, 3>, 2> confusion{};

  std::size_t at(Label truth, Label predicted) const {
    return confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(predicted)];
  }
};

/// Recalls every live record of `memory` (a feeler::Memory) with k neighbours, leaving that record out.
/// Cost: one recall per record, O(n^2 dim) with brute force.
template <class MemoryT>
LeaveOneOut leave_one_out(const MemoryT& memory, std::size_t k) {
  FEELER_CHECK(k >= 1, "leave_one_out", "k must be >= 1");
  LeaveOneOut r;
  r.k = k;
  const auto& store = memory.store();
  for (std::size_t s = 0; s < store.slots(); ++s) {
    if (!store.alive(s)) continue;
    const Label predicted = memory.recall_unchecked(store.descriptor(s), k, s).label;
    const Label truth = store.label(s);
    ++r.confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(predicted)];
    ++r.evaluated;
    if (predicted == truth) ++r.correct;
  }
  r.accuracy = r.evaluated ? static_cast<double>(r.correct) / static_cast<double>(r.evaluated) : 0.0;
  return r;
}

}  // namespace feeler
