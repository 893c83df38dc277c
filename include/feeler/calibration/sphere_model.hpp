// The sphere model for RANSAC (paper II.B: the antenna's spheroid end effector), free or known
// radius, with radius limits checked on every hypothesis and again after the least-squares refit.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>

#include <Eigen/Eigenvalues>

#include "feeler/calibration/detail/sphere_fit.hpp"
#include "feeler/calibration/ransac.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// Points on a sphere's surface. Params = feeler::Sphere<S> (center, radius_m); distance is
/// | |p - center| - radius_m |. The model views the points, it does not copy them.
template <std::floating_point S = float>
class SphereModel {
 public:
  using Params = Sphere<S>;
  static constexpr std::size_t sample_size = 4;

  struct Settings {
    /// Hypotheses and refits outside [radius_min_m, radius_max_m] are rejected. Not in the paper;
    /// 5 mm to 0.25 m brackets any antenna tip and rejects planes fitted as huge spheres.
    S radius_min_m = S(0.005);
    S radius_max_m = S(0.25);
    /// Known tip radius: inlier distances and the refit use it (only the centre is estimated);
    /// a 4-point hypothesis must still have its own radius within the limits above.
    std::optional<S> known_radius_m{};
    /// Where the depth camera is, in the cloud's frame (the origin for camera-frame clouds): a
    /// point is then an inlier only on the half of the sphere facing it, give or take ~12 degrees
    /// at the rim for noise, since a camera sees no other. This keeps spheres grazing a rod or a
    /// box from collecting inliers on their hidden side. nullopt: no such test.
    std::optional<Point3<S>> viewpoint{};
    /// With a viewpoint: the inliers must spread over the visible cap in every direction across
    /// the line of sight. Measured as the smaller non-zero eigenvalue of E[u_perp u_perp^T], u the
    /// unit direction from the centre to an inlier, u_perp its part across the line of sight:
    /// 1/4 for a fully seen cap, under 0.07 for the rings where a sphere grazes a rod. Not in the
    /// paper; 0.1 tolerates a cap partly hidden at the image border.
    S min_cap_spread = S(0.1);
    /// Locality sampling: after a first random point, the other three are drawn among points
    /// within this distance of it (by rejection, at most 64 tries each). Set it to the tip's
    /// diameter when the sphere is a small part of a cluttered cloud: a uniform 4-point sample
    /// lands on a tip holding 15% of the points once in 2,000 draws. nullopt: uniform sampling.
    std::optional<S> sample_radius_m{};
  };

  SphereModel(std::span<const Point3<S>> points, const Settings& s) : points_(points), s_(s) {
    const char* where = "SphereModel::Settings";
    FEELER_CHECK(std::isfinite(s.radius_min_m) && std::isfinite(s.radius_max_m) && s.radius_min_m > 0 &&
                     s.radius_min_m <= s.radius_max_m,
                 where, "need finite 0 < radius_min_m <= radius_max_m");
    FEELER_CHECK(!s.viewpoint || s.viewpoint->allFinite(), where, "viewpoint must be finite");
    FEELER_CHECK(s.min_cap_spread >= 0 && s.min_cap_spread <= 1, where, "min_cap_spread must lie in [0, 1]");
    FEELER_CHECK(!s.sample_radius_m || (std::isfinite(*s.sample_radius_m) && *s.sample_radius_m > 0), where,
                 "sample_radius_m must be finite and > 0");
    FEELER_CHECK(!s.known_radius_m || (*s.known_radius_m >= s.radius_min_m && *s.known_radius_m <= s.radius_max_m),
                 where, "known_radius_m must lie within [radius_min_m, radius_max_m]");
  }
  explicit SphereModel(std::span<const Point3<S>> points) : SphereModel(points, Settings{}) {}

  const Settings& settings() const { return s_; }
  std::size_t size() const { return points_.size(); }

  std::optional<Params> fit(std::span<const std::uint32_t> sample) const {
    const auto sphere =
        detail::sphere_through(points_[sample[0]], points_[sample[1]], points_[sample[2]], points_[sample[3]]);
    if (!sphere || !within_limits(sphere->radius_m)) return std::nullopt;
    return to_params(*sphere);
  }

  double distance(const Params& sphere, std::size_t i) const {
    const Point3<S> radial = points_[i] - sphere.center;
    const S length = radial.norm();
    if (s_.viewpoint) {
      const Point3<S> to_view = *s_.viewpoint - points_[i];
      if (radial.dot(to_view) < S(-0.2) * length * to_view.norm()) return std::numeric_limits<double>::infinity();
    }
    return std::abs(double(length) - double(sphere.radius_m));
  }

  /// The cap-coverage test (only with a viewpoint).
  bool accept(const Params& sphere, std::span<const std::uint32_t> inliers) const {
    if (!s_.viewpoint || inliers.empty()) return true;
    const Eigen::Vector3d c = sphere.center.template cast<double>();
    const Eigen::Vector3d w = (s_.viewpoint->template cast<double>() - c).normalized();
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (std::uint32_t i : inliers) {
      const Eigen::Vector3d u = (points_[i].template cast<double>() - c).normalized();
      const Eigen::Vector3d across = u - u.dot(w) * w;
      moment += across * across.transpose();
    }
    moment /= double(inliers.size());
    // Eigenvalues ascending: the first is ~0 (along w), the second is the narrower spread.
    const Eigen::Vector3d ev =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moment, Eigen::EigenvaluesOnly).eigenvalues();
    return ev[1] >= double(s_.min_cap_spread);
  }

  /// Uniform or local minimal sample (see Settings::sample_radius_m).
  bool draw_sample(std::mt19937_64& rng, std::span<std::uint32_t> out) const {
    const auto n = static_cast<std::uint32_t>(points_.size());
    if (!s_.sample_radius_m) {
      detail::random_sample(rng, n, out);
      return true;
    }
    const S r2 = *s_.sample_radius_m * *s_.sample_radius_m;
    out[0] = detail::random_index(rng, n);
    for (std::size_t k = 1; k < out.size(); ++k) {
      bool found = false;
      for (int attempt = 0; attempt < 64 && !found; ++attempt) {
        const std::uint32_t candidate = detail::random_index(rng, n);
        found = (points_[candidate] - points_[out[0]]).squaredNorm() <= r2;
        for (std::size_t j = 0; j < k; ++j) found = found && out[j] != candidate;
        if (found) out[k] = candidate;
      }
      if (!found) return false;
    }
    return true;
  }

  /// Least squares on the inliers; nullopt if it fails or its radius leaves the limits.
  std::optional<Params> refine(const Params& sphere, std::span<const std::uint32_t> inliers) const {
    const auto known = s_.known_radius_m ? std::optional<double>(double(*s_.known_radius_m)) : std::nullopt;
    const auto refit = detail::sphere_least_squares<S>(
        points_, inliers, known, {sphere.center.template cast<double>(), double(sphere.radius_m)});
    if (!refit || !within_limits(refit->radius_m)) return std::nullopt;
    return to_params(*refit);
  }

 private:
  bool within_limits(double radius_m) const { return radius_m >= s_.radius_min_m && radius_m <= s_.radius_max_m; }
  Params to_params(const detail::SphereD& sphere) const {
    return {sphere.center.template cast<S>(), s_.known_radius_m ? *s_.known_radius_m : static_cast<S>(sphere.radius_m)};
  }

  std::span<const Point3<S>> points_;
  Settings s_;
};

static_assert(RansacModelWithAccept<SphereModel<float>> && RansacModelWithSampler<SphereModel<double>>);

/// RANSAC sphere over a contiguous cloud: one call for the common case.
template <std::floating_point S>
RansacResult<Sphere<S>> find_sphere(std::span<const Point3<S>> points, const typename SphereModel<S>::Settings& sphere,
                                    const Ransac& ransac, std::uint64_t seed) {
  return ransac.run(SphereModel<S>(points, sphere), seed);
}

template <std::floating_point S>
RansacResult<Sphere<S>> find_sphere(const Cloud<S>& points, const typename SphereModel<S>::Settings& sphere,
                                    const Ransac& ransac, std::uint64_t seed) {
  return find_sphere(std::span<const Point3<S>>(points), sphere, ransac, seed);
}

}  // namespace feeler
