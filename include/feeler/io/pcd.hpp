// Reads PCL's .pcd point files (ascii, binary and binary_compressed) without PCL: the x, y, z fields of
// every point, invalid points kept as NaN and an organised cloud's width x height kept, as PCL loads them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/io/detail/lzf.hpp"
#include "feeler/io/read_error.hpp"

namespace feeler::io {

struct PcdData {
  std::size_t width = 0;
  std::size_t height = 1;  ///< > 1: an organised cloud, row-major, points[v * width + u]
  Cloud<float> points;     ///< width x height of them, NaN where the sensor had no return
};

namespace detail {

struct PcdField {
  std::string name;
  std::size_t size = 4, count = 1;
  char type = 'F';
  std::size_t offset = 0;  // within a point (binary) or column (ascii)
};

inline std::vector<unsigned char> read_file(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError(path, "cannot open the file");
  try {
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
  } catch (const std::ios_base::failure& e) {  // the stream may throw from underflow whatever its mask
    throw ReadError(path, std::string("cannot read the file: ") + e.what());
  }
}

inline float field_value(const unsigned char* p, const PcdField& f) {
  if (f.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return static_cast<float>(v);
}

}  // namespace detail

/// The x, y, z of every point of the .pcd file at `path`. Throws ReadError naming the file and the line (header,
/// ascii data) or byte offset (binary data) of the first problem: no x, y or z field, sizes that do not add up,
/// truncated or corrupt data.
inline PcdData read_pcd(const std::string& path) {
  using detail::PcdField;
  const std::vector<unsigned char> bytes = detail::read_file(path);
  std::vector<PcdField> fields;
  std::size_t width = 0, height = 1, points = 0, line_no = 0, pos = 0;
  bool have_points = false;
  std::string data;
  while (data.empty()) {
    if (pos >= bytes.size()) throw ReadError(path, "the header has no DATA line", line_no + 1);
    const auto eol = std::find(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.end(), '\n');
    std::string text(bytes.begin() + static_cast<std::ptrdiff_t>(pos), eol);
    pos = static_cast<std::size_t>(eol - bytes.begin()) + (eol != bytes.end());
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    std::istringstream line(text);
    std::string key;
    if (!(line >> key) || key[0] == '#') continue;
    std::vector<std::string> words;
    for (std::string w; line >> w;) words.push_back(w);
    const auto numbers = [&](const char* what) {
      std::vector<std::size_t> v;
      for (const std::string& w : words) {
        char* end = nullptr;
        const unsigned long long n = std::strtoull(w.c_str(), &end, 10);
        if (*end != '\0' || w[0] == '-')
          throw ReadError(path, std::string(what) + " '" + w + "' is not a count", line_no);
        v.push_back(static_cast<std::size_t>(n));
      }
      return v;
    };
    if (key == "FIELDS") {
      fields.clear();
      for (const std::string& w : words) fields.push_back({w});
    } else if (key == "SIZE" || key == "COUNT") {
      const auto v = numbers(key.c_str());
      if (v.size() != fields.size()) throw ReadError(path, key + " does not give one value per field", line_no);
      for (std::size_t i = 0; i < v.size(); ++i) (key == "SIZE" ? fields[i].size : fields[i].count) = v[i];
    } else if (key == "TYPE") {
      if (words.size() != fields.size()) throw ReadError(path, "TYPE does not give one value per field", line_no);
      for (std::size_t i = 0; i < words.size(); ++i) fields[i].type = words[i].size() == 1 ? words[i][0] : '?';
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      const auto v = numbers(key.c_str());
      if (v.size() != 1) throw ReadError(path, key + " needs one value", line_no);
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v[0];
      have_points |= key == "POINTS";
    } else if (key == "DATA") {
      if (words.size() != 1) throw ReadError(path, "DATA needs one of ascii, binary, binary_compressed", line_no);
      data = words[0];
    }  // VERSION, VIEWPOINT and others: nothing to read for x, y, z
  }
  if (!have_points) points = width * height;
  constexpr std::size_t kMaxPoints = std::size_t{1} << 31;
  if (width == 0 || height == 0 || width > kMaxPoints || height > kMaxPoints || width * height != points ||
      points > kMaxPoints)
    throw ReadError(path, "WIDTH x HEIGHT must equal POINTS (got " + std::to_string(width) + " x " +
                              std::to_string(height) + " and " + std::to_string(points) + ")");
  std::size_t point_bytes = 0, columns = 0;
  int xyz[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    PcdField& f = fields[i];
    if ((f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8) || f.count == 0 || f.count > 65536 ||
        (f.type != 'F' && f.type != 'I' && f.type != 'U'))
      throw ReadError(path, "field '" + f.name + "' has an invalid SIZE, TYPE or COUNT");
    const int axis = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
    if (axis >= 0) {
      if (f.type != 'F' || (f.size != 4 && f.size != 8) || f.count != 1)
        throw ReadError(path, "field '" + f.name + "' must be one float (F, size 4 or 8)");
      xyz[axis] = static_cast<int>(i);
    }
    f.offset = data == "ascii" ? columns : point_bytes;
    point_bytes += f.size * f.count;
    columns += f.count;
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) throw ReadError(path, "the file has no x, y and z fields");
  if (point_bytes > std::numeric_limits<std::size_t>::max() / points)  // points * point_bytes must not wrap
    throw ReadError(
        path, std::to_string(points) + " points of " + std::to_string(point_bytes) + " bytes do not fit in memory");

  // The header alone never sizes an allocation: each branch first checks that the data can hold `points`.
  PcdData out{width, height, {}};
  const unsigned char* raw = bytes.data() + pos;
  const std::size_t raw_size = bytes.size() - pos;
  if (data == "ascii") {
    std::size_t at = pos, i = 0;
    if (columns > raw_size)  // a point needs a character per number
      throw ReadError(path, "the data cannot hold one point of " + std::to_string(columns) + " numbers", line_no);
    std::vector<float> row(columns);
    out.points.reserve(std::min(points, raw_size / (columns + 1) + 1));  // a point is >= one byte per number + '\n'
    while (i < points) {
      if (at >= bytes.size())
        throw ReadError(path, "the file ends after " + std::to_string(i) + " of " + std::to_string(points) + " points",
                        line_no);
      const auto eol = std::find(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.end(), '\n');
      std::string text(bytes.begin() + static_cast<std::ptrdiff_t>(at), eol);
      at = static_cast<std::size_t>(eol - bytes.begin()) + 1;
      ++line_no;
      const char* c = text.c_str();
      while (*c == ' ' || *c == '\t' || *c == '\r') ++c;
      if (*c == '\0') continue;  // a blank line
      for (std::size_t k = 0; k < columns; ++k) {
        char* end = nullptr;
        const double v = std::strtod(c, &end);
        if (end == c)
          throw ReadError(
              path, "point " + std::to_string(i) + " has fewer than " + std::to_string(columns) + " numbers", line_no);
        row[k] = static_cast<float>(v);
        c = end;
      }
      out.points.emplace_back(row[fields[static_cast<std::size_t>(xyz[0])].offset],
                              row[fields[static_cast<std::size_t>(xyz[1])].offset],
                              row[fields[static_cast<std::size_t>(xyz[2])].offset]);
      ++i;
    }
  } else if (data == "binary") {  // interleaved points
    if (points > raw_size / point_bytes)
      throw ReadError(
          path,
          "binary data holds " + std::to_string(raw_size / point_bytes) + " of " + std::to_string(points) + " points",
          std::nullopt, bytes.size());
    out.points.resize(points);
    for (std::size_t i = 0; i < points; ++i) {
      const unsigned char* p = raw + i * point_bytes;
      for (int a = 0; a < 3; ++a) {
        const PcdField& f = fields[static_cast<std::size_t>(xyz[a])];
        out.points[i][a] = detail::field_value(p + f.offset, f);
      }
    }
  } else if (data == "binary_compressed") {  // u32 compressed size, u32 size, then LZF of one array per field
    if (raw_size < 8) throw ReadError(path, "the compressed data's sizes are missing", std::nullopt, pos);
    std::uint32_t compressed, size;
    std::memcpy(&compressed, raw, 4);
    std::memcpy(&size, raw + 4, 4);
    constexpr std::uint64_t kLzfMaxExpansion = 88;  // a 3-byte back reference copies at most 264 bytes
    if (compressed > raw_size - 8 || size != points * point_bytes ||
        size > std::uint64_t{compressed} * kLzfMaxExpansion)
      throw ReadError(path,
                      "the compressed data's sizes (" + std::to_string(compressed) + ", " + std::to_string(size) +
                          ") do not fit the file or the header",
                      std::nullopt, pos);
    std::vector<unsigned char> soa;
    if (const auto error = detail::lzf_decompress(raw + 8, compressed, size, soa))
      throw ReadError(path, *error, std::nullopt, pos + 8);
    out.points.resize(points);
    for (int a = 0; a < 3; ++a) {
      const PcdField& f = fields[static_cast<std::size_t>(xyz[a])];
      const unsigned char* column = soa.data() + points * f.offset;  // a field's array starts after the earlier ones
      for (std::size_t i = 0; i < points; ++i) out.points[i][a] = detail::field_value(column + i * f.size, f);
    }
  } else {
    throw ReadError(path, "DATA '" + data + "' is not ascii, binary or binary_compressed");
  }
  return out;
}

}  // namespace feeler::io
