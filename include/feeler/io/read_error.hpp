// The error the point-file readers raise: which file, and where in it (line or byte offset).
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace feeler::io {

namespace detail {
/// A line of a file, for an error message: at most 80 bytes of it, and how long it was when it is cut (a 20 MB
/// line must not make a 20 MB message).
inline std::string quoted_line(const std::string& text, std::size_t room = 80) {
  std::string out(1, '\'');  // appended piece by piece: gcc 12 warns (wrongly) on "'" + text + "'"
  out.append(text, 0, std::min(text.size(), room));
  if (text.size() <= room) return out.append(1, '\'');
  return out.append("...' (").append(std::to_string(text.size())).append(" bytes)");
}
}  // namespace detail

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

namespace detail {
/// Point files are regular files: a directory (or a device, a pipe) is refused by name before it is read.
inline void require_regular_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw ReadError(path, "cannot open the file");
  if (!std::filesystem::is_regular_file(st))
    throw ReadError(path,
                    std::filesystem::is_directory(st) ? "is a directory, not a point file" : "is not a regular file");
}
}  // namespace detail

}  // namespace feeler::io
