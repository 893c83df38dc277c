// A hybrid logical clock reading: when an event of a memory's history happened, ordered across robots (paper
// II.D, shared experience; docs/journal.md "Clock"). Pure data: the clock that makes readings is
// persistence/hybrid_clock.hpp.
#pragma once

#include <compare>
#include <cstdint>
#include <string>

namespace feeler {

/// Wall time, then a counter that orders events of equal (or earlier, when a clock runs back) wall time, then
/// the robot that made the event. The order is total.
struct EventTime {
  std::int64_t wall_ns = 0;
  std::uint32_t counter = 0;
  std::string origin{};

  friend bool operator==(const EventTime&, const EventTime&) = default;
  friend auto operator<=>(const EventTime& a, const EventTime& b) {
    if (auto c = a.wall_ns <=> b.wall_ns; c != 0) return c;
    if (auto c = a.counter <=> b.counter; c != 0) return c;
    return a.origin.compare(b.origin) <=> 0;
  }
};

/// Every reading keeps |wall_ns| <= this (9.2e18 ns, 291 years from 1970 either way), so a clock that is
/// handed the latest reading there is can still tick past it without leaving int64: readers refuse readings
/// beyond it, and the clock never makes one.
inline constexpr std::int64_t kEventTimeLimitNs = 9'200'000'000'000'000'000;

/// Whether `t` is inside the range every reading keeps.
constexpr bool in_event_time_range(const EventTime& t) {
  return t.wall_ns >= -kEventTimeLimitNs && t.wall_ns <= kEventTimeLimitNs;
}

}  // namespace feeler
