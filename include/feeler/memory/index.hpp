// The MemoryIndex concept: how a memory finds its k nearest records (paper II.D), so a user can bring
// their own (an approximate index, a GPU scan) and the memory, the agent and the journal keep working.
#pragma once

#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>

#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

/// "Skip no slot" for MemoryIndex::search.
inline constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

/// An index over a RecordStore, for metric M:
///   - `I(store, metric, settings)`: built once; store and metric stay at their addresses for the index's
///     lifetime (the Memory keeps both on the heap) and the metric may be refitted between searches without a
///     call to sync(), so cache nothing that depends on the metric's fitted scales;
///   - `index.sync()`: called after every change to the store (append, remove, compaction);
///   - `index.search(query, out, skip_slot)`: writes the out.size() nearest live records, leaving out the
///     record in slot `skip_slot` (kNoSlot: none), into `out`, nearest first, equal distances by lowest
///     id, and returns how many it wrote (fewer when the memory holds fewer). Each Neighbor's id, label
///     and distance (the metric's d) are set; the memory fills in the similarity. `search` is const,
///     reentrant and allocates nothing the caller did not give it;
///   - `I::name`, and a `Settings` aggregate (possibly empty).
/// BruteForceIndex and KdTreeIndex are the models; feeler/testing/index_conformance.hpp checks any index in a
/// doctest (examples/extending/conformance_test.cpp runs it on a user's index).
template <class I, class M>
concept MemoryIndex = Metric<M> &&
    std::constructible_from<I, const RecordStore&, const M&, const typename I::Settings&> &&
    requires(I& index, const I& cindex, const float* query, std::span<Neighbor> out, std::size_t skip) {
  { I::name } -> std::convertible_to<std::string_view>;
  index.sync();
  { cindex.search(query, out, skip) } -> std::same_as<std::size_t>;
};

}  // namespace feeler
