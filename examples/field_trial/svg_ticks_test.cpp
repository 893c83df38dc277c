// The figures' tick rule against hand-computed ticks: the smallest step of {1, 2, 2.5, 5} x 10^k whose
// multiples cover the range in at most max_intervals intervals.
#include <doctest/doctest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "svg.hpp"

using field_trial::nice_ticks;
using field_trial::Ticks;

namespace {
std::vector<std::string> labels(const Ticks& t) {
  std::vector<std::string> out;
  for (double v : t.values()) out.push_back(t.label(v));
  return out;
}
}  // namespace

TEST_CASE("nice ticks: unit interval in at most 6 intervals is 0.2 apart") {
  // 0.1 would need 10 intervals, 0.2 needs 5.
  const Ticks t = nice_ticks(0, 1, 6);
  CHECK(t.step == doctest::Approx(0.2));
  CHECK(labels(t) == std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"});
}

TEST_CASE("nice ticks: the old figure's 0..23.5 becomes 0, 5, ..., 25") {
  // 1, 2 and 2.5 need 24, 12 and 10 intervals; 5 needs ceil(23.5 / 5) = 5.
  const Ticks t = nice_ticks(0, 23.5, 6);
  CHECK(t.step == doctest::Approx(5));
  CHECK(labels(t) == std::vector<std::string>{"0", "5", "10", "15", "20", "25"});
}

TEST_CASE("nice ticks: a range across zero prints 0, never -0") {
  // -0.213..0.00234: 0.02 needs [-11, 1] = 12 intervals, 0.025 needs [-9, 1] = 10, 0.05 needs [-5, 1] = 6.
  const Ticks t = nice_ticks(-0.213, 0.00234, 6);
  CHECK(t.step == doctest::Approx(0.05));
  CHECK(labels(t) == std::vector<std::string>{"-0.25", "-0.20", "-0.15", "-0.10", "-0.05", "0.00", "0.05"});
}

TEST_CASE("nice ticks: 2.5 x 10^k steps print one more digit") {
  // 0..0.9 in at most 4 intervals: 0.2 needs 5, 0.25 needs ceil(3.6) = 4.
  const Ticks t = nice_ticks(0, 0.9, 4);
  CHECK(t.step == doctest::Approx(0.25));
  CHECK(labels(t) == std::vector<std::string>{"0.00", "0.25", "0.50", "0.75", "1.00"});
  const Ticks big = nice_ticks(0, 90, 4);  // 25 apart: no decimals
  CHECK(labels(big) == std::vector<std::string>{"0", "25", "50", "75", "100"});
}

TEST_CASE("nice ticks: a range that is a whole number of steps is not widened by rounding") {
  // 0.3 / 0.1 is 2.9999999999999996 in doubles: still 3 intervals, the last tick 0.3.
  const Ticks t = nice_ticks(0, 0.3, 3);
  CHECK(t.step == doctest::Approx(0.1));
  CHECK(labels(t) == std::vector<std::string>{"0.0", "0.1", "0.2", "0.3"});
  CHECK(labels(nice_ticks(0, 1000, 5)) == std::vector<std::string>{"0", "200", "400", "600", "800", "1000"});
}

TEST_CASE("nice ticks: an empty range is widened by a unit of its magnitude") {
  const Ticks t = nice_ticks(5, 5, 6);  // [4, 6]: 0.25 needs 8 intervals, 0.5 needs 4
  CHECK(labels(t) == std::vector<std::string>{"4.0", "4.5", "5.0", "5.5", "6.0"});
  CHECK(labels(nice_ticks(0, 0, 2)) == std::vector<std::string>{"-1", "0", "1"});
}

TEST_CASE("nice ticks: bad ranges are refused") {
  CHECK_THROWS_AS(nice_ticks(1, 0), std::invalid_argument);
  CHECK_THROWS_AS(nice_ticks(0, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  CHECK_THROWS_AS(nice_ticks(0, std::numeric_limits<double>::infinity()), std::invalid_argument);
  CHECK_THROWS_AS(nice_ticks(0, 1, 0), std::invalid_argument);
}
