// The order of the checks before acting from memory (novelty here, reliability, exploration; the first that
// fails decides), the exploration draw, the evidence a probe records, and the paper's fixed-threshold rule.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "feeler/reliability/acting_rule.hpp"
#include "feeler/reliability/fixed_threshold.hpp"

using feeler::Label;
using feeler::MemoryCheck;

namespace {
/// A model that answers what the test tells it, and counts its calls.
struct Scripted {
  feeler::ReliabilityVerdict answer;
  mutable int asked = 0;
  std::vector<feeler::Evidence> seen;
  feeler::ReliabilityVerdict judge(const feeler::ContextKey&, const feeler::Recall&) const {
    ++asked;
    return answer;
  }
  void observe(const feeler::Evidence& e) { seen.push_back(e); }
};
static_assert(feeler::ReliabilityModel<Scripted>);
static_assert(feeler::ReliabilityModel<feeler::FixedThreshold>);

feeler::Recall known(Label l = Label::Traversable, float confidence = 0.9f, float novelty = 1.0f) {
  feeler::Recall r;
  r.label = l;
  r.confidence = confidence;
  r.novelty = novelty;
  return r;
}
}  // namespace

TEST_CASE("the first check that fails decides") {
  const feeler::ContextKey c{"robot", "orchard"};
  Scripted m;
  m.answer.exploration_share = 0.3;
  SUBCASE("an empty memory is not asked about") {
    const auto d = feeler::ask_reliability(m, c, feeler::Recall{}, 0.9);
    CHECK(d.check == MemoryCheck::Empty);
    CHECK(m.asked == 0);
    CHECK_FALSE(d.would_act());
  }
  SUBCASE("novel here wins over everything after it") {
    m.answer.novel = true;
    m.answer.reliable = true;
    CHECK(feeler::ask_reliability(m, c, known(), 0.9).check == MemoryCheck::Novel);
  }
  SUBCASE("unreliable before the draw") {
    CHECK(feeler::ask_reliability(m, c, known(), 0.0).check == MemoryCheck::Unreliable);
  }
  SUBCASE("reliable: the draw below the share probes anyway, else memory acts") {
    m.answer.reliable = true;
    const auto explored = feeler::ask_reliability(m, c, known(), 0.29);
    CHECK(explored.check == MemoryCheck::Explored);
    CHECK(explored.would_act());
    CHECK_FALSE(explored.act());
    CHECK(explored.source() == feeler::EvidenceSource::Exploration);
    const auto trusted = feeler::ask_reliability(m, c, known(), 0.3);
    CHECK(trusted.act());
    CHECK(trusted.context == c);
    CHECK(trusted.reason.find("trusted") == 0);
  }
}

TEST_CASE("the evidence of a probe is what memory predicted against the outcome") {
  Scripted m;
  m.answer.reliable = true;
  m.answer.exploration_share = 1;
  const feeler::ContextKey c{"r", "yard"};
  const feeler::Recall r = known(Label::Traversable, 0.83f, 1.7f);
  const auto d = feeler::ask_reliability(m, c, r, 0.5);
  const feeler::Evidence e = feeler::evidence_of(d, r, Label::NotTraversable, feeler::RecordId(42));
  CHECK(e.record == feeler::RecordId(42));
  CHECK(e.context == c);
  CHECK(e.predicted == Label::Traversable);
  CHECK(e.confidence == 0.83f);
  CHECK(e.novelty == 1.7f);
  CHECK(e.would_act_from_memory);
  CHECK(e.outcome == Label::NotTraversable);
  CHECK(e.source == feeler::EvidenceSource::Exploration);
  m.answer.reliable = false;
  const auto probed = feeler::ask_reliability(m, c, r, 0.5);
  CHECK_FALSE(feeler::evidence_of(probed, r, Label::Traversable, std::nullopt).would_act_from_memory);
  CHECK(probed.source() == feeler::EvidenceSource::Probe);
}

TEST_CASE("the exploration draw: the same encounter draws the same number; draws are uniform") {
  const std::vector<float> a{0.1f, 0.2f, 0.3f}, b{0.1f, 0.2f, 0.30001f};
  CHECK(feeler::exploration_draw(1, 5.0, a) == feeler::exploration_draw(1, 5.0, a));
  CHECK(feeler::exploration_draw(1, 0.0, a) == feeler::exploration_draw(1, -0.0, a));
  CHECK(feeler::exploration_draw(1, 5.0, a) != feeler::exploration_draw(2, 5.0, a));
  CHECK(feeler::exploration_draw(1, 5.0, a) != feeler::exploration_draw(1, 6.0, a));
  CHECK(feeler::exploration_draw(1, 5.0, a) != feeler::exploration_draw(1, 5.0, b));
  int below[10] = {};
  for (int i = 0; i < 20000; ++i) {
    const double u = feeler::exploration_draw(7, i, a);
    REQUIRE(u >= 0);
    REQUIRE(u < 1);
    ++below[static_cast<int>(u * 10)];
  }
  for (int n : below) CHECK(std::abs(n - 2000) < 200);  // each tenth of [0, 1) within 10% of its share
}

TEST_CASE("the fixed threshold acts exactly where the paper's rule did: confident and not novel") {
  const feeler::FixedThreshold fixed({.skip_confidence = 0.8f, .max_novelty = 3.0f});
  const feeler::ContextKey c;
  for (const Label l : {Label::Traversable, Label::NotTraversable, Label::Unknown})
    for (const float conf : {0.0f, 0.5f, 0.79999f, 0.8f, 0.95f, 1.0f})
      for (const float nov : {0.0f, 1.0f, 3.0f, 3.0001f, INFINITY, NAN}) {
        const bool legacy = l != Label::Unknown && !(l != Label::Unknown && !(nov <= 3.0f)) && conf >= 0.8f;
        for (double draw : {0.0, 0.5, 0.999}) {
          const auto d = feeler::ask_reliability(fixed, c, known(l, conf, nov), draw);
          CAPTURE(conf);
          CAPTURE(nov);
          CHECK(d.act() == legacy);
        }
      }
  CHECK_THROWS_AS(feeler::FixedThreshold({.skip_confidence = -0.1f}), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::FixedThreshold({.skip_confidence = NAN}), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::FixedThreshold({.max_novelty = 0.0f}), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::FixedThreshold({.max_novelty = NAN}), feeler::InvalidArgument);
  CHECK_NOTHROW(feeler::FixedThreshold({.skip_confidence = 2.0f, .max_novelty = INFINITY}));
}
