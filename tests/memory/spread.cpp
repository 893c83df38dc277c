// The memory's spread, the calibrated similarity and allocation-free recall.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <feeler/memory/kdtree_index.hpp>
#include <feeler/memory/memory.hpp>
#include <new>
#include <string>
#include <vector>

#include "memory/helpers.hpp"

// Counts every allocation of this test binary (a pass-through: only the count is added). Every form of new
// and delete (plain, nothrow, array) is replaced together, so sanitizers see matching pairs; GCC cannot
// tell that they match.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<std::size_t> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

using namespace feeler;

namespace {
std::vector<float> one(float v) { return {v}; }

// A memory refitted from scratch on `m`'s live records, with their own ids (so the same seeded sample).
template <class Mem>
Mem from_scratch(const Mem& m) {
  Mem fresh(m.settings(), typename Mem::MetricType(m.layout()));
  const RecordStore& st = m.store();
  fresh.batch([&] {
    for (std::size_t s = 0; s < st.slots(); ++s)
      if (st.alive(s)) fresh.restore(st.provenance(s), {st.descriptor(s), st.dim()}, st.label(s));
  });
  return fresh;
}
}  // namespace

TEST_CASE("the spread is the median of the positive nearest-neighbour distances") {
  using Mem = Memory<L1, BruteForceIndex, OneMinusDistance>;
  Mem m(Mem::Settings{.layout = DescriptorLayout::plain(1), .min_fit_records = 2});
  CHECK(m.spread() == 0);  // empty: nothing to measure
  m.add(one(0), Label::Traversable, 0);
  CHECK(m.spread() == 0);  // one record has no neighbour
  m.add(one(0), Label::Traversable, 0);
  CHECK(m.spread() == 0);  // a duplicate is no spread either
  m.remove(2);
  for (float v : {1.0f, 3.0f, 7.0f}) m.add(one(v), Label::Traversable, 0);
  CHECK(m.spread() == 1.5f);                // nearest distances 1, 1, 2, 4
  m.add(one(0), Label::NotTraversable, 0);  // a duplicate: its distance 0 does not count
  CHECK(m.spread() == 2.0f);                // 1, 2, 4
  m.remove(5);                              // the 7
  CHECK(m.spread() == 1.5f);                // 1, 2
}

TEST_CASE_TEMPLATE("incremental spread and scales equal a refit from scratch after every change", M, ScaledL1,
                   WeightedL1) {
  using Mem = Memory<M, KdTreeIndex, ExponentialSimilarity>;
  DescriptorLayout l{"mix", "v1", 5, {{"a", 0, 3, 1.0f, 0.1f}, {"b", 3, 2, 0.5f, 10.0f}}};
  // Small samples so that records leave and enter them often.
  Mem m(typename Mem::Settings{
      .layout = l, .capacity = 90, .index = {.min_tail = 8}, .fit_sample = 24, .spread_sample = 9});
  test::SplitMix g{77};
  auto draw = [&] {
    std::vector<float> d(5);
    for (std::size_t i = 0; i < 3; ++i) d[i] = g.uniformf();
    d[3] = 100 * g.uniformf();
    d[4] = g.below(4) == 0 ? d[0] : 50 * g.uniformf();
    return d;
  };
  for (int step = 0; step < 400; ++step) {
    if (step % 9 == 4 && m.size() > 3) {
      RecordId id;
      do id = 1 + g.below(m.next_id() - 1);
      while (!m.find(id));
      m.remove(id);
    } else if (step % 37 == 0) {
      std::vector<float> many;
      std::vector<Label> labels;
      for (int i = 0; i < 5; ++i) {
        const auto d = draw();
        many.insert(many.end(), d.begin(), d.end());
        labels.push_back(Label::Traversable);
      }
      m.add_many(many, labels, step);
    } else {
      m.add(draw(), g.below(2) ? Label::Traversable : Label::NotTraversable, step);
    }
    const Mem ref = from_scratch(m);
    REQUIRE(m.spread() == ref.spread());
    if constexpr (std::is_same_v<M, ScaledL1>) {
      for (std::size_t i = 0; i < 5; ++i) REQUIRE(m.metric().scales()[i] == ref.metric().scales()[i]);
    }
  }
}

TEST_CASE("the exponential similarity: exp(-d / s), so duplicates recall high and strangers low") {
  test::SplitMix g{11};
  const DescriptorLayout l = DescriptorLayout::plain(16);
  Memory<L1, BruteForceIndex, ExponentialSimilarity> robot(l);
  Memory<L1, BruteForceIndex, OneMinusDistance> paper(l);
  // Two tight classes of values in [0, 1], as line-histogram ratios are.
  for (int i = 0; i < 60; ++i) {
    std::vector<float> d(16);
    const bool t = i % 2 == 0;
    for (float& v : d) v = (t ? 0.3f : 0.5f) + 0.05f * g.uniformf();
    robot.add(d, t ? Label::Traversable : Label::NotTraversable, i);
    paper.add(d, t ? Label::Traversable : Label::NotTraversable, i);
  }
  const Recall near = robot.recall(std::vector<float>(16, 0.325f));
  REQUIRE(near.neighbors.size() == 5);
  for (const Neighbor& n : near.neighbors)
    CHECK(n.similarity == doctest::Approx(std::exp(-n.distance / (8 * robot.spread()))).epsilon(1e-6));
  CHECK(near.label == Label::Traversable);
  CHECK(near.confidence > 0.7f);  // width 8: neighbours at about one spread vote with about exp(-1/8)
  CHECK(near.novelty < 2.0f);
  // Something unlike every record: the paper's map still gives about 0.5-0.7, the calibrated one almost 0.
  const std::vector<float> stranger(16, 1.0f);
  CHECK(paper.recall(stranger).confidence > 0.4f);
  CHECK(robot.recall(stranger).confidence < 0.05f);
  CHECK(robot.recall(stranger).novelty > 10.0f);
  // The kernel width is a named setting.
  Memory<L1, BruteForceIndex, ExponentialSimilarity> wide(Memory<L1>::Settings{.layout = l, .min_fit_records = 2},
                                                          L1(l), ExponentialSimilarity({.width = 4.0f}));
  wide.add(std::vector<float>(16, 0.3f), Label::Traversable, 0);
  wide.add(std::vector<float>(16, 0.5f), Label::Traversable, 0);
  const Recall w = wide.recall(std::vector<float>(16, 0.4f), 1);
  CHECK(w.neighbors[0].similarity == doctest::Approx(std::exp(-0.1 / (4.0 * 0.2))).epsilon(1e-5));
  CHECK(ExponentialSimilarity().settings().width == 8.0f);
  CHECK_THROWS_AS(ExponentialSimilarity({.width = 0}), InvalidArgument);
}

TEST_CASE("a memory without a spread knows its duplicates only") {
  Memory<L1> m(Memory<L1>::Settings{.layout = DescriptorLayout::plain(1), .min_fit_records = 2});
  m.add(one(0.5f), Label::Traversable, 0);
  const Recall same = m.recall(one(0.5f), 1), near = m.recall(one(0.51f), 1);
  CHECK(same.confidence == 1.0f);
  CHECK(same.novelty == 0.0f);
  CHECK(near.neighbors[0].similarity == 0.0f);
  CHECK(near.confidence == 0.0f);
  CHECK(std::isinf(near.novelty));
  m.add(one(0.6f), Label::Traversable, 0);  // two distinct records: a spread of 0.1
  CHECK(m.spread() == doctest::Approx(0.1f));
  CHECK(m.recall(one(0.51f), 1).confidence > 0.9f);
  // By default eight records are needed before anything is fitted.
  Memory<L1> young(DescriptorLayout::plain(1));
  for (int i = 0; i < 7; ++i) young.add(one(0.1f * i), Label::Traversable, 0);
  CHECK(young.spread() == 0);
  young.add(one(0.7f), Label::Traversable, 0);
  CHECK(young.spread() == doctest::Approx(0.1f));
  young.remove(1);
  CHECK(young.spread() == 0);
  // The paper's similarity does not use the spread: 1 - d from the first record on.
  Memory<L1, BruteForceIndex, OneMinusDistance> paper(DescriptorLayout::plain(1));
  paper.add(one(0.5f), Label::Traversable, 0);
  CHECK(paper.recall(one(0.51f), 1).confidence == doctest::Approx(0.99f));
}

namespace {
// 1 - d, with and without saying that it ignores the spread.
struct UndeclaredOneMinus {
  static constexpr const char* name = "undeclared_one_minus";
  float similarity(float d, float) const { return d < 1.0f ? 1.0f - d : 0.0f; }
  std::string settings_id() const { return {}; }
};
struct DeclaredOneMinus : UndeclaredOneMinus {
  static constexpr bool uses_spread = false;
};
}  // namespace

TEST_CASE("a similarity that declares no uses_spread is taken to read the spread (the safe side)") {
  static_assert(similarity_uses_spread_v<UndeclaredOneMinus>);
  static_assert(!similarity_uses_spread_v<DeclaredOneMinus>);
  static_assert(!similarity_uses_spread_v<OneMinusDistance> && similarity_uses_spread_v<ExponentialSimilarity>);
  static_assert(Memory<L1, BruteForceIndex, UndeclaredOneMinus>::fits_to_records);
  static_assert(!Memory<L1, BruteForceIndex, DeclaredOneMinus>::fits_to_records);
  // One record, so no spread yet: only the declared map is asked; the other knows duplicates only.
  Memory<L1, BruteForceIndex, UndeclaredOneMinus> undeclared(DescriptorLayout::plain(1));
  Memory<L1, BruteForceIndex, DeclaredOneMinus> declared(DescriptorLayout::plain(1));
  undeclared.add(one(0.5f), Label::Traversable, 0);
  declared.add(one(0.5f), Label::Traversable, 0);
  CHECK(undeclared.recall(one(0.51f), 1).neighbors[0].similarity == 0.0f);
  CHECK(declared.recall(one(0.51f), 1).neighbors[0].similarity == doctest::Approx(0.99f));
}

TEST_CASE("recall_into allocates nothing once warm") {
  test::SplitMix g{5};
  const DescriptorLayout l = DescriptorLayout::plain(56);
  Memory<> m(l);
  for (int i = 0; i < 500; ++i)
    m.add(test::random_descriptor(g, 56), i % 2 ? Label::Traversable : Label::NotTraversable, i);
  const auto q = test::random_descriptor(g, 56);
  Recall r;
  m.recall_into(q, r);  // warm-up: the neighbour buffer grows once
  const std::size_t before = g_allocations.load();
  for (int i = 0; i < 100; ++i) m.recall_into(q, r);
  CHECK(g_allocations.load() - before == 0);
  CHECK(r.neighbors.size() == 5);
  // The counter itself works: a plain recall allocates its result.
  const std::size_t again = g_allocations.load();
  const Recall fresh = m.recall(q);
  CHECK(g_allocations.load() > again);
  CHECK(fresh.label == r.label);
}
