// Every MemoryIndex through the same checks, as manif's MANIF_TEST does for its groups: the exact k nearest
// ids against an independent full sort, on random, clustered and tied data, after removals and
// compaction, leaving one slot out, with k above the size and on an empty store. To check your own
// index, add it to the type lists below.
#include <doctest/doctest.h>

#include <algorithm>
#include <feeler/memory/brute_force_index.hpp>
#include <feeler/memory/kdtree_index.hpp>
#include <feeler/memory/metrics.hpp>
#include <utility>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

namespace {

enum class Data { Random, Clustered, Tied, Wide };

// Wide: the acceptance range of a non-histogram descriptor, values in [-5, 200].
std::vector<float> draw(test::SplitMix& g, std::size_t dim, Data data) {
  switch (data) {
    case Data::Random:
      return test::random_descriptor(g, dim);
    case Data::Tied:
      return test::grid_descriptor(g, dim);
    case Data::Wide: {
      std::vector<float> d(dim);
      for (float& v : d) v = -5.0f + 205.0f * g.uniformf();
      return d;
    }
    case Data::Clustered: {
      test::SplitMix centre{1000 + g.below(6)};
      std::vector<float> d(dim);
      for (float& v : d) v = centre.uniformf() + 0.02f * (g.uniformf() - 0.5f);
      return d;
    }
  }
  return {};
}

DescriptorLayout layout_of(std::size_t dim) {
  if (dim % 4 != 0) return DescriptorLayout::plain(dim);
  DescriptorLayout l{"four_blocks", "v1", dim, {}};
  for (std::size_t b = 0; b < 4; ++b)
    l.blocks.push_back({std::string(1, 'b').append(std::to_string(b)), b * dim / 4, dim / 4, 0.1f + 0.2f * b, 0.2f});
  return l;
}

template <class M>
M make_metric(std::size_t dim) {
  return M(layout_of(dim));
}

// The reference: every live slot but `skip`, sorted by (metric distance, id).
template <class M>
std::vector<std::pair<float, RecordId>> reference(const RecordStore& st, const M& m, const float* q, std::size_t skip) {
  std::vector<std::pair<float, RecordId>> all;
  for (std::size_t s = 0; s < st.slots(); ++s)
    if (st.alive(s) && s != skip) all.emplace_back(m.distance(q, st.descriptor(s), st.dim()), st.id(s));
  std::sort(all.begin(), all.end());
  return all;
}

template <class Index, class M>
void check_queries(const RecordStore& st, const M& m, const Index& index, test::SplitMix& g, Data data) {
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
      REQUIRE(n == std::min(k, ref.size()));
      for (std::size_t j = 0; j < n; ++j) {
        REQUIRE(out[j].id == ref[j].second);
        REQUIRE(out[j].distance == doctest::Approx(ref[j].first).epsilon(1e-5));
        REQUIRE(out[j].label == st.label(*st.find(out[j].id)));
      }
    }
  }
}

// Adds n records (ids 1..n), removes every fifth and then a run (tombstones, then compaction), checking as it goes.
template <template <class> class IndexT, class M>
void run_suite(std::size_t n, std::size_t dim, Data data, std::uint64_t seed) {
  using Index = IndexT<M>;
  static_assert(MemoryIndex<Index, M>);
  const M m = make_metric<M>(dim);
  RecordStore st(dim);
  typename Index::Settings settings{};
  if constexpr (requires { settings.min_tail; }) settings.min_tail = 16;  // exercise tree, tail and rebuilds
  Index index(st, m, settings);
  test::SplitMix g{seed};
  std::vector<Neighbor> none;
  CHECK(index.search(draw(g, dim, data).data(), none) == 0);  // k = 0
  std::vector<Neighbor> out(5);
  CHECK(index.search(draw(g, dim, data).data(), out) == 0);  // empty store
  for (std::size_t i = 1; i <= n; ++i) {
    st.append(draw(g, dim, data), g.below(2) ? Label::Traversable : Label::NotTraversable, {i, 0.0, Source::Probe, 0});
    index.sync();
    if (i % 50 == 0 || i == n || i < 4) check_queries(st, m, index, g, data);
  }
  for (RecordId id = 5; id <= n; id += 5) {
    st.remove(*st.find(id));
    index.sync();
  }
  check_queries(st, m, index, g, data);
  for (RecordId id = 1; id <= n; ++id)
    if (id % 5 != 0 && id % 3 == 0) {
      st.remove(*st.find(id));
      if (st.compact_if_sparse()) break;
      index.sync();
    }
  index.sync();
  check_queries(st, m, index, g, data);
}

}  // namespace

#define FEELER_INDEX_SUITE(IndexT)                                                                       \
  TEST_CASE_TEMPLATE("index conformance: " #IndexT " on random data", M, WeightedL1, ScaledL1, L1, L2) { \
    run_suite<IndexT, M>(300, 56, Data::Random, 11);                                                     \
    run_suite<IndexT, M>(250, 6, Data::Random, 12); /* low dimension: a tree really prunes */            \
    run_suite<IndexT, M>(200, 37, Data::Wide, 13);                                                       \
  }                                                                                                      \
  TEST_CASE_TEMPLATE("index conformance: " #IndexT " on clustered data", M, WeightedL1, L2) {            \
    run_suite<IndexT, M>(300, 8, Data::Clustered, 21);                                                   \
  }                                                                                                      \
  TEST_CASE_TEMPLATE("index conformance: " #IndexT " on tied data", M, WeightedL1, L1, L2) {             \
    run_suite<IndexT, M>(300, 8, Data::Tied, 31);                                                        \
    run_suite<IndexT, M>(120, 56, Data::Tied, 32);                                                       \
  }

FEELER_INDEX_SUITE(BruteForceIndex)
FEELER_INDEX_SUITE(KdTreeIndex)

TEST_CASE("the kd-tree index really uses its tree and rebuilds as the store grows") {
  const DescriptorLayout layout = DescriptorLayout::plain(6);
  const L2 m(layout);
  RecordStore st(6);
  KdTreeIndex<L2> index(st, m, {.min_tail = 16});
  test::SplitMix g{5};
  for (std::size_t i = 1; i <= 400; ++i) {
    st.append(test::random_descriptor(g, 6), Label::Traversable, {i, 0.0, Source::Probe, 0});
    index.sync();
  }
  CHECK(index.indexed() > 300);
  CHECK(index.rebuilds() > 3);
  CHECK(index.tree_bytes() > 0);
}

TEST_CASE("the kd-tree index was built against the nanoflann the build asked for") {
#if defined(FEELER_EXPECTED_NANOFLANN_VERSION)
  CHECK(nano::kVersion == FEELER_EXPECTED_NANOFLANN_VERSION);
#else
  CHECK(nano::kVersion >= 0x140u);
#endif
}
