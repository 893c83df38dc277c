// Rigid transform from paired points (paper II.B: "least-square SVD-based closed-form solution",
// Haralick et al.): Eigen::umeyama without scale, degeneracy check, optional RANSAC over pairs.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/geometry/ransac.hpp"

namespace feeler {

enum class RigidFitStatus {
  Ok,
  TooFewPairs,  ///< fewer than Settings::min_pairs (after outlier rejection, if on)
  Collinear,    ///< the points (nearly) lie on a line or a point: rotation about it is free
  Planar,       ///< the points (nearly) lie in a plane (refused unless planar_ratio = 0)
  NoConsensus,  ///< outlier rejection found no transform agreeing with enough pairs
};

inline const char* to_string(RigidFitStatus s) {
  switch (s) {
    case RigidFitStatus::Ok:
      return "ok";
    case RigidFitStatus::TooFewPairs:
      return "too few pairs";
    case RigidFitStatus::Collinear:
      return "pairs (nearly) collinear";
    case RigidFitStatus::Planar:
      return "pairs (nearly) coplanar";
    case RigidFitStatus::NoConsensus:
      return "no consensus among the pairs";
  }
  return "unknown";
}

template <class S>
struct RigidFitResult {
  RigidFitStatus status = RigidFitStatus::TooFewPairs;
  /// dst ~ T_dst_src * src; rotation proper (det +1), no scale. Identity unless ok().
  Eigen::Transform<S, 3, Eigen::Isometry> T_dst_src = Eigen::Transform<S, 3, Eigen::Isometry>::Identity();
  S rms_m = 0;                         ///< RMS of the residuals of the inliers
  S max_residual_m = 0;                ///< largest inlier residual
  std::vector<S> residuals_m;          ///< |T src_i - dst_i| for every pair (outliers too), if ok()
  std::vector<std::uint32_t> inliers;  ///< pairs the transform was fitted to, ascending
  /// RMS spread of the fitted source points along their principal axes, descending (metres):
  /// what the degeneracy test judged.
  Eigen::Matrix<S, 3, 1> spread_m = Eigen::Matrix<S, 3, 1>::Zero();
  bool ok() const { return status == RigidFitStatus::Ok; }
};

namespace detail {

template <class S>
using Points3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;

/// RMS spread along the principal axes of the selected columns, descending.
template <class S>
Eigen::Matrix<S, 3, 1> principal_spread(const Points3X<S>& p, std::span<const std::uint32_t> idx) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : idx) mean += p.col(i).template cast<double>();
  mean /= double(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : idx) {
    const Eigen::Vector3d q = p.col(i).template cast<double>() - mean;
    cov += q * q.transpose();
  }
  cov /= double(idx.size());
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly).eigenvalues();
  return Eigen::Vector3d(std::sqrt(std::max(ev[2], 0.0)), std::sqrt(std::max(ev[1], 0.0)),
                         std::sqrt(std::max(ev[0], 0.0)))
      .cast<S>();
}

/// Eigen::umeyama without scale on the selected pairs, computed in double whatever S (accuracy,
/// and it sidesteps a GCC 12 -Warray-bounds false positive in Umeyama.h for float).
template <class S>
Eigen::Transform<S, 3, Eigen::Isometry> umeyama_rigid(const Points3X<S>& src, const Points3X<S>& dst,
                                                      std::span<const std::uint32_t> idx) {
  Eigen::Matrix3Xd a(3, idx.size()), b(3, idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    a.col(Eigen::Index(k)) = src.col(idx[k]).template cast<double>();
    b.col(Eigen::Index(k)) = dst.col(idx[k]).template cast<double>();
  }
  Eigen::Transform<S, 3, Eigen::Isometry> t;
  t.matrix() = Eigen::umeyama(a, b, false).template cast<S>();
  return t;
}

/// Paired points as a RANSAC model: 3 non-collinear pairs fix a rigid transform.
template <class S>
class RigidPairModel {
 public:
  using Params = Eigen::Transform<S, 3, Eigen::Isometry>;
  static constexpr std::size_t sample_size = 3;

  RigidPairModel(const Points3X<S>& src, const Points3X<S>& dst) : src_(src), dst_(dst) {}
  std::size_t size() const { return static_cast<std::size_t>(src_.cols()); }

  std::optional<Params> fit(std::span<const std::uint32_t> sample) const {
    const Eigen::Matrix<S, 3, 1> u = src_.col(sample[1]) - src_.col(sample[0]);
    const Eigen::Matrix<S, 3, 1> v = src_.col(sample[2]) - src_.col(sample[0]);
    // Near-collinear triples give an arbitrary rotation about their line.
    if (!(u.cross(v).norm() > S(1e-3) * u.norm() * v.norm())) return std::nullopt;
    return umeyama_rigid(src_, dst_, sample);
  }
  double distance(const Params& t, std::size_t i) const {
    return double((t * src_.col(Eigen::Index(i)) - dst_.col(Eigen::Index(i))).norm());
  }
  std::optional<Params> refine(const Params&, std::span<const std::uint32_t> inliers) const {
    return umeyama_rigid(src_, dst_, inliers);
  }

 private:
  const Points3X<S>& src_;
  const Points3X<S>& dst_;
};

}  // namespace detail

template <std::floating_point S = double>
class RigidFitter {
 public:
  struct Settings {
    /// Fewest pairs accepted. 3 determine a transform; 4 leave one to check it. Not in the paper.
    std::size_t min_pairs = 4;
    /// Collinear when the second principal spread is below this share of the first.
    S collinear_ratio = S(0.02);
    /// Planar when the third principal spread is below this share of the first. Such pairs fix
    /// the rotation only through their in-plane spread: a depth bias of the sensor tilts the
    /// result unseen and the space off the plane is extrapolated (the calibration refuses
    /// them). 0 accepts planar sets. Not in the paper.
    S planar_ratio = S(0.05);
    /// RANSAC over pairs (sample of 3), then the refit on the inliers. Off by default.
    bool reject_outliers = false;
    /// inlier_threshold in metres; min_inliers below min_pairs is raised to it. Not in the paper:
    /// 1 cm (several times the expected residual of a tip-centre calibration), half the pairs.
    Ransac::Settings ransac{.inlier_threshold = 0.01, .min_inliers = 4, .min_inlier_ratio = 0.5};
    std::uint64_t seed = 1;  ///< for the outlier RANSAC
  };

  RigidFitter() : RigidFitter(Settings{}) {}
  explicit RigidFitter(const Settings& s) : s_(s), ransac_(with_min_inliers(s)) {
    const char* where = "RigidFitter::Settings";
    FEELER_CHECK(s.min_pairs >= 3, where, "min_pairs must be >= 3 (a rigid transform needs 3 points)");
    FEELER_CHECK(s.collinear_ratio > 0 && s.collinear_ratio < 1, where, "collinear_ratio must lie in (0, 1)");
    FEELER_CHECK(s.planar_ratio >= 0 && s.planar_ratio < 1, where, "planar_ratio must lie in [0, 1)");
  }

  const Settings& settings() const { return s_; }

  /// T_dst_src minimising sum |dst_i - T src_i|^2 over the pairs (src_i, dst_i).
  template <PointCloud A, PointCloud B>
  RigidFitResult<S> fit(const A& src, const B& dst) const {
    const std::size_t n = feeler::size(src);
    FEELER_CHECK(n == feeler::size(dst), "RigidFitter::fit", "src and dst must hold the same number of points");
    FEELER_CHECK(n <= UINT32_MAX, "RigidFitter::fit", "more than 2^32-1 pairs");
    detail::Points3X<S> a(3, n), b(3, n);
    for (std::size_t i = 0; i < n; ++i) {
      a.col(Eigen::Index(i)) = feeler::point(src, i).template cast<S>();
      b.col(Eigen::Index(i)) = feeler::point(dst, i).template cast<S>();
      FEELER_CHECK(a.col(Eigen::Index(i)).allFinite() && b.col(Eigen::Index(i)).allFinite(), "RigidFitter::fit",
                   "pair " + std::to_string(i) + " is not finite");
    }
    RigidFitResult<S> out;
    std::vector<std::uint32_t> all(n);
    for (std::uint32_t i = 0; i < n; ++i) all[i] = i;
    if (n < s_.min_pairs) return out;
    if (!s_.reject_outliers) {
      out.inliers = std::move(all);
    } else {
      const auto r = ransac_.run(detail::RigidPairModel<S>(a, b), s_.seed);
      if (!r.found()) {
        out.status = RigidFitStatus::NoConsensus;
        return out;
      }
      out.inliers = r.inliers;
    }
    if (out.inliers.size() < s_.min_pairs) return out;  // TooFewPairs

    out.spread_m = detail::principal_spread(a, out.inliers);
    const Eigen::Matrix<S, 3, 1> dst_spread = detail::principal_spread(b, out.inliers);
    auto below = [](S value, S ratio, S reference) { return !(value > ratio * reference); };
    if (below(out.spread_m[1], s_.collinear_ratio, out.spread_m[0]) ||
        below(dst_spread[1], s_.collinear_ratio, dst_spread[0])) {
      out.status = RigidFitStatus::Collinear;
      return out;
    }
    if (s_.planar_ratio > 0 && (below(out.spread_m[2], s_.planar_ratio, out.spread_m[0]) ||
                                below(dst_spread[2], s_.planar_ratio, dst_spread[0]))) {
      out.status = RigidFitStatus::Planar;
      return out;
    }

    out.T_dst_src = detail::umeyama_rigid(a, b, out.inliers);
    out.residuals_m.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      out.residuals_m[i] = (out.T_dst_src * a.col(Eigen::Index(i)) - b.col(Eigen::Index(i))).norm();
    double sum_sq = 0;
    for (std::uint32_t i : out.inliers) {
      sum_sq += double(out.residuals_m[i]) * double(out.residuals_m[i]);
      out.max_residual_m = std::max(out.max_residual_m, out.residuals_m[i]);
    }
    out.rms_m = static_cast<S>(std::sqrt(sum_sq / double(out.inliers.size())));
    out.status = RigidFitStatus::Ok;
    return out;
  }

 private:
  static Ransac::Settings with_min_inliers(const Settings& s) {
    Ransac::Settings r = s.ransac;
    r.min_inliers = std::max(r.min_inliers, s.min_pairs);
    return r;
  }

  Settings s_;
  Ransac ransac_;
};

}  // namespace feeler
