#include <doctest/doctest.h>

#include <feeler/memory/evaluation.hpp>
#include <feeler/memory/memory.hpp>
#include <feeler/memory/weight_tuning.hpp>
#include <vector>

#include "memory/helpers.hpp"

using namespace feeler;

namespace {
using feeler::test::c4;
using PaperL1 = Memory<L1, BruteForceIndex, OneMinusDistance>;
}  // namespace

TEST_CASE("leave-one-out on a hand-made memory") {
  // L1 on constant vectors, similarity 1 - d: two clusters and one mislabelled record.
  PaperL1 m(DescriptorLayout::plain(4));
  m.add(c4(0.0f), Label::Traversable, 0);       // id 1
  m.add(c4(0.125f), Label::Traversable, 0);     // id 2
  m.add(c4(0.25f), Label::NotTraversable, 0);   // id 3: among traversables
  m.add(c4(0.875f), Label::NotTraversable, 0);  // id 4
  m.add(c4(1.0f), Label::NotTraversable, 0);    // id 5
  // k = 1: 1 -> nearest 2 (T) ok; 2 -> 1 and 3 both at 0.125, lowest id 1 (T) ok; 3 -> 2 (T) wrong;
  // 4 -> 5 (NT) ok; 5 -> 4 ok.  4 of 5.
  const LeaveOneOut r1 = leave_one_out(m, 1);
  CHECK(r1.evaluated == 5);
  CHECK(r1.folds == 5);
  CHECK(r1.correct == 4);
  CHECK(r1.accuracy == doctest::Approx(0.8));
  CHECK(r1.at(Label::NotTraversable, Label::Traversable) == 1);
  CHECK(r1.at(Label::Traversable, Label::Traversable) == 2);
  CHECK(r1.at(Label::NotTraversable, Label::NotTraversable) == 2);
  CHECK(r1.balanced_accuracy == doctest::Approx(0.5 * (2.0 / 2 + 2.0 / 3)));  // T 2 of 2, NT 2 of 3
  REQUIRE(r1.predictions.size() == 5);
  CHECK(r1.predictions[2].id == 3);
  CHECK(r1.predictions[2].predicted == Label::Traversable);

  PaperL1 single(DescriptorLayout::plain(4));
  single.add(c4(0.5f), Label::Traversable, 0);
  const LeaveOneOut r = leave_one_out(single, 1);
  CHECK(r.correct == 0);
  CHECK(r.at(Label::Traversable, Label::Unknown) == 1);
  CHECK(r.balanced_accuracy == 0.0);
}

TEST_CASE("grouped leave-one-out leaves every view of the object out") {
  // Two objects, three views each, views of one object close together; a third object of the other label
  // sits nearer to object A's views than object B does.
  PaperL1 m(DescriptorLayout::plain(4));
  for (float v : {0.10f, 0.11f, 0.12f}) m.add(c4(v), Label::Traversable, 0);     // ids 1-3: object A
  for (float v : {0.90f, 0.91f, 0.92f}) m.add(c4(v), Label::Traversable, 0);     // ids 4-6: object B
  for (float v : {0.30f, 0.31f, 0.32f}) m.add(c4(v), Label::NotTraversable, 0);  // ids 7-9: object C
  const auto object = [](RecordId id) { return (id - 1) / 3; };
  const LeaveOneOut views = leave_one_out(m, 1);
  const LeaveOneOut objects = leave_one_out(m, 1, object);
  CHECK(views.accuracy == 1.0);  // a twin view is always nearest: memorisation
  CHECK(objects.folds == 3);
  // Without its own views, A is recalled as C (not traversable), C as A (traversable); B as C.
  CHECK(objects.correct == 0);
  CHECK(objects.predictions[0].group == 0);
  CHECK(objects.predictions[8].group == 2);
}

TEST_CASE("leave-one-out refits scales and spread on each training fold") {
  // Independent reference: for every group, a memory built through the public API from the other groups.
  test::SplitMix g{4};
  DescriptorLayout l{"two", "v1", 5, {{"a", 0, 2, 1.0f, 0.1f}, {"b", 2, 3, 2.0f, 5.0f}}};
  Memory<> m(l);
  std::vector<std::vector<float>> rows;
  std::vector<Label> labels;
  for (int i = 0; i < 40; ++i) {
    const bool t = g.below(2) == 0;
    std::vector<float> d{g.uniformf() + (t ? 0.3f : 0.0f), g.uniformf(), 50 * g.uniformf(), -5 + 200 * g.uniformf(),
                         t ? 10.0f : 12.0f};
    rows.push_back(d);
    labels.push_back(t ? Label::Traversable : Label::NotTraversable);
    m.add(d, labels.back(), i);
  }
  const auto group = [](RecordId id) { return (id - 1) / 4; };  // ten objects of four views
  const LeaveOneOut r = leave_one_out(m, 5, group);
  REQUIRE(r.predictions.size() == 40);
  for (std::size_t held = 0; held < 10; ++held) {
    Memory<> fold(l);
    for (std::size_t i = 0; i < 40; ++i)
      if (i / 4 != held) fold.add(rows[i], labels[i], static_cast<double>(i));
    for (std::size_t i = held * 4; i < held * 4 + 4; ++i) {
      const Recall expect = fold.recall(rows[i], 5);
      CHECK(r.predictions[i].predicted == expect.label);
      CHECK(r.predictions[i].confidence == expect.confidence);
    }
  }
}

TEST_CASE("bootstrap interval of the balanced accuracy") {
  std::vector<Prediction> p;
  for (std::uint64_t g = 0; g < 40; ++g)
    for (int v = 0; v < 3; ++v) {
      const Label truth = g % 2 ? Label::Traversable : Label::NotTraversable;
      const bool right = g % 5 != 0;  // 8 groups of 40 wrong: balanced accuracy 0.8
      p.push_back({g * 3 + static_cast<RecordId>(v), g, truth,
                   right ? truth : (g % 2 ? Label::NotTraversable : Label::Traversable), 0.5f, 1.0f});
    }
  CHECK(score(p).balanced_accuracy == doctest::Approx(0.8));
  const Interval i = bootstrap_balanced_accuracy(p, {.resamples = 2000, .level = 0.95, .seed = 3});
  CHECK(i.low < 0.8);
  CHECK(i.high > 0.8);
  CHECK(i.low > 0.6);
  CHECK(i.high <= 1.0);
  const Interval again = bootstrap_balanced_accuracy(p, {.resamples = 2000, .level = 0.95, .seed = 3});
  CHECK(again.low == i.low);
  CHECK(again.high == i.high);
  const Interval narrow = bootstrap_balanced_accuracy(p, {.resamples = 2000, .level = 0.5, .seed = 3});
  CHECK(narrow.high - narrow.low < i.high - i.low);
  CHECK_THROWS_AS(bootstrap_balanced_accuracy(p, {.resamples = 0}), InvalidArgument);
}

TEST_CASE("weight tuning finds the one informative block") {
  // 37 values in [-5, 200]: 24 single-value noise blocks, one single-value signal block, and 12 values that
  // never vary. Scaled by their spreads the 25 single values weigh alike under equal weights, so the noise
  // drowns the signal until the tuner moves the weight onto it.
  DescriptorLayout l{"tuned", "v1", 37, {}};
  for (std::size_t b = 0; b < 25; ++b)
    l.blocks.push_back({b == 3 ? "signal" : std::string("noise").append(std::to_string(b)), b, 1, 1.0f, 1.0f});
  l.blocks.push_back({"constant", 25, 12, 1.0f, 1.0f});
  test::SplitMix g{99};
  Memory<> m(l);
  for (int i = 0; i < 150; ++i) {
    const bool trav = (i / 3) % 2 == 0;  // objects of three views, alternating labels
    std::vector<float> d(37, 100.0f);
    for (std::size_t b = 0; b < 25; ++b) d[b] = -5 + 205 * g.uniformf();
    d[3] = (trav ? 40.0f : 60.0f) + 15 * g.uniformf();
    m.add(d, trav ? Label::Traversable : Label::NotTraversable, i);
  }
  const auto group = [](RecordId id) { return (id - 1) / 3; };
  const double equal = leave_one_out(m, 5, group).balanced_accuracy;
  const WeightTuning t = tune_weights(m, {.k = 5}, group);
  CHECK(t.candidates > 25);
  CHECK(t.balanced_accuracy >= 0.95);
  CHECK(t.evaluation.balanced_accuracy >= 0.95);
  REQUIRE(t.weights.size() == 26);
  double noise = 0;
  for (std::size_t b = 0; b < 25; ++b) {
    if (b == 3) continue;
    CHECK(t.weights[3] >= t.weights[b]);
    noise += t.weights[b] / 24;
  }
  CHECK(t.weights[3] > 3 * noise);  // the search stops once the score is perfect: some noise weight may remain
  CHECK(equal < 0.8);
  const WeightTuning t2 = tune_weights(m, {.k = 5}, group);  // deterministic
  CHECK(t2.weights == t.weights);
  CHECK_THROWS_AS(tune_weights(m, {.k = 0}), InvalidArgument);
  CHECK_THROWS_AS(tune_weights(m, {.max_records = 10}), InvalidArgument);
}
