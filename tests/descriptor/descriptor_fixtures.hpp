// Test support for feeler/descriptor: a portable seeded generator, object-like clouds, and a reference
// descriptor written from the paper's definitions with no code shared with the library.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <feeler/core/random.hpp>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace feeler::desc_test {

template <class S>
using Pts = std::vector<Eigen::Matrix<S, 3, 1>>;

using Rng = feeler::SplitMix64;  // seeded, portable (core/random.hpp)

/// Coordinates on a 1/256 m lattice: exact in float, and exact under translations by multiples of 1/256,
/// so invariance tests can demand bitwise equality.
inline double lattice(double v) { return std::round(v * 256) / 256; }

enum class Shape { box, two_blobs, bush, pole, sparse };

/// A seeded object-like cloud (metres, camera frame), float-exact values.
inline Pts<double> object_cloud(std::uint64_t seed, std::size_t n, Shape shape) {
  Rng rng{seed};
  Pts<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double x = 0, y = 0, z = rng.uniform(1.0, 2.0);
    switch (shape) {
      case Shape::box:
        x = rng.uniform(-0.4, 0.4), y = rng.uniform(-0.3, 0.3);
        break;
      case Shape::two_blobs: {
        const double cx = rng.uniform() < 0.5 ? -0.5 : 0.5;
        x = cx + rng.uniform(-0.1, 0.1), y = rng.uniform(-0.2, 0.2);
        break;
      }
      case Shape::bush: {  // denser low, sparse crown: a shrub seen from the front
        const double r = std::sqrt(rng.uniform()), a = rng.uniform(0, 6.283185307179586);
        x = 0.5 * r * std::cos(a), y = 0.2 + 0.3 * r * std::sin(a);
        break;
      }
      case Shape::pole:
        x = 0.1 + rng.uniform(-0.01, 0.01), y = rng.uniform(-0.8, 0.3);
        break;
      case Shape::sparse:
        x = rng.uniform(-1, 1), y = rng.uniform(-1, 1);
        break;
    }
    out.push_back({lattice(x), lattice(y), lattice(z)});
  }
  return out;
}

template <class To, class From>
Pts<To> cast(const Pts<From>& in) {
  Pts<To> out;
  for (const auto& p : in) out.push_back(p.template cast<To>());
  return out;
}

/// Per-line metrics from a row of counts, read as a string of '#' (occupied) and '.' (empty) bins.
struct RefLine {
  std::size_t n = 0, w = 0, p = 0, points = 0;
};
inline RefLine ref_line(const std::vector<std::uint32_t>& row) {
  std::string pattern;
  for (auto c : row) pattern += c ? '#' : '.';
  RefLine r;
  std::size_t start = 0;
  while ((start = pattern.find('#', start)) != std::string::npos) {
    std::size_t end = pattern.find('.', start);
    if (end == std::string::npos) end = pattern.size();
    std::size_t pts = 0;
    for (std::size_t c = start; c < end; ++c) pts += row[c];
    ++r.n;
    r.w = std::max(r.w, end - start);
    r.p = std::max(r.p, pts);
    start = end;
  }
  for (auto c : row) r.points += c;
  return r;
}

/// Reference grid: floor((v - min) / (max - min) * bins), max edge clamped, zero width -> bin 0.
inline std::size_t ref_bin(double v, double min, double max, std::size_t bins) {
  if (!(max > min)) return 0;
  const double t = std::floor((v - min) / (max - min) * static_cast<double>(bins));
  return std::min(static_cast<std::size_t>(t), bins - 1);
}

}  // namespace feeler::desc_test
