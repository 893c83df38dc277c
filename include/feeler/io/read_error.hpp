// The error the point-file readers raise: which file, and where in it (line or byte offset).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace feeler::io {

class ReadError : public std::runtime_error {
 public:
  ReadError(const std::string& path, const std::string& what, std::optional<std::size_t> line = std::nullopt,
            std::optional<std::uint64_t> offset = std::nullopt)
      : std::runtime_error("'" + path + "'" + (line ? ", line " + std::to_string(*line) : std::string()) +
                           (offset ? ", byte " + std::to_string(*offset) : std::string()) + ": " + what),
        path_(path),
        line_(line),
        offset_(offset) {}
  const std::string& path() const { return path_; }
  std::optional<std::size_t> line() const { return line_; }
  std::optional<std::uint64_t> offset() const { return offset_; }

 private:
  std::string path_;
  std::optional<std::size_t> line_;
  std::optional<std::uint64_t> offset_;
};

}  // namespace feeler::io
