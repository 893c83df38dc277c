// Every built-in MemoryIndex through the installed conformance suite (feeler/testing/index_conformance.hpp,
// which a user's doctest runs on their own index the same way), and what only the kd-tree has.
#include <doctest/doctest.h>

#include <feeler/memory/brute_force_index.hpp>
#include <feeler/memory/kdtree_index.hpp>
#include <feeler/memory/metrics.hpp>
#include <feeler/testing/index_conformance.hpp>

#include "memory/helpers.hpp"

using namespace feeler;

FEELER_INDEX_CONFORMANCE_TESTS(BruteForceIndex)
FEELER_INDEX_CONFORMANCE_TESTS(KdTreeIndex, .min_tail = 16)  // a short tail: exercise tree, tail and rebuilds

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
