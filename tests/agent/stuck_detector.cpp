// The stuck detector sees only commanded motion and a noisy progress measurement.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include "feeler/agent/stuck_detector.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/random.hpp"

using namespace feeler;

TEST_CASE("stuck: judged only once the window holds window_m of commands, then by the measured share") {
  StuckDetector d;  // 0.15 m window, 30%
  CHECK_FALSE(d.update({0.05, 0}).judged);
  CHECK_FALSE(d.update({0.05, 0}).stuck);  // 0.10 m commanded: not judged yet
  const auto& s = d.update({0.05, 0});
  CHECK(s.judged);
  CHECK(s.stuck);
  CHECK(s.commanded_m == doctest::Approx(0.15));

  d.reset();
  for (int i = 0; i < 3; ++i) d.update({0.05, 0.05 * 0.31});  // slow, but above 30%: pushing through a bush
  CHECK(d.state().judged);
  CHECK_FALSE(d.state().stuck);
  d.reset();
  for (int i = 0; i < 3; ++i) d.update({0.05, 0.05 * 0.29});
  CHECK(d.state().stuck);
}

TEST_CASE("stuck: the window slides: old progress leaves it, and one long command fills it alone") {
  StuckDetector d;
  for (int i = 0; i < 5; ++i) CHECK_FALSE(d.update({0.05, 0.05}).stuck);
  CHECK(d.update({0.05, 0}).measured_m == doctest::Approx(0.10));  // the window keeps the last three steps
  CHECK(d.update({0.05, 0}).measured_m == doctest::Approx(0.05));
  CHECK(d.update({0.05, 0}).stuck);
  CHECK(d.state().measured_m == doctest::Approx(0.0));

  d.reset();
  const auto& s = d.update({0.2, 0.01});
  CHECK(s.judged);
  CHECK(s.stuck);
  CHECK(s.commanded_m == doctest::Approx(0.2));
}

TEST_CASE("stuck: wheel odometry (which counts commands while slipping) would never see it") {
  StuckDetector d;
  for (int i = 0; i < 50; ++i) CHECK_FALSE(d.update({0.05, 0.05}).stuck);
}

namespace {
// P(N(mean, sigma^2) < x)
double normal_cdf(double x, double mean, double sigma) {
  return 0.5 * std::erfc(-(x - mean) / (sigma * std::sqrt(2.0)));
}
}  // namespace

TEST_CASE("stuck: with 1 cm of noise per 5 cm step, detection at the first judged step matches the normal model") {
  // Three stuck steps measure N(0, 3 sigma^2); the line is 0.3 x 0.15 = 4.5 cm.
  const double sigma = 0.01;
  const double expected = normal_cdf(0.045, 0.0, sigma * std::sqrt(3.0));  // 0.9953
  const int trials = 4000;
  int detected_at_third = 0, detected_by_eighth = 0, false_alarms = 0;
  for (int t = 0; t < trials; ++t) {
    SplitMix64 rng(static_cast<std::uint64_t>(t) + 1);
    StuckDetector stuck, free_driving;
    bool seen = false;
    for (int step = 1; step <= 8; ++step) {
      const bool now = stuck.update({0.05, sigma * rng.normal()}).stuck;
      if (step == 3 && now) ++detected_at_third;
      seen = seen || now;
      false_alarms += free_driving.update({0.05, 0.05 + sigma * rng.normal()}).stuck;
    }
    detected_by_eighth += seen;
  }
  const double rate = double(detected_at_third) / trials;
  const double binomial_sigma = std::sqrt(expected * (1 - expected) / trials);
  CHECK(std::abs(rate - expected) < 4 * binomial_sigma);
  CHECK(detected_by_eighth == trials);  // the window slides on: a miss is caught a step or two later
  CHECK(false_alarms == 0);             // free driving sits 6 sigma above the line
}

TEST_CASE("stuck: settings and motions are checked") {
  CHECK_THROWS_AS(StuckDetector({.window_m = 0}), InvalidArgument);
  CHECK_THROWS_AS(StuckDetector({.window_m = INFINITY}), InvalidArgument);
  CHECK_THROWS_AS(StuckDetector({.min_progress_ratio = 0}), InvalidArgument);
  CHECK_THROWS_AS(StuckDetector({.min_progress_ratio = 1.5}), InvalidArgument);
  StuckDetector d;
  CHECK_THROWS_AS(d.update({-0.05, 0}), InvalidArgument);
  CHECK_THROWS_AS(d.update({0.05, NAN}), InvalidArgument);
}
