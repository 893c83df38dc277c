// Test support for feeler/cloud: every built-in cloud model built from one reference cloud, seeded
// random clouds, and brute-force references (O(n^2) or std::map) that share no code with the library.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <feeler/core/random.hpp>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

#include <doctest/doctest.h>

#include <Eigen/Core>

#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/strided_view.hpp"
#include "feeler/cloud/traits.hpp"

namespace feeler::test {

template <class S>
using Ref = std::vector<Eigen::Matrix<S, 3, 1>>;

template <class S>
using P3 = Eigen::Matrix<S, 3, 1>;

/// A region that keeps everything, for the brute-force references.
inline constexpr auto everywhere = [](const auto&) { return true; };

inline void check_counts(const feeler::FilterCounts& got, const feeler::FilterCounts& want) {
  CHECK(got.input == want.input);
  CHECK(got.kept == want.kept);
  CHECK(got.non_finite == want.non_finite);
  CHECK(got.outside == want.outside);
}

// ---- cloud models: each holds its storage and exposes cloud() of the model type -----------------

template <class S>
struct VectorModel {
  using Scalar = S;
  std::vector<Eigen::Vector3<S>> storage;
  explicit VectorModel(const Ref<S>& ref) : storage(ref.begin(), ref.end()) {}
  const auto& cloud() const { return storage; }
};

template <class S>
struct MatrixModel {
  using Scalar = S;
  Eigen::Matrix<S, 3, Eigen::Dynamic> storage;
  explicit MatrixModel(const Ref<S>& ref) : storage(3, static_cast<Eigen::Index>(ref.size())) {
    for (std::size_t i = 0; i < ref.size(); ++i) storage.col(static_cast<Eigen::Index>(i)) = ref[i];
  }
  const auto& cloud() const { return storage; }
};

/// Row-major: a PointCloud without contiguous points, so it exercises the traits (non-pointer) path.
template <class S>
struct RowMajorModel {
  using Scalar = S;
  Eigen::Matrix<S, 3, Eigen::Dynamic, Eigen::RowMajor> storage;
  explicit RowMajorModel(const Ref<S>& ref) : storage(3, static_cast<Eigen::Index>(ref.size())) {
    for (std::size_t i = 0; i < ref.size(); ++i) storage.col(static_cast<Eigen::Index>(i)) = ref[i];
  }
  const auto& cloud() const { return storage; }
};

template <class S>
struct ArrayModel {
  using Scalar = S;
  std::vector<std::array<S, 3>> storage;
  explicit ArrayModel(const Ref<S>& ref) {
    for (const auto& p : ref) storage.push_back({p.x(), p.y(), p.z()});
  }
  const auto& cloud() const { return storage; }
};

/// A PCL-like point struct of 8 scalars with xyz at a non-zero offset, viewed through StridedView.
template <class S>
struct PclLikePoint {
  S intensity;
  S x, y, z;
  S normal_x, normal_y, normal_z, curvature;
};

template <class S>
struct PclLikeModel {
  using Scalar = S;
  std::vector<PclLikePoint<S>> storage;
  StridedView<S> view;
  explicit PclLikeModel(const Ref<S>& ref) {
    for (const auto& p : ref) storage.push_back({S(7), p.x(), p.y(), p.z(), S(-1), S(-2), S(-3), S(9)});
    view = StridedView<S>(storage.empty() ? nullptr : &storage.front().x, storage.size(), sizeof(PclLikePoint<S>));
  }
  PclLikeModel(const PclLikeModel&) = delete;  // the view points into storage
  const auto& cloud() const { return view; }
};

/// A PointCloud2-like byte buffer: odd stride, xyz at odd offset 5, filler bytes around it.
template <class S>
struct BytesModel {
  using Scalar = S;
  static constexpr std::size_t offset = 5;
  static constexpr std::size_t stride = 3 * sizeof(S) + 7;  // 19 (float) or 31 (double): odd
  std::vector<unsigned char> storage;
  StridedView<S> view;
  explicit BytesModel(const Ref<S>& ref) : storage(ref.size() * stride, 0xAB) {
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const S xyz[3] = {ref[i].x(), ref[i].y(), ref[i].z()};
      std::memcpy(storage.data() + i * stride + offset, xyz, sizeof xyz);
    }
    view = StridedView<S>::from_bytes(storage.empty() ? nullptr : storage.data(), ref.size(), stride, offset);
  }
  BytesModel(const BytesModel&) = delete;
  const auto& cloud() const { return view; }
};

}  // namespace feeler::test

// Every built-in model, float and double, for TEST_CASE_TEMPLATE. The sanitizer pass (FEELER_SANITIZE defines
// FEELER_TEST_EACH_MODEL_ONCE) takes each model once, float and double alternating: the memory errors it looks
// for follow a model's access path, which the model decides, and the twelve cost it minutes of compile time;
// the plain pass runs all twelve.
#ifdef FEELER_TEST_EACH_MODEL_ONCE
#define FEELER_ALL_CLOUD_MODELS                                                                            \
  feeler::test::VectorModel<float>, feeler::test::MatrixModel<double>, feeler::test::RowMajorModel<float>, \
      feeler::test::ArrayModel<double>, feeler::test::PclLikeModel<float>, feeler::test::BytesModel<double>
#else
#define FEELER_ALL_CLOUD_MODELS                                                                                   \
  feeler::test::VectorModel<float>, feeler::test::VectorModel<double>, feeler::test::MatrixModel<float>,          \
      feeler::test::MatrixModel<double>, feeler::test::RowMajorModel<float>, feeler::test::RowMajorModel<double>, \
      feeler::test::ArrayModel<float>, feeler::test::ArrayModel<double>, feeler::test::PclLikeModel<float>,       \
      feeler::test::PclLikeModel<double>, feeler::test::BytesModel<float>, feeler::test::BytesModel<double>
#endif

TYPE_TO_STRING(feeler::test::VectorModel<float>);
TYPE_TO_STRING(feeler::test::VectorModel<double>);
TYPE_TO_STRING(feeler::test::MatrixModel<float>);
TYPE_TO_STRING(feeler::test::MatrixModel<double>);
TYPE_TO_STRING(feeler::test::RowMajorModel<float>);
TYPE_TO_STRING(feeler::test::RowMajorModel<double>);
TYPE_TO_STRING(feeler::test::ArrayModel<float>);
TYPE_TO_STRING(feeler::test::ArrayModel<double>);
TYPE_TO_STRING(feeler::test::PclLikeModel<float>);
TYPE_TO_STRING(feeler::test::PclLikeModel<double>);
TYPE_TO_STRING(feeler::test::BytesModel<float>);
TYPE_TO_STRING(feeler::test::BytesModel<double>);

namespace feeler::test {

// ---- seeded clouds ---------------------------------------------------------------------------------

using Rng = feeler::SplitMix64;  // seeded, portable (core/random.hpp)

struct CloudSpec {
  std::size_t n = 1000;
  double half_extent_m = 1.0;
  double nan_share = 0.1;        ///< points with one NaN coordinate
  double inf_share = 0.02;       ///< points with one +-Inf coordinate
  double duplicate_share = 0.1;  ///< exact copies of an earlier point
  double grid_share = 0.2;       ///< points snapped to multiples of 1/64 (exact voxel/crop boundaries)
};

template <class S>
Ref<S> random_cloud(std::uint64_t seed, const CloudSpec& spec = {}) {
  Rng rng{seed};
  Ref<S> out;
  out.reserve(spec.n);
  for (std::size_t i = 0; i < spec.n; ++i) {
    const double kind = rng.uniform();
    Eigen::Matrix<S, 3, 1> p;
    for (int d = 0; d < 3; ++d) p[d] = static_cast<S>(rng.uniform(-spec.half_extent_m, spec.half_extent_m));
    if (kind < spec.nan_share) {
      p[static_cast<int>(rng.next() % 3)] = std::numeric_limits<S>::quiet_NaN();
    } else if (kind < spec.nan_share + spec.inf_share) {
      p[static_cast<int>(rng.next() % 3)] = (rng.next() & 1 ? 1 : -1) * std::numeric_limits<S>::infinity();
    } else if (kind < spec.nan_share + spec.inf_share + spec.duplicate_share && !out.empty()) {
      p = out[rng.next() % out.size()];
    } else if (kind < spec.nan_share + spec.inf_share + spec.duplicate_share + spec.grid_share) {
      for (int d = 0; d < 3; ++d) p[d] = static_cast<S>(std::round(static_cast<double>(p[d]) * 64) / 64);
    }
    out.push_back(p);
  }
  return out;
}

template <class S>
bool finite3(const Eigen::Matrix<S, 3, 1>& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

template <class S>
S dist2(const Eigen::Matrix<S, 3, 1>& a, const Eigen::Matrix<S, 3, 1>& b) {
  const S dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

/// Bitwise equality of two point lists (same input must give identical output).
template <class S>
bool identical(const std::vector<Eigen::Matrix<S, 3, 1>>& a, const std::vector<Eigen::Matrix<S, 3, 1>>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

// ---- brute-force references ------------------------------------------------------------------------

/// Reference voxel grid: std::map keyed by 64-bit floor(x / leaf) computed as floor(x * (1 / leaf)).
template <class S>
struct RefVoxels {
  struct Voxel {
    std::int64_t x, y, z;
    Eigen::Matrix<S, 3, 1> centroid;
    std::uint32_t n;
  };
  std::vector<Voxel> voxels;  ///< in order of first occurrence
  std::size_t kept = 0, non_finite = 0, out_of_range = 0;
};

template <class S, class Inside>
RefVoxels<S> ref_voxels(const Ref<S>& cloud, S leaf_m, Inside inside) {
  struct Acc {
    double x = 0, y = 0, z = 0;
    std::uint32_t n = 0;
    std::size_t first = 0;
  };
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, Acc> map;
  RefVoxels<S> out;
  const S inv = S(1) / leaf_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!finite3(p)) {
      ++out.non_finite;
      continue;
    }
    if (!inside(p)) continue;
    const double k[3] = {std::floor(static_cast<double>(p.x() * inv)), std::floor(static_cast<double>(p.y() * inv)),
                         std::floor(static_cast<double>(p.z() * inv))};
    bool in_range = true;
    for (double v : k) in_range = in_range && v >= INT32_MIN && v <= INT32_MAX;
    if (!in_range) {
      ++out.out_of_range;
      continue;
    }
    ++out.kept;
    const auto key = std::make_tuple(static_cast<std::int64_t>(k[0]), static_cast<std::int64_t>(k[1]),
                                     static_cast<std::int64_t>(k[2]));
    auto [it, inserted] = map.try_emplace(key);
    if (inserted) it->second.first = i;
    it->second.x += p.x();
    it->second.y += p.y();
    it->second.z += p.z();
    ++it->second.n;
  }
  std::vector<std::pair<std::size_t, typename RefVoxels<S>::Voxel>> ordered;
  for (const auto& [key, a] : map)
    ordered.push_back(
        {a.first,
         {std::get<0>(key), std::get<1>(key), std::get<2>(key),
          Eigen::Matrix<S, 3, 1>(static_cast<S>(a.x / a.n), static_cast<S>(a.y / a.n), static_cast<S>(a.z / a.n)),
          a.n}});
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& o : ordered) out.voxels.push_back(o.second);
  return out;
}

/// Reference greedy thinning: keep p iff no earlier kept point is strictly closer than r. O(n^2).
template <class S>
std::vector<std::uint32_t> ref_thin(const Ref<S>& cloud, S radius_m) {
  std::vector<std::uint32_t> kept;
  const S r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite3(cloud[i])) continue;
    bool free = true;
    for (std::uint32_t k : kept) free = free && !(dist2(cloud[k], cloud[i]) < r2);
    if (free) kept.push_back(static_cast<std::uint32_t>(i));
  }
  return kept;
}

/// Reference neighbour counts: finite points strictly closer than r, the point itself included. O(n^2).
template <class S>
std::vector<std::uint32_t> ref_neighbor_counts(const Ref<S>& cloud, S radius_m) {
  std::vector<std::uint32_t> counts(cloud.size(), 0);
  const S r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite3(cloud[i])) continue;
    for (std::size_t j = 0; j < cloud.size(); ++j) counts[i] += finite3(cloud[j]) && dist2(cloud[i], cloud[j]) < r2;
  }
  return counts;
}

/// Relative-or-absolute closeness for centroids (the library may divide as sum * (1/n)).
template <class S>
bool close(const Eigen::Matrix<S, 3, 1>& a, const Eigen::Matrix<S, 3, 1>& b) {
  const double tol = 8 * static_cast<double>(std::numeric_limits<S>::epsilon());
  for (int d = 0; d < 3; ++d)
    if (std::abs(static_cast<double>(a[d]) - static_cast<double>(b[d])) >
        tol * std::max(1.0, std::abs(static_cast<double>(b[d]))))
      return false;
  return true;
}

}  // namespace feeler::test
