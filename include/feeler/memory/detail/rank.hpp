// How indices rank records under any Metric: accumulated sum if separable, else the distance (paper II.D).
#pragma once

// For separable metrics the map to [0,1] is applied to the k winners only.

#include <cstddef>

#include "feeler/memory/metric_concepts.hpp"

namespace feeler::detail {

template <Metric M>
float rank_value(const M& m, const float* a, const float* b, std::size_t dim) {
  if constexpr (SeparableMetric<M>)
    return m.accumulate(a, b, dim);
  else
    return m.distance(a, b, dim);
}

template <Metric M>
float rank_to_distance(const M& m, float rank) {
  if constexpr (SeparableMetric<M>)
    return m.to_distance(rank);
  else
    return rank;
}

}  // namespace feeler::detail
