// What a probe showed about the memory's prediction, for a reliability model (paper II.D-G: the robot probes
// when memory is unsure; docs/journal.md "Evidence"). Pure data: a PersistentMemory journals it
// (persistence/persistent_memory.hpp), a reliability model reads it back.
#pragma once

#include <compare>
#include <limits>
#include <optional>
#include <string>

#include "feeler/core/label.hpp"
#include "feeler/memory/event_time.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// Names a context: the robot whose journal it is, plus a place key the user sets (a site, a field, a room;
/// empty for one context per robot).
struct ContextKey {
  std::string origin{};
  std::string place{};

  friend bool operator==(const ContextKey&, const ContextKey&) = default;
  friend auto operator<=>(const ContextKey& a, const ContextKey& b) {
    if (auto c = a.origin.compare(b.origin) <=> 0; c != 0) return c;
    return a.place.compare(b.place) <=> 0;
  }
};

/// Why the probe was made.
enum class EvidenceSource : unsigned char {
  Probe = 0,        ///< memory was unsure or the object novel (paper Fig. 3)
  Exploration = 1,  ///< memory would have acted, and a seeded share of such decisions is probed anyway
  Stuck = 2,        ///< the robot got stuck on what memory (or a probe) called traversable
};

constexpr bool is_valid(EvidenceSource s) {
  return s == EvidenceSource::Probe || s == EvidenceSource::Exploration || s == EvidenceSource::Stuck;
}

inline const char* to_string(EvidenceSource s) {
  switch (s) {
    case EvidenceSource::Probe:
      return "probe";
    case EvidenceSource::Exploration:
      return "exploration";
    case EvidenceSource::Stuck:
      return "stuck";
  }
  return "invalid";
}

/// One probe against what memory predicted before it.
struct Evidence {
  std::optional<RecordId> record{};  ///< the record the probe added, if it added one
  ContextKey context{};
  Label predicted = Label::Unknown;  ///< memory's label before the probe (Unknown from an empty memory)
  float confidence = 0.0f;           ///< its confidence, in [0, 1]
  float novelty = std::numeric_limits<float>::infinity();  ///< its novelty, >= 0 (+inf: nothing to compare with)
  bool would_act_from_memory = false;     ///< whether the acting rule would have trusted memory without the probe
  Label outcome = Label::NotTraversable;  ///< what the probe (or getting stuck) showed
  EvidenceSource source = EvidenceSource::Probe;
  EventTime time{};  ///< when, on the journal's hybrid logical clock

  friend bool operator==(const Evidence&, const Evidence&) = default;
};

}  // namespace feeler
