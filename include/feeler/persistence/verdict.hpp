// The one verdict every consumer of a memory journal reports on the same bytes: ok, torn at X, damaged at X, or
// refused at X with a reason (paper II.D persistence; docs/journal.md "Verdicts").
#pragma once

#include <cstdint>
#include <string>

namespace feeler {

/// What the journal reader concluded. Torn and Damaged describe only the end of a file whose every earlier frame
/// is valid; anything else wrong is a refusal.
struct JournalVerdict {
  enum class Kind : unsigned char {
    Ok,       ///< a valid header, then valid frames to the last byte
    Torn,     ///< an incomplete final frame or a zero-filled tail at `offset`: a write that never finished
    Damaged,  ///< a complete final frame at `offset` failing its CRC: corruption, not a tear
    Refused,  ///< the problem `reason` names, at byte `offset`: not a journal these settings may read
  };
  Kind kind = Kind::Ok;
  std::uint64_t offset = 0;
  std::string reason{};  ///< what is wrong there (empty when ok)

  bool ok() const { return kind == Kind::Ok; }
  /// "ok", "torn at byte X: reason", "damaged at byte X: reason" or "refused at byte X: reason".
  std::string text() const {
    if (kind == Kind::Ok) return "ok";
    return std::string(name(kind)) + " at byte " + std::to_string(offset) + (reason.empty() ? "" : ": " + reason);
  }
  static const char* name(Kind k) {
    switch (k) {
      case Kind::Ok:
        return "ok";
      case Kind::Torn:
        return "torn";
      case Kind::Damaged:
        return "damaged";
      case Kind::Refused:
        return "refused";
    }
    return "unknown";
  }
  friend bool operator==(const JournalVerdict&, const JournalVerdict&) = default;
};

}  // namespace feeler
