// The default reliability model on synthetic streams whose error rates are known: its estimates against the
// Beta posterior computed from the counts, acting where memory is right and not where it is not, a place
// where memory is right 99% of the time against one where it is right 50% (declared and undetected switches,
// with the bound docs/decisions.md states), borrowing from other contexts, stuck events, replay, bad settings.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "feeler/reliability/measured_reliability.hpp"
#include "synthetic.hpp"

using feeler::ContextKey;
using feeler::Label;
using feeler::MeasuredReliability;
using feeler::MemoryCheck;

namespace {
const ContextKey kA{"robot", "A"}, kB{"robot", "B"};

/// The fewest right probes after which Beta(1 + n, 1)'s (1 - credibility)-quantile, (1 - credibility)^(1 / (n + 1)),
/// reaches the target: how long a context with no prior must be probed before memory may act.
int probes_to_earn(double target, double credibility) {
  return static_cast<int>(std::ceil(std::log(1 - credibility) / std::log(target) - 1 - 1e-12));
}
}  // namespace

TEST_CASE("a context with no prior: the estimate is the Beta posterior's lower bound of the counts") {
  const MeasuredReliability::Settings s;
  synthetic::World<MeasuredReliability> w(MeasuredReliability(s), 7);
  int n = 0, right = 0;
  for (int i = 0; i < 200; ++i) {
    const auto d = w.meet(kA, 0.8, Label::NotTraversable);
    if (d.check != MemoryCheck::Novel && d.check != MemoryCheck::Empty) {
      const double expected = feeler::beta_quantile(1 - s.credibility, 1 + right, 1 + n - right);
      REQUIRE(d.verdict.estimate == doctest::Approx(expected).epsilon(1e-9));
      CHECK(d.verdict.evidence == static_cast<std::size_t>(n));
    }
    if (!d.act()) {
      ++n;
      right += w.journal.back().outcome == Label::NotTraversable;
    }
  }
  CHECK(n == 200);  // right 80% of the time: never reaches 0.9, so every encounter is probed
}

TEST_CASE("memory right every time: it acts after exactly the probes the bound needs") {
  for (double cred : {0.75, 0.9})
    for (double target : {0.8, 0.9, 0.95}) {
      MeasuredReliability::Settings s;
      s.credibility = cred;
      s.target_not_traversable = target;
      s.exploration_share = 0;  // (else a draw may probe once memory may act)
      synthetic::World<MeasuredReliability> w(MeasuredReliability(s), 3);
      int probes = 0;
      while (!w.meet(kA, 1.0, Label::NotTraversable).act()) ++probes;
      CAPTURE(cred);
      CAPTURE(target);
      CHECK(probes == probes_to_earn(target, cred));  // the first, novel here, is probed and counts as evidence
    }
}

TEST_CASE("streams with known error rates: acts where memory beats the target, not where it does not") {
  struct Case {
    double p_right;
    Label label;
    bool acts;
  };
  // targets 0.9 (not traversable) and 0.97 (traversable), as the defaults
  for (const Case c : {Case{0.99, Label::NotTraversable, true}, Case{0.8, Label::NotTraversable, false},
                       Case{0.995, Label::Traversable, true}, Case{0.93, Label::Traversable, false}}) {
    MeasuredReliability::Settings s;
    s.target_not_traversable = 0.9;
    s.target_traversable = 0.97;
    std::size_t acted = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      synthetic::World<MeasuredReliability> w(MeasuredReliability(s), seed);
      for (int i = 0; i < 400; ++i) {
        const auto d = w.meet(kA, c.p_right, c.label);
        if (i >= 300 && d.act()) ++acted;
      }
    }
    CAPTURE(c.p_right);
    if (c.acts)
      CHECK(acted >= 20 * 100 * 8 / 10);  // the last 100 encounters of each stream: >= 80% from memory
    else
      CHECK(acted <= 20 * 100 / 10);  // <= 10% (a lucky run now and then), well under the 25% credibility allows
  }
}

namespace {
struct Switch {
  int acted_in_a_late = 0;    // memory decisions among A's last 100 encounters
  int probes_in_b = 0;        // probes in B up to its last memory decision (0: never acted in B)
  int wrong_probes_in_b = 0;  // of those, where memory was wrong
  int decisions_in_b = 0;     // memory decisions in B
  int wrong_in_b = 0;         // of those, wrong
};

/// `in_a` encounters in A (right 99%), then 400 in B (right 50%), the same recall everywhere; `declare`: the robot
/// is told it entered B (else its context stays A's).
Switch a_then_b(std::uint64_t seed, bool declare, const MeasuredReliability::Settings& s = {}, int in_a = 400) {
  synthetic::World<MeasuredReliability> w(MeasuredReliability(s), seed);
  Switch out;
  for (int i = 0; i < in_a; ++i)
    out.acted_in_a_late += w.meet(kA, 0.99, Label::NotTraversable).act() && i >= in_a - 100;
  int probes = 0, wrong_probes = 0;
  for (int i = 0; i < 400; ++i) {
    const auto d = w.meet(declare ? kB : kA, 0.5, Label::NotTraversable);
    if (d.act()) {
      ++out.decisions_in_b;
      out.wrong_in_b += w.last_truth != Label::NotTraversable;
      out.probes_in_b = probes;
      out.wrong_probes_in_b = wrong_probes;
    } else {
      ++probes;
      wrong_probes += w.last_truth != Label::NotTraversable;
    }
  }
  return out;
}
}  // namespace

TEST_CASE("right 99% in A, 50% in B with the same recalls: acts in A, stops in B within the bound") {
  // The bound (docs/decisions.md "Reliability"): memory stops acting in B by the third probe in B that finds it
  // wrong, and within 15 probes in B, whether the robot was told it moved (enter_context) or not.
  // Measured over these 200 seeds (docs/decisions.md): undetected, memory decided 15 times in B (median; 102 at
  // most) before the switch was caught; told, it did not decide in B at all in 90% of the seeds.
  std::vector<int> late;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    for (const bool told : {false, true}) {
      const Switch r = a_then_b(seed, told);
      CAPTURE(seed);
      CAPTURE(told);
      CHECK(r.wrong_probes_in_b <= 2);
      CHECK(r.probes_in_b <= 15);
      if (told) late.push_back(r.acted_in_a_late);
    }
  }
  double mean_late = 0;
  for (int n : late) mean_late += n / 200.0;
  CHECK(mean_late >= 85);  // of A's last 100 encounters; the exploration share probes about 10
  CHECK(*std::min_element(late.begin(), late.end()) >= 50);
  // after a long stay in A the same holds; without the change detector the evidence of A would keep memory
  // acting in B long after
  MeasuredReliability::Settings blind;
  blind.alarm_threshold = INFINITY;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Switch r = a_then_b(seed, false, {}, 5000);
    CHECK(r.wrong_probes_in_b <= 2);
    CHECK(r.probes_in_b <= 15);
    CHECK(a_then_b(seed, false, blind, 5000).wrong_probes_in_b > 10);
  }
}

namespace {
feeler::Evidence evidence(const ContextKey& c, Label predicted, Label outcome, feeler::RecordId id,
                          float confidence = 0.95f, bool would_act = false,
                          feeler::EvidenceSource source = feeler::EvidenceSource::Probe) {
  feeler::Evidence e;
  e.record = id;
  e.context = c;
  e.predicted = predicted;
  e.confidence = confidence;
  e.novelty = 0.5f;
  e.would_act_from_memory = would_act;
  e.outcome = outcome;
  e.source = source;
  return e;
}

/// `right` of `n` probes in context `c` where memory predicted not traversable at confidence 0.95.
void feed(MeasuredReliability& m, const ContextKey& c, int n, int right, feeler::RecordId& id) {
  for (int i = 0; i < n; ++i)
    m.observe(evidence(c, Label::NotTraversable, i < right ? Label::NotTraversable : Label::Traversable, id++));
}

feeler::Recall recall_near(feeler::RecordId id, Label l = Label::NotTraversable, float confidence = 0.95f) {
  feeler::Recall r;
  r.label = l;
  r.confidence = confidence;
  r.novelty = 0.5f;
  r.spread = 1;
  r.neighbors.push_back({id, l, confidence, 0.5f});
  return r;
}

/// The empirical-Bayes prior of docs/decisions.md, written out for two other contexts: pooled mean, and a
/// strength from the spread of their rates beyond what chance gives, at most prior_strength.
double expected_lower_bound(double r1, double n1, double r2, double n2, double own_right, double own_n,
                            const MeasuredReliability::Settings& s) {
  const double m = (r1 + r2 + 1) / (n1 + n2 + 2);
  const double s2 = (n1 * std::pow(r1 / n1 - m, 2) + n2 * std::pow(r2 / n2 - m, 2)) / (n1 + n2);
  const double between = s2 - m * (1 - m) * 2 / (n1 + n2);
  const double kappa =
      between > 0 ? std::min(s.prior_strength, std::max(0.0, m * (1 - m) / between - 1)) : s.prior_strength;
  return feeler::beta_quantile(1 - s.credibility, 1 + kappa * m + own_right, 1 + kappa * (1 - m) + own_n - own_right);
}
}  // namespace

TEST_CASE("a new context borrows from the others as far as they agree") {
  const MeasuredReliability::Settings s;
  const ContextKey kX{"robot", "X"}, kY{"robot", "Y"}, kW{"robot", "W"};
  for (const int right_in_y : {98, 50}) {
    MeasuredReliability m(s);
    feeler::RecordId id = 1;
    feed(m, kX, 100, 98, id);
    feed(m, kY, 100, right_in_y, id);
    feed(m, kW, 3, 3, id);
    const feeler::ReliabilityVerdict v = m.judge(kW, recall_near(id - 1));
    CAPTURE(right_in_y);
    CHECK(v.estimate == doctest::Approx(expected_lower_bound(98, 100, right_in_y, 100, 3, 3, s)).epsilon(1e-9));
    CHECK(v.evidence == 3);
    CHECK_FALSE(v.novel);
  }
  // agreeing contexts lend prior_strength observations; a context alone lends half as much
  MeasuredReliability two(s), one(s);
  feeler::RecordId id = 1;
  feed(two, kX, 100, 98, id);
  feed(two, kY, 100, 98, id);
  feed(one, kX, 200, 196, id);
  feed(two, kW, 1, 1, id);
  feed(one, kW, 1, 1, id);
  const double m = (196.0 + 1) / 202;
  CHECK(two.judge(kW, recall_near(id - 1)).estimate ==
        doctest::Approx(
            feeler::beta_quantile(1 - s.credibility, 1 + s.prior_strength * m + 1, 1 + s.prior_strength * (1 - m)))
            .epsilon(1e-9));
  CHECK(one.judge(kW, recall_near(id - 1)).estimate ==
        doctest::Approx(feeler::beta_quantile(1 - s.credibility, 1 + s.prior_strength / 2 * m + 1,
                                              1 + s.prior_strength / 2 * (1 - m)))
            .epsilon(1e-9));
}

TEST_CASE("a stuck event is evidence against the traversable decision that led to it") {
  const MeasuredReliability::Settings s;
  SUBCASE("after a probe that said traversable: that probe's evidence is corrected, not doubled") {
    for (const Label predicted : {Label::Traversable, Label::NotTraversable}) {
      MeasuredReliability corrected(s), direct(s);
      corrected.observe(evidence(kA, predicted, Label::Traversable, 1));
      corrected.observe(
          evidence(kA, Label::Traversable, Label::NotTraversable, 1, 0.95f, false, feeler::EvidenceSource::Stuck));
      direct.observe(evidence(kA, predicted, Label::NotTraversable, 1));
      for (const Label l : {Label::Traversable, Label::NotTraversable}) {
        CHECK(corrected.judge(kA, recall_near(1, l)).estimate == direct.judge(kA, recall_near(1, l)).estimate);
        CHECK(corrected.judge(kA, recall_near(1, l)).evidence == (l == predicted ? 1u : 0u));
      }
    }
  }
  SUBCASE("after acting from memory: memory is stopped from acting traversable") {
    synthetic::World<MeasuredReliability> w(MeasuredReliability(s), 11);
    int acted = 0;
    for (int i = 0; i < 300; ++i) acted += w.meet(kA, 1.0, Label::Traversable).act();
    REQUIRE(acted > 100);
    for (int i = 0; i < 2; ++i)  // the robot gets stuck twice where memory said traversable
      w.observe(evidence(kA, Label::Traversable, Label::NotTraversable, w.next_id++, 0.95f, true,
                         feeler::EvidenceSource::Stuck));
    CHECK(w.model.epochs(kA) == 2);  // a change detected
    acted = 0;
    for (int i = 0; i < 50; ++i) acted += w.meet(kA, 1.0, Label::Traversable).act();
    CHECK(acted == 0);
  }
}

TEST_CASE("the model is a function of its evidence: replaying the journal gives the same verdicts") {
  synthetic::World<MeasuredReliability> w(MeasuredReliability(), 5);
  for (int i = 0; i < 300; ++i) w.meet(kA, 0.99, Label::NotTraversable);
  for (int i = 0; i < 300; ++i) w.meet(kA, 0.6, Label::NotTraversable);  // a change, undeclared
  for (int i = 0; i < 200; ++i) w.meet(kB, 0.97, i % 3 ? Label::Traversable : Label::NotTraversable, 0.85f);
  MeasuredReliability replayed;
  for (const feeler::Evidence& e : w.journal) replayed.observe(e);
  CHECK(replayed.epochs(kA) == w.model.epochs(kA));
  CHECK(w.model.epochs(kA) >= 2);
  for (const ContextKey& c : {kA, kB, ContextKey{"robot", "C"}})
    for (const Label l : {Label::Traversable, Label::NotTraversable})
      for (const float conf : {0.5f, 0.85f, 0.95f})
        for (const feeler::RecordId near : {feeler::RecordId(3), w.next_id - 1}) {
          const feeler::ReliabilityVerdict a = w.model.judge(c, recall_near(near, l, conf));
          const feeler::ReliabilityVerdict b = replayed.judge(c, recall_near(near, l, conf));
          CHECK(a.estimate == b.estimate);
          CHECK(a.novel == b.novel);
          CHECK(a.reliable == b.reliable);
          CHECK(a.exploration_share == b.exploration_share);
          CHECK(a.reason == b.reason);
        }
}

TEST_CASE("exploration probes the share of would-be memory decisions it says") {
  synthetic::World<MeasuredReliability> w(MeasuredReliability(), 9);
  int would = 0, explored = 0;
  for (int i = 0; i < 4000; ++i) {
    const auto d = w.meet(kA, 1.0, Label::NotTraversable);
    would += d.would_act();
    explored += d.check == MemoryCheck::Explored;
  }
  REQUIRE(would > 3500);
  CHECK(static_cast<double>(explored) / would == doctest::Approx(0.1).epsilon(0.15));
}

TEST_CASE("bad settings are refused, naming the field") {
  const auto refused = [](auto change, const char* field) {
    MeasuredReliability::Settings s;
    change(s);
    try {
      MeasuredReliability m(s);
    } catch (const feeler::InvalidArgument& e) {
      CHECK(std::string(e.what()).find(field) != std::string::npos);
      return;
    }
    FAIL("accepted a bad " << field);
  };
  using S = MeasuredReliability::Settings;
  refused([](S& s) { s.confidence_edges = {0.9f, 0.8f}; }, "confidence_edges");
  refused([](S& s) { s.confidence_edges = {0.0f}; }, "confidence_edges");
  refused([](S& s) { s.confidence_edges = {1.0f}; }, "confidence_edges");
  refused([](S& s) { s.confidence_edges = {NAN}; }, "confidence_edges");
  refused([](S& s) { s.target_traversable = 1; }, "target_traversable");
  refused([](S& s) { s.target_not_traversable = NAN; }, "target_not_traversable");
  refused([](S& s) { s.credibility = 0.4; }, "credibility");
  refused([](S& s) { s.credibility = 1; }, "credibility");
  refused([](S& s) { s.prior_strength = -1; }, "prior_strength");
  refused([](S& s) { s.prior_strength = INFINITY; }, "prior_strength");
  refused([](S& s) { s.max_context_novelty = 0; }, "max_context_novelty");
  refused([](S& s) { s.max_context_novelty = NAN; }, "max_context_novelty");
  refused([](S& s) { s.exploration_share = 1.5; }, "exploration_share");
  refused([](S& s) { s.exploration_share = NAN; }, "exploration_share");
  refused([](S& s) { s.alarm_error = 0; }, "alarm_error");
  refused([](S& s) { s.alarm_threshold = 0; }, "alarm_threshold");
  refused([](S& s) { s.alarm_threshold = NAN; }, "alarm_threshold");
  MeasuredReliability::Settings edges_none;
  edges_none.confidence_edges.clear();  // one band: allowed
  CHECK_NOTHROW(MeasuredReliability{edges_none});
  MeasuredReliability::Settings never;
  never.max_context_novelty = INFINITY;
  never.alarm_threshold = INFINITY;
  CHECK_NOTHROW(MeasuredReliability{never});
}

TEST_CASE("evidence no probe could give is refused; a recall without a vote is never trusted") {
  MeasuredReliability m;
  const auto bad = [&](auto change) {
    feeler::Evidence e = evidence(kA, Label::NotTraversable, Label::NotTraversable, 1);
    change(e);
    CHECK_THROWS_AS(m.observe(e), feeler::InvalidArgument);
  };
  bad([](feeler::Evidence& e) { e.outcome = Label::Unknown; });
  bad([](feeler::Evidence& e) { e.predicted = static_cast<Label>(7); });
  bad([](feeler::Evidence& e) { e.confidence = NAN; });
  bad([](feeler::Evidence& e) { e.confidence = 1.5f; });
  bad([](feeler::Evidence& e) { e.novelty = NAN; });
  bad([](feeler::Evidence& e) { e.novelty = -1; });
  bad([](feeler::Evidence& e) { e.source = static_cast<feeler::EvidenceSource>(9); });
  CHECK(m.evidence(kA) == 0);
  CHECK(m.epochs(kA) == 0);
  feeler::RecordId id = 1;
  feed(m, kA, 200, 200, id);
  CHECK(m.judge(kA, recall_near(id - 1)).reliable);
  feeler::Recall nan_confidence = recall_near(id - 1);
  nan_confidence.confidence = NAN;  // lands in the lowest band, which has no evidence
  CHECK_FALSE(m.judge(kA, nan_confidence).reliable);
  CHECK_FALSE(m.judge(kA, recall_near(id - 1, static_cast<Label>(7))).reliable);
  CHECK_FALSE(m.judge(kA, recall_near(id - 1, Label::Unknown)).reliable);
}
