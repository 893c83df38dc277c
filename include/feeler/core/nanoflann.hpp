// The one place feeler includes nanoflann: names that changed between Debian's 1.4 and the current
// release (1.5 renamed SearchParams to SearchParameters; 1.12 still has only the new name).
#pragma once

#include <cstddef>

#include <nanoflann.hpp>

namespace feeler::nano {

/// The nanoflann version this translation unit sees, as 0xMmP (1.4.3 = 0x143, 1.12.1 = 0x10C01).
inline constexpr unsigned kVersion = NANOFLANN_VERSION;
static_assert(NANOFLANN_VERSION >= 0x140, "feeler needs nanoflann 1.4 or newer");

#if NANOFLANN_VERSION >= 0x150
using SearchParameters = nanoflann::SearchParameters;
/// Search options: exact (eps = 0) unless asked; `sorted` only matters to radius searches.
inline SearchParameters search_parameters(float eps = 0, bool sorted = false) { return SearchParameters(eps, sorted); }
#else
using SearchParameters = nanoflann::SearchParams;
inline SearchParameters search_parameters(float eps = 0, bool sorted = false) {
  return SearchParameters(32, eps, sorted);  // the first argument is ignored by nanoflann
}
#endif

/// Tree build options: leaf size only (newer releases' threaded build stays at its default of one thread).
inline nanoflann::KDTreeSingleIndexAdaptorParams tree_parameters(std::size_t leaf_max_size) {
  return nanoflann::KDTreeSingleIndexAdaptorParams(leaf_max_size);
}

}  // namespace feeler::nano
