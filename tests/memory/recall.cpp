#include <doctest/doctest.h>

#include <cmath>
#include <feeler/memory/memory.hpp>
#include <limits>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

namespace {
// dim 4 with L1 and the paper's similarity 1 - d: d = mean |a - b|; constant vectors make d the difference of
// the constants.
using feeler::test::c4;
using Mem = Memory<L1, BruteForceIndex, OneMinusDistance>;
// min_fit_records 2: the spread of these hand-sized memories is measured (hand arithmetic below).
const Mem::Settings four{.layout = DescriptorLayout::plain(4), .min_fit_records = 2};
}  // namespace

TEST_CASE("empty memory answers Unknown with confidence 0") {
  const Mem m(four);
  const Recall r = m.recall(c4(0.5f), 3);
  CHECK(r.label == Label::Unknown);
  CHECK(r.confidence == 0.0f);
  CHECK(r.neighbors.empty());
  CHECK(std::isinf(r.novelty));
}

TEST_CASE("paper vote: summed similarities per label, hand-computed") {
  Mem m(four);
  const RecordId a = m.add(c4(0.125f), Label::Traversable, 1.0).id;     // d 0.125, s 0.875
  const RecordId b = m.add(c4(0.25f), Label::NotTraversable, 2.0).id;   // d 0.25, s 0.75
  const RecordId c = m.add(c4(0.375f), Label::NotTraversable, 3.0).id;  // d 0.375, s 0.625
  const auto q = c4(0.0f);

  const Recall r1 = m.recall(q, 1);
  CHECK(r1.label == Label::Traversable);
  CHECK(r1.confidence == 0.875f);
  // Spread: nearest-neighbour distances 0.125 (a), 0.125 (b), 0.125 (c): median 0.125; novelty = 0.125 / 0.125.
  CHECK(m.spread() == 0.125f);
  CHECK(r1.spread == 0.125f);
  CHECK(r1.novelty == 1.0f);
  REQUIRE(r1.neighbors.size() == 1);
  CHECK(r1.neighbors[0].id == a);

  const Recall r2 = m.recall(q, 2);  // T 0.875 vs NT 0.75
  CHECK(r2.label == Label::Traversable);
  CHECK(r2.confidence == 0.875f / 2);

  const Recall r3 = m.recall(q, 3);  // T 0.875 vs NT 1.375
  CHECK(r3.label == Label::NotTraversable);
  CHECK(r3.confidence == doctest::Approx(1.375f / 3));
  CHECK(r3.traversable_score == 0.875f);
  CHECK(r3.not_traversable_score == 1.375f);
  REQUIRE(r3.neighbors.size() == 3);
  CHECK(r3.neighbors[1].id == b);
  CHECK(r3.neighbors[2].id == c);
  CHECK(r3.neighbors[2].similarity == 0.625f);

  // k larger than the memory: all three, confidence divides by the 3 used.
  const Recall r9 = m.recall(q, 9);
  CHECK(r9.neighbors.size() == 3);
  CHECK(r9.k_requested == 9);
  CHECK(r9.confidence == r3.confidence);
}

TEST_CASE("equal sums go to NotTraversable; equal distances to the lowest id") {
  Mem m(four);
  m.add(c4(0.5f), Label::Traversable, 0.0);     // id 1, d 0.25 from 0.25
  m.add(c4(0.0f), Label::NotTraversable, 0.0);  // id 2, d 0.25
  const Recall r = m.recall(c4(0.25f), 2);
  CHECK(r.tie);
  CHECK(r.label == Label::NotTraversable);
  CHECK(r.confidence == 0.375f);  // 0.75 / 2
  const Recall r1 = m.recall(c4(0.25f), 1);
  REQUIRE(r1.neighbors.size() == 1);
  CHECK(r1.neighbors[0].id == 1);  // tie in distance: lowest id
  CHECK(r1.label == Label::Traversable);
}

TEST_CASE("relabel keeps the id and changes the vote") {
  Mem m(four);
  const RecordId id = m.add(c4(0.5f), Label::Traversable, 1.0).id;
  m.add(c4(1.0f), Label::Traversable, 2.0);
  CHECK(m.recall(c4(0.5f), 1).label == Label::Traversable);
  m.relabel(id, Label::NotTraversable, 3.0);
  const Recall r = m.recall(c4(0.5f), 1);
  CHECK(r.label == Label::NotTraversable);
  CHECK(r.neighbors[0].id == id);
  CHECK(m.count(Label::NotTraversable) == 1);
  CHECK(m.count(Label::Traversable) == 1);
  CHECK(m.find(id)->provenance.relabels == 1);
  CHECK(m.find(id)->provenance.timestamp_s == 1.0);
  CHECK_THROWS_AS(m.relabel(999, Label::Traversable, 4.0), InvalidArgument);
  CHECK_THROWS_AS(m.relabel(id, Label::Unknown, 4.0), InvalidArgument);
  CHECK_THROWS_AS(m.relabel(id, static_cast<Label>(7), 4.0), InvalidArgument);
}

TEST_CASE("bad input is refused") {
  Mem m(four);
  CHECK_THROWS_AS(m.add(std::vector<float>(5, 0.0f), Label::Traversable, 0.0), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(2e15f), Label::Traversable, 0.0), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(std::nanf("")), Label::Traversable, 0.0), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(std::numeric_limits<float>::infinity()), Label::Traversable, 0.0), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(0.5f), Label::Unknown, 0.0), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(0.5f), static_cast<Label>(9), 0.0), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(0.5f), Label::Traversable, 0.0, static_cast<Source>(9)), InvalidArgument);
  CHECK_THROWS_AS(m.add(c4(0.5f), Label::Traversable, std::nan("")), InvalidArgument);
  CHECK_THROWS_AS(m.recall(std::vector<float>(8, 0.0f)), InvalidArgument);
  CHECK_THROWS_AS(m.recall(c4(0.5f), 0), InvalidArgument);
  CHECK_THROWS_AS(m.recall(c4(0.5f), kMaxNeighbors + 1), InvalidArgument);
  CHECK_THROWS_AS(Mem(Mem::Settings{.layout = DescriptorLayout::plain(4), .capacity = 1}), InvalidArgument);
  CHECK_THROWS_AS(Mem(Mem::Settings{}), InvalidArgument);  // no layout given
  CHECK_THROWS_AS(Mem(Mem::Settings{.layout = DescriptorLayout::plain(4), .k = 0}), InvalidArgument);
  CHECK(m.empty());
  // Any finite values within the bound are descriptors: no [0,1] assumption, no multiple of 4.
  Mem odd(Mem::Settings{.layout = DescriptorLayout::plain(7)});
  CHECK_NOTHROW(odd.add(std::vector<float>(7, -5.0f), Label::Traversable, 0.0));
  CHECK_NOTHROW(odd.add(std::vector<float>(7, 200.0f), Label::NotTraversable, 0.0));
  CHECK(odd.recall(std::vector<float>(7, 190.0f), 1).label == Label::NotTraversable);
}

TEST_CASE("bounded memory evicts the oldest of the larger label") {
  Mem m(Mem::Settings{.layout = DescriptorLayout::plain(4), .capacity = 4});
  for (int i = 0; i < 4; ++i) CHECK_FALSE(m.add(c4(0.1f * i), Label::Traversable, i).evicted);  // ids 1..4
  // Full with 4 T; adding NT: counts would be T 4, NT 1 -> the oldest T (id 1) goes.
  auto r = m.add(c4(0.9f), Label::NotTraversable, 5);
  REQUIRE(r.evicted);
  CHECK(*r.evicted == 1);
  // T 3, NT 1; adding NT: T 3, NT 2 -> oldest T (id 2).
  CHECK(*m.add(c4(0.8f), Label::NotTraversable, 6).evicted == 2);
  // T 2, NT 2; adding NT: NT 3 > T 2 -> oldest NT (id 5).
  CHECK(*m.add(c4(0.7f), Label::NotTraversable, 7).evicted == 5);
  // T 2, NT 2; adding T: T 3 -> oldest T (id 3).
  CHECK(*m.add(c4(0.2f), Label::Traversable, 8).evicted == 3);
  CHECK(m.size() == 4);
  CHECK_FALSE(m.find(1));
  CHECK(m.find(4));
}

TEST_CASE("bounded memory keeps both labels over a long random run") {
  Mem m(Mem::Settings{.layout = DescriptorLayout::plain(4), .capacity = 3});
  std::uint64_t x = 12345;
  bool seen[2] = {false, false};
  for (int i = 0; i < 3000; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    // Heavily skewed towards Traversable so the minority is under pressure.
    const Label l = ((x >> 33) % 10 == 0) ? Label::NotTraversable : Label::Traversable;
    seen[static_cast<int>(l)] = true;
    m.add(c4(static_cast<float>((x >> 40) % 100) / 100.0f), l, i);
    REQUIRE(m.size() <= 3);
    if (seen[0]) REQUIRE(m.count(Label::NotTraversable) >= 1);
    if (seen[1]) REQUIRE(m.count(Label::Traversable) >= 1);
  }
  CHECK(m.store().slots() < 200);  // tombstones are compacted away
}
