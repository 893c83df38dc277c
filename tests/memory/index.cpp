#include <doctest/doctest.h>

#include <feeler/memory/kdtree_index.hpp>
#include <feeler/memory/memory.hpp>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

namespace {

template <class M>
M make_metric(std::size_t dim) {
  if constexpr (std::is_same_v<M, WeightedL1>)
    return WeightedL1(dim, {.weights = {.n = 0.4f, .w = 0.1f, .p = 0.3f, .rho = 0.2f}});
  else
    return M(dim);
}

// Both indices must give the same neighbours: same distances (bitwise, both use the metric's accumulate)
// and, with ties broken by lowest id, the same ids.
template <class M>
void compare_indices(std::size_t n, std::size_t dim, bool grid, std::uint64_t seed, std::size_t capacity = 0) {
  using Brute = Memory<M, BruteForceIndex>;
  using Tree = Memory<M, KdTreeIndex>;
  Brute brute(typename Brute::Settings{.dim = dim, .capacity = capacity}, make_metric<M>(dim));
  Tree tree(
      typename Tree::Settings{.dim = dim, .capacity = capacity, .index = {.min_tail = 16, .tail_fraction = 0.25f}},
      make_metric<M>(dim));
  test::SplitMix g{seed};
  auto draw = [&] { return grid ? test::grid_descriptor(g, dim) : test::random_descriptor(g, dim); };
  for (std::size_t i = 0; i < n; ++i) {
    const auto d = draw();
    const Label l = g.below(2) ? Label::Traversable : Label::NotTraversable;
    const auto rb = brute.add(d, l, static_cast<double>(i));
    const auto rt = tree.add(d, l, static_cast<double>(i));
    REQUIRE(rb.id == rt.id);
    REQUIRE(rb.evicted == rt.evicted);
    if (i % 7 == 0 || i + 1 == n) {
      for (std::size_t k : {std::size_t{1}, std::size_t{3}, std::size_t{5}, std::size_t{12}}) {
        const auto q = draw();
        const Recall a = brute.recall(q, k), b = tree.recall(q, k);
        REQUIRE(a.neighbors.size() == std::min(k, brute.size()));
        REQUIRE(a.neighbors.size() == b.neighbors.size());
        for (std::size_t j = 0; j < a.neighbors.size(); ++j) {
          REQUIRE(a.neighbors[j].distance == b.neighbors[j].distance);
          REQUIRE(a.neighbors[j].id == b.neighbors[j].id);
        }
        REQUIRE(a.label == b.label);
        REQUIRE(a.confidence == b.confidence);
      }
    }
  }
  if (n > 200) CHECK(tree.index().indexed() > 0);  // the tree part was really used
}

// Reference: the k nearest by sorting every record, independent of both indices.
template <class M>
void check_against_sort(std::size_t n, std::size_t dim, std::uint64_t seed) {
  Memory<M, KdTreeIndex> mem(typename Memory<M, KdTreeIndex>::Settings{.dim = dim, .index = {.min_tail = 8}},
                             make_metric<M>(dim));
  test::SplitMix g{seed};
  std::vector<std::vector<float>> all;
  for (std::size_t i = 0; i < n; ++i) {
    all.push_back(test::random_descriptor(g, dim));
    mem.add(all.back(), Label::Traversable, 0.0);
  }
  const M metric = make_metric<M>(dim);
  for (int t = 0; t < 20; ++t) {
    const auto q = test::random_descriptor(g, dim);
    std::vector<std::pair<float, RecordId>> ref;
    for (std::size_t i = 0; i < n; ++i) ref.emplace_back(metric.distance(q.data(), all[i].data(), dim), i + 1);
    std::sort(ref.begin(), ref.end());
    const Recall r = mem.recall(q, 5);
    for (std::size_t j = 0; j < 5; ++j) {
      CHECK(r.neighbors[j].id == ref[j].second);
      CHECK(r.neighbors[j].distance == doctest::Approx(ref[j].first).epsilon(1e-5));
    }
  }
}

}  // namespace

TEST_CASE_TEMPLATE("kd-tree equals brute force on seeded random descriptors", M, WeightedL1, L1, L2) {
  compare_indices<M>(600, 56, false, 11);
  compare_indices<M>(300, 8, false, 12);  // low dimension: the tree actually prunes
}

TEST_CASE_TEMPLATE("kd-tree equals brute force on an integer grid (many exact ties)", M, WeightedL1, L1, L2) {
  compare_indices<M>(500, 8, true, 21);
  compare_indices<M>(400, 56, true, 22);
}

TEST_CASE_TEMPLATE("kd-tree equals brute force with eviction (tombstones, compaction)", M, WeightedL1, L2) {
  compare_indices<M>(700, 8, false, 31, 150);
  compare_indices<M>(500, 8, true, 32, 40);
}

TEST_CASE_TEMPLATE("tiny and empty memories", M, WeightedL1, L1) {
  for (std::size_t n = 0; n <= 3; ++n) compare_indices<M>(n, 8, false, 40 + n);
  const Memory<M, KdTreeIndex> empty(typename Memory<M, KdTreeIndex>::Settings{.dim = 8}, make_metric<M>(8));
  CHECK(empty.recall(std::vector<float>(8, 0.5f), 5).label == Label::Unknown);
}

TEST_CASE_TEMPLATE("both indices agree with a full sort", M, WeightedL1, L1, L2) {
  check_against_sort<M>(400, 56, 51);
  check_against_sort<M>(400, 4, 52);
}

TEST_CASE("the kd-tree index was built against the nanoflann the build asked for") {
#if defined(FEELER_EXPECTED_NANOFLANN_VERSION)
  CHECK(nano::version == FEELER_EXPECTED_NANOFLANN_VERSION);
#else
  CHECK(nano::version >= 0x140u);
#endif
}
