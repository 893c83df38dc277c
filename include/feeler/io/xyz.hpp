// Reads plain-text point files: one point per line, "x y z" in metres, whitespace separated; further columns
// are ignored, so are blank lines and lines starting with '#'.
#pragma once

#include <cstdlib>
#include <fstream>
#include <string>

#include "feeler/cloud/traits.hpp"
#include "feeler/io/read_error.hpp"

namespace feeler::io {

/// Throws ReadError naming the file and line of the first line that does not start with three numbers.
inline Cloud<float> read_xyz(const std::string& path) {
  detail::require_regular_file(path);
  std::ifstream in(path);
  if (!in) throw ReadError(path, "cannot open the file");
  Cloud<float> out;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    const char* c = text.c_str();
    while (*c == ' ' || *c == '\t' || *c == '\r') ++c;
    if (*c == '\0' || *c == '#') continue;
    float v[3];
    for (float& x : v) {
      char* end = nullptr;
      x = std::strtof(c, &end);
      if (end == c) throw ReadError(path, "expected x y z, got " + detail::quoted_line(text), line);
      c = end;
    }
    out.push_back({v[0], v[1], v[2]});
  }
  if (in.bad()) throw ReadError(path, "cannot read the file");
  return out;
}

}  // namespace feeler::io
