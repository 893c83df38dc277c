// feeler_evaluate --online's protocol: decisions are made before the segment's label is read (permuting the
// later labels leaves every earlier decision as it was), probes learn the true label, and only the place's own
// encounters are counted.
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "feeler/core/random.hpp"
#include "feeler/reliability/fixed_threshold.hpp"
#include "feeler/reliability/measured_reliability.hpp"
#include "online.hpp"

using feeler::Label;
using feeler_examples::OnlineData;
using feeler_examples::OnlineRobot;

namespace {
/// Two places of two clusters each (traversable near 0, not near 1), 4 values per descriptor.
OnlineData two_places(std::uint64_t seed) {
  OnlineData d;
  d.place_names = {"yard", "field"};
  feeler::SplitMix64 rng(seed);
  for (std::size_t p = 0; p < 2; ++p)
    for (int i = 0; i < 60; ++i) {
      const Label l = rng.chance(0.5) ? Label::Traversable : Label::NotTraversable;
      std::vector<float> v(4);
      for (float& x : v) x = (l == Label::Traversable ? 0.0f : 1.0f) + 0.1f * static_cast<float>(rng.normal());
      d.descriptors.push_back(v);
      d.labels.push_back(l);
      d.places.push_back(p);
    }
  return d;
}

using Robot = OnlineRobot<feeler::Memory<>, feeler::MeasuredReliability>;
Robot robot(std::uint64_t seed) {
  feeler::MeasuredReliability::Settings s;
  s.target_not_traversable = s.target_traversable = 0.8;  // so that memory acts within 60 encounters
  return Robot(feeler::Memory<>(feeler::DescriptorLayout::plain(4)), feeler::MeasuredReliability(s), seed);
}

std::vector<feeler_examples::OnlineStep> run(const std::vector<std::vector<float>>& descriptors,
                                             const std::vector<Label>& labels, std::uint64_t seed) {
  Robot r = robot(seed);
  r.enter_context("yard");
  std::vector<feeler_examples::OnlineStep> steps;
  for (std::size_t i = 0; i < descriptors.size(); ++i)
    steps.push_back(r.encounter(
        descriptors[i], [&] { return labels[i]; }, nullptr));
  return steps;
}
}  // namespace

TEST_CASE("no leak: each decision is made before its label is read, from earlier encounters only") {
  const OnlineData d = two_places(3);
  const std::vector<std::vector<float>> desc(d.descriptors.begin(), d.descriptors.begin() + 60);
  const std::vector<Label> labels(d.labels.begin(), d.labels.begin() + 60);
  const auto steps = run(desc, labels, 1000);
  REQUIRE(std::count_if(steps.begin(), steps.end(), [](const auto& s) { return s.acted != Label::Unknown; }) > 10);
  for (const std::size_t cut : {5u, 20u, 40u}) {
    std::vector<Label> permuted = labels;
    feeler::SplitMix64 rng(cut);
    for (std::size_t i = permuted.size(); i > cut + 1; --i)
      std::swap(permuted[i - 1], permuted[cut + rng.below(i - cut)]);
    for (std::size_t i = cut; i < permuted.size(); ++i)  // and flip some, so the later labels really differ
      if (rng.chance(0.3)) permuted[i] = permuted[i] == Label::Traversable ? Label::NotTraversable : Label::Traversable;
    REQUIRE(permuted != labels);
    const auto again = run(desc, permuted, 1000);
    for (std::size_t i = 0; i <= cut; ++i) {
      CAPTURE(i);
      CHECK(again[i].check == steps[i].check);
      CHECK(again[i].acted == steps[i].acted);
    }
  }
}

TEST_CASE("the protocol counts each place's own encounters, from empty and after the other places") {
  const OnlineData d = two_places(5);
  const std::vector<std::uint64_t> seeds{1000, 1001, 1002};
  for (const bool with_prior : {false, true}) {
    const auto r = feeler_examples::run_online(d, seeds, with_prior, true, robot);
    CHECK(r.total.encounters == 120 * seeds.size());
    for (const auto& [place, c] : r.per_place) {
      CHECK(c.encounters == 60 * seeds.size());
      CHECK(c.probed + c.from_memory == c.encounters);
      CHECK(c.wrong <= c.from_memory);
      CHECK(c.obstacle_as_traversable <= c.wrong);
      CHECK(c.explored <= c.probed);
    }
  }
  // the fixed rule: a memory of well separated clusters acts on most encounters, and is right
  const auto fixed = feeler_examples::run_online(d, seeds, true, true, [](std::uint64_t seed) {
    return OnlineRobot<feeler::Memory<>, feeler::FixedThreshold>(feeler::Memory<>(feeler::DescriptorLayout::plain(4)),
                                                                 feeler::FixedThreshold(), seed);
  });
  CHECK(fixed.total.from_memory > fixed.total.encounters / 2);
  CHECK(fixed.total.wrong == 0);
}

TEST_CASE("the seeded orders: a permutation of the place's segments, the same for the same seed") {
  const OnlineData d = two_places(7);
  const auto a = feeler_examples::place_order(d, 1, 1000), b = feeler_examples::place_order(d, 1, 1000);
  const auto c = feeler_examples::place_order(d, 1, 1001);
  CHECK(a == b);
  CHECK(a != c);
  std::vector<std::size_t> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) CHECK(sorted[i] == 60 + i);
}
