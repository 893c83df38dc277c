#include <doctest/doctest.h>

#include <feeler/memory/evaluation.hpp>
#include <feeler/memory/memory.hpp>
#include <feeler/memory/weight_tuning.hpp>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

TEST_CASE("leave-one-out on a hand-made memory") {
  // One line (dim 4), L1 on constant vectors: two clusters and one mislabelled record.
  Memory<L1> m(Memory<L1>::Settings{.dim = 4});
  auto c4 = [](float v) { return std::vector<float>(4, v); };
  m.add(c4(0.0f), Label::Traversable, 0);       // id 1
  m.add(c4(0.125f), Label::Traversable, 0);     // id 2
  m.add(c4(0.25f), Label::NotTraversable, 0);   // id 3: among traversables
  m.add(c4(0.875f), Label::NotTraversable, 0);  // id 4
  m.add(c4(1.0f), Label::NotTraversable, 0);    // id 5
  // k = 1: 1 -> nearest 2 (T) ok; 2 -> 1 and 3 both at 0.125, lowest id 1 (T) ok; 3 -> 2 (T) wrong;
  // 4 -> 5 (NT) ok; 5 -> 4 ok.  4 of 5.
  const LeaveOneOut r1 = leave_one_out(m, 1);
  CHECK(r1.evaluated == 5);
  CHECK(r1.correct == 4);
  CHECK(r1.accuracy == doctest::Approx(0.8));
  CHECK(r1.at(Label::NotTraversable, Label::Traversable) == 1);
  CHECK(r1.at(Label::Traversable, Label::Traversable) == 2);
  CHECK(r1.at(Label::NotTraversable, Label::NotTraversable) == 2);
  // k = 3: id 1 -> {2 T s.875, 3 NT s.75, 4 NT s.125}: T .875 < NT .875? NT = 0.75 + 0.125 = 0.875 -> tie -> NT, wrong.
  const LeaveOneOut r3 = leave_one_out(m, 3);
  CHECK(r3.at(Label::Traversable, Label::NotTraversable) >= 1);
  CHECK(r3.evaluated == 5);

  Memory<L1> single(Memory<L1>::Settings{.dim = 4});
  single.add(c4(0.5f), Label::Traversable, 0);
  const LeaveOneOut r = leave_one_out(single, 1);
  CHECK(r.correct == 0);
  CHECK(r.at(Label::Traversable, Label::Unknown) == 1);
}

TEST_CASE("weight tuning finds the one informative metric") {
  // dim 8 (2 lines). Only the P block carries the label; N, W, rho are noise. The tuner must put
  // (nearly) all weight on P and beat equal weights.
  test::SplitMix g{99};
  Memory<WeightedL1> m(Memory<WeightedL1>::Settings{.dim = 8});
  for (int i = 0; i < 80; ++i) {
    const bool trav = i % 2 == 0;
    std::vector<float> d = test::random_descriptor(g, 8);
    d[4] = d[5] = trav ? 0.40f + 0.05f * g.uniformf() : 0.55f + 0.05f * g.uniformf();
    m.add(d, trav ? Label::Traversable : Label::NotTraversable, i);
  }
  const double equal = leave_one_out(m, 3).accuracy;
  const WeightTuning t = tune_weights(m, {.step = 0.25f, .k = 3});
  CHECK(t.candidates == 35);  // C(4 + 3, 3) points of the simplex with step 1/4
  CHECK(t.accuracy == 1.0);
  CHECK(t.evaluation.accuracy == 1.0);
  CHECK(t.weights.p >= 0.5f);
  CHECK(equal < 0.9);  // the noise blocks drown the signal under equal weights
  // Deterministic: same memory, same answer.
  const WeightTuning t2 = tune_weights(m, {.step = 0.25f, .k = 3});
  CHECK(t2.weights.n == t.weights.n);
  CHECK(t2.weights.p == t.weights.p);
  CHECK_THROWS_AS(tune_weights(m, {.step = 0.3f}), InvalidArgument);
}
