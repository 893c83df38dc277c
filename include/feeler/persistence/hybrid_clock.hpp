// The hybrid logical clock that orders a memory's events across robots (paper II.D, shared experience;
// docs/journal.md "Clock"): the one clock every writer of a journal ticks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "feeler/core/check.hpp"
#include "feeler/memory/event_time.hpp"

namespace feeler {

/// Readings are the caller's time (ns) unless the clock already passed it, then the same wall time with the
/// next counter (four billion events in one nanosecond borrow the next nanosecond). It never runs behind a
/// reading it was shown (observe), so a correction made after seeing a peer's label is later than that label.
/// Readings stay within kEventTimeLimitNs: a timestamp beyond is clamped to it, a reading beyond is refused.
class HybridClock {
 public:
  explicit HybridClock(std::string origin = "local") : origin_(std::move(origin)) {}

  /// The reading for an event at the caller's `timestamp_s` (seconds; NaN counts as the clock's own time).
  EventTime tick(double timestamp_s) {
    const std::int64_t now = wall_ns_of(timestamp_s);
    if (now > wall_ns_) {
      wall_ns_ = now;
      counter_ = 0;
    } else if (counter_ < std::numeric_limits<std::uint32_t>::max()) {
      ++counter_;
    } else {
      FEELER_CHECK(wall_ns_ < kEventTimeLimitNs, "HybridClock::tick",
                   "the clock is at the end of its range (" + std::to_string(kEventTimeLimitNs) + " ns)");
      ++wall_ns_;
      counter_ = 0;
    }
    return {wall_ns_, counter_, origin_};
  }

  /// Makes every later reading later than `t` (whoever made it). Throws InvalidArgument for a reading outside
  /// the range every reading keeps: a reader refuses such events before they get here.
  void observe(const EventTime& t) {
    FEELER_CHECK(in_event_time_range(t), "HybridClock::observe",
                 "a clock reading of " + std::to_string(t.wall_ns) + " ns is beyond the format's range");
    if (t.wall_ns > wall_ns_ || (t.wall_ns == wall_ns_ && t.counter > counter_)) {
      wall_ns_ = t.wall_ns;
      counter_ = t.counter;
    }
  }

  /// The last reading made or observed (its origin this clock's).
  EventTime now() const { return {wall_ns_, counter_, origin_}; }
  const std::string& origin() const { return origin_; }

  /// A timestamp in seconds as the clock's nanoseconds, clamped to the range (infinities included).
  static std::int64_t wall_ns_of(double timestamp_s) {
    if (std::isnan(timestamp_s)) return std::numeric_limits<std::int64_t>::min();
    const double ns = std::round(timestamp_s * 1e9);
    constexpr auto limit = static_cast<double>(kEventTimeLimitNs);
    return static_cast<std::int64_t>(std::clamp(ns, -limit, limit));
  }

 private:
  std::string origin_;
  std::int64_t wall_ns_ = 0;
  std::uint32_t counter_ = 0;
};

}  // namespace feeler
