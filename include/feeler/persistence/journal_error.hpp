// The error a memory journal raises for damage, a foreign layout or a failed file operation (paper II.D persistence).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "feeler/persistence/verdict.hpp"

namespace feeler {

/// Thrown when a journal cannot be read or written. `offset()` names the byte where damage was found; `verdict()`
/// is the reader's when the bytes were refused (a failed system call has none).
class JournalError : public std::runtime_error {
 public:
  explicit JournalError(const std::string& what, std::optional<std::uint64_t> offset = std::nullopt)
      : std::runtime_error(offset ? what + " (at byte offset " + std::to_string(*offset) + ")" : what),
        offset_(offset) {}
  /// A refusal of `path`'s bytes, with the reader's verdict.
  JournalError(const std::string& path, const JournalVerdict& v)
      : std::runtime_error("memory journal '" + path + "' " + v.text()), offset_(v.offset), verdict_(v) {}
  std::optional<std::uint64_t> offset() const { return offset_; }
  const std::optional<JournalVerdict>& verdict() const { return verdict_; }

 private:
  std::optional<std::uint64_t> offset_;
  std::optional<JournalVerdict> verdict_;
};

}  // namespace feeler
