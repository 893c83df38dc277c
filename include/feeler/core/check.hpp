// Validation vs. invariants: FEELER_CHECK throws on bad user input and is always on;
// FEELER_ASSERT guards internal invariants and compiles out with NDEBUG (the manif split).
#pragma once

#include <cassert>
#include <stdexcept>
#include <string>

namespace feeler {

/// Thrown for invalid configuration or input; the message names the offending setting or value.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {
[[noreturn]] inline void throw_invalid(const char* where, const std::string& what) {
  throw InvalidArgument(std::string(where) + ": " + what);
}
}  // namespace detail

}  // namespace feeler

/// Throws feeler::InvalidArgument("<where>: <message>") unless cond holds.
#define FEELER_CHECK(cond, where, message)                            \
  do {                                                                \
    if (!(cond)) ::feeler::detail::throw_invalid((where), (message)); \
  } while (false)

#define FEELER_ASSERT(cond) assert(cond)
