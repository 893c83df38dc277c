// One entry point for a point file by its extension: .xyz (io/xyz.hpp) or .pcd (io/pcd.hpp).
#pragma once

#include <algorithm>
#include <cctype>
#include <string>

#include "feeler/cloud/traits.hpp"
#include "feeler/io/pcd.hpp"
#include "feeler/io/read_error.hpp"
#include "feeler/io/xyz.hpp"

namespace feeler::io {

/// The points of `path` (.xyz or .pcd, any letter case); ReadError for another extension or a bad file.
inline Cloud<float> read_points(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "xyz") return read_xyz(path);
  if (ext == "pcd") return read_pcd(path).points;
  throw ReadError(path, "unknown point file type (use .xyz or .pcd)");
}

}  // namespace feeler::io
