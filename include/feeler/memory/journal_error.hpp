// The error a memory journal raises for damage, a foreign layout or a failed file operation (paper II.D persistence).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace feeler {

/// Thrown when a journal cannot be read or written. `offset()` names the byte where damage was found.
class JournalError : public std::runtime_error {
 public:
  explicit JournalError(const std::string& what, std::optional<std::uint64_t> offset = std::nullopt)
      : std::runtime_error(offset ? what + " (at byte offset " + std::to_string(*offset) + ")" : what),
        offset_(offset) {}
  std::optional<std::uint64_t> offset() const { return offset_; }

 private:
  std::optional<std::uint64_t> offset_;
};

}  // namespace feeler
