// What the memory keeps per encounter: descriptor, label and provenance (paper II.D).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "feeler/core/label.hpp"

namespace feeler {

/// Monotonic record identifier; never reused, kept across relabels, compaction and reloads.
using RecordId = std::uint64_t;
/// No record gets this id: the one after it would wrap to 0.
inline constexpr RecordId kLastRecordId = std::numeric_limits<RecordId>::max();

/// Where a label came from.
enum class Source : unsigned char {
  Probe = 0,     ///< the antenna probed the object (paper II.E-G)
  Stuck = 1,     ///< the robot got stuck while traversing (paper Fig. 3)
  External = 2,  ///< given by the user or another system
};

/// One list of the valid sources, for the memory's checks and the journal's decoder alike.
constexpr bool is_valid(Source s) { return s == Source::Probe || s == Source::Stuck || s == Source::External; }

/// A label a record can hold: Traversable or NotTraversable (never Unknown, nor a value outside the enum).
constexpr bool is_record_label(Label l) { return l == Label::Traversable || l == Label::NotTraversable; }

inline const char* to_string(Source s) {
  switch (s) {
    case Source::Probe:
      return "probe";
    case Source::Stuck:
      return "stuck";
    case Source::External:
      return "external";
  }
  return "invalid";
}

struct Provenance {
  RecordId id = 0;
  double timestamp_s = 0.0;  ///< caller's clock when the record was added
  Source source = Source::Probe;
  std::uint32_t relabels = 0;  ///< corrections applied since (the journal keeps each one)
};

/// A copy of one stored record (the memory itself stores descriptors contiguously).
struct Record {
  std::vector<float> descriptor;
  Label label = Label::NotTraversable;
  Provenance provenance;
};

/// What `Memory::add` did.
struct AddResult {
  RecordId id = 0;                  ///< the new record
  std::optional<RecordId> evicted;  ///< the record dropped to respect the capacity, if any
};

}  // namespace feeler
