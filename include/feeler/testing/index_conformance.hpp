// The MemoryIndex conformance suite (memory/index.hpp), for your own index as for the built-in ones: the
// exact k nearest ids against an independent full sort, on random, clustered, tied and wide-range data,
// after removals and compaction, leaving one slot out, with k = 0, k above the size and on an empty store.
// A doctest header: include it in your doctest test binary, not in the library's users (feeler.hpp does not).
//
//   #include <feeler/testing/index_conformance.hpp>
//   FEELER_INDEX_CONFORMANCE_TESTS(MyIndex)                  // test cases over the built-in metrics
//   FEELER_INDEX_CONFORMANCE_TESTS(KdTreeIndex, .min_tail = 16)  // with the index's Settings fields
//
// or, in a test case of your own, for a metric of your own (one constructible from a DescriptorLayout):
//   feeler::testing::index_conformance<MyIndex, MyMetric>();
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "feeler/core/random.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/memory/index.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/store.hpp"

namespace feeler::testing {

/// The data an index is checked on. Wide: the range of a non-histogram descriptor, values in [-5, 200].
enum class IndexData { Random, Clustered, Tied, Wide };

namespace detail {

inline std::vector<float> draw(SplitMix64& g, std::size_t dim, IndexData data) {
  std::vector<float> d(dim);
  switch (data) {
    case IndexData::Random:
      for (float& v : d) v = g.uniformf();
      break;
    case IndexData::Tied:  // values on {0, 1/4, ..., 1}: distances tie exactly and often
      for (float& v : d) v = static_cast<float>(g.below(5)) * 0.25f;
      break;
    case IndexData::Wide:
      for (float& v : d) v = -5.0f + 205.0f * g.uniformf();
      break;
    case IndexData::Clustered: {  // six centres, each value within 0.01 of its centre's
      SplitMix64 centre{1000 + g.below(6)};
      for (float& v : d) v = centre.uniformf() + 0.02f * (g.uniformf() - 0.5f);
      break;
    }
  }
  return d;
}

/// Four weighted blocks when dim allows it (so a weighted metric weighs something), else one plain block.
inline DescriptorLayout layout_of(std::size_t dim) {
  if (dim % 4 != 0) return DescriptorLayout::plain(dim);
  DescriptorLayout l{"four_blocks", "v1", dim, {}};
  // (std::string(1, 'b').append(...): "b" + to_string trips a false -Wrestrict of GCC 12 at -O3.)
  for (std::size_t b = 0; b < 4; ++b)
    l.blocks.push_back(
        {std::string(1, 'b').append(std::to_string(b)), b * dim / 4, dim / 4, 0.1f + 0.2f * float(b), 0.2f});
  return l;
}

/// The reference: every live slot but `skip`, sorted by (metric distance, id).
template <class M>
std::vector<std::pair<float, RecordId>> reference(const RecordStore& st, const M& m, const float* q, std::size_t skip) {
  std::vector<std::pair<float, RecordId>> all;
  for (std::size_t s = 0; s < st.slots(); ++s)
    if (st.alive(s) && s != skip) all.emplace_back(m.distance(q, st.descriptor(s), st.dim()), st.id(s));
  std::sort(all.begin(), all.end());
  return all;
}

template <class Index, class M>
void check_queries(const RecordStore& st, const M& m, const Index& index, SplitMix64& g, IndexData data) {
  std::vector<Neighbor> out;
  for (std::size_t k : {std::size_t{1}, std::size_t{3}, std::size_t{5}, std::size_t{17}, st.size() + 3}) {
    for (int t = 0; t < 4; ++t) {
      // Queries: fresh draws, and stored records left out of their own search (leave-one-out).
      std::size_t skip = kNoSlot;
      std::vector<float> q = draw(g, st.dim(), data);
      if (t % 2 == 1 && st.slots() > 0) {
        skip = g.below(st.slots());
        q.assign(st.descriptor(skip), st.descriptor(skip) + st.dim());
      }
      out.assign(k, Neighbor{});
      const std::size_t n = index.search(q.data(), out, skip);
      const auto ref = reference(st, m, q.data(), skip);
      CAPTURE(k);
      CAPTURE(skip);
      REQUIRE(n == std::min(k, ref.size()));
      for (std::size_t j = 0; j < n; ++j) {
        CAPTURE(j);
        REQUIRE(out[j].id == ref[j].second);  // nearest first, equal distances by lowest id
        REQUIRE(out[j].distance == doctest::Approx(ref[j].first).epsilon(1e-5));
        REQUIRE(out[j].label == st.label(*st.find(out[j].id)));
      }
    }
  }
}

}  // namespace detail

/// One run: n records of `dim` values (ids 1..n) added one by one, then every fifth removed, then a run of
/// removals until the store compacts; the queries are checked along the way and after each stage.
template <template <class> class IndexT, class M>
void index_conformance_run(std::size_t n, std::size_t dim, IndexData data, std::uint64_t seed,
                           const typename IndexT<M>::Settings& settings = {}) {
  using Index = IndexT<M>;
  static_assert(MemoryIndex<Index, M>);
  const M m(detail::layout_of(dim));
  RecordStore st(dim);
  Index index(st, m, settings);
  SplitMix64 g{seed};
  std::vector<Neighbor> none;
  CHECK(index.search(detail::draw(g, dim, data).data(), none) == 0);  // k = 0
  std::vector<Neighbor> out(5);
  CHECK(index.search(detail::draw(g, dim, data).data(), out) == 0);  // empty store
  for (std::size_t i = 1; i <= n; ++i) {
    st.append(detail::draw(g, dim, data), g.below(2) ? Label::Traversable : Label::NotTraversable,
              {i, 0.0, Source::Probe, 0});
    index.sync();
    if (i % 50 == 0 || i == n || i < 4) detail::check_queries(st, m, index, g, data);
  }
  for (RecordId id = 5; id <= n; id += 5) {
    st.remove(*st.find(id));
    index.sync();
  }
  detail::check_queries(st, m, index, g, data);
  for (RecordId id = 1; id <= n; ++id)
    if (id % 5 != 0 && id % 3 == 0) {
      st.remove(*st.find(id));
      if (st.compact_if_sparse()) break;
      index.sync();
    }
  index.sync();
  detail::check_queries(st, m, index, g, data);
}

/// Every run of the suite for one metric: random data at 56 and at 6 values (where a tree really prunes),
/// wide-range, clustered and tied data.
template <template <class> class IndexT, class M>
void index_conformance(const typename IndexT<M>::Settings& settings = {}) {
  index_conformance_run<IndexT, M>(300, 56, IndexData::Random, 11, settings);
  index_conformance_run<IndexT, M>(250, 6, IndexData::Random, 12, settings);
  index_conformance_run<IndexT, M>(200, 37, IndexData::Wide, 13, settings);
  index_conformance_run<IndexT, M>(300, 8, IndexData::Clustered, 21, settings);
  index_conformance_run<IndexT, M>(300, 8, IndexData::Tied, 31, settings);
  index_conformance_run<IndexT, M>(120, 56, IndexData::Tied, 32, settings);
}

}  // namespace feeler::testing

/// Test cases for index template IndexT (a `template <class M> class`) over the built-in metrics; the optional
/// arguments initialise its Settings (designated initialisers). Random data runs under every built-in metric,
/// clustered and tied data under a representative few (each run costs a full sort per query).
#define FEELER_INDEX_CONFORMANCE_TESTS(IndexT, ...)                                                                   \
  TEST_CASE_TEMPLATE("index conformance: " #IndexT " on random data", M, ::feeler::WeightedL1, ::feeler::ScaledL1,    \
                     ::feeler::L1, ::feeler::L2) {                                                                    \
    const typename IndexT<M>::Settings settings{__VA_ARGS__};                                                         \
    ::feeler::testing::index_conformance_run<IndexT, M>(300, 56, ::feeler::testing::IndexData::Random, 11, settings); \
    ::feeler::testing::index_conformance_run<IndexT, M>(250, 6, ::feeler::testing::IndexData::Random, 12, settings);  \
    ::feeler::testing::index_conformance_run<IndexT, M>(200, 37, ::feeler::testing::IndexData::Wide, 13, settings);   \
  }                                                                                                                   \
  TEST_CASE_TEMPLATE("index conformance: " #IndexT " on clustered data", M, ::feeler::WeightedL1, ::feeler::L2) {     \
    const typename IndexT<M>::Settings settings{__VA_ARGS__};                                                         \
    ::feeler::testing::index_conformance_run<IndexT, M>(300, 8, ::feeler::testing::IndexData::Clustered, 21,          \
                                                        settings);                                                    \
  }                                                                                                                   \
  TEST_CASE_TEMPLATE("index conformance: " #IndexT " on tied data", M, ::feeler::WeightedL1, ::feeler::L1,            \
                     ::feeler::L2) {                                                                                  \
    const typename IndexT<M>::Settings settings{__VA_ARGS__};                                                         \
    ::feeler::testing::index_conformance_run<IndexT, M>(300, 8, ::feeler::testing::IndexData::Tied, 31, settings);    \
    ::feeler::testing::index_conformance_run<IndexT, M>(120, 56, ::feeler::testing::IndexData::Tied, 32, settings);   \
  }
