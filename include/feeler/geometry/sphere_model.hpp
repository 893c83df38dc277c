// The sphere model for RANSAC (paper II.B: the antenna's spheroid end effector), free or known
// radius, with radius limits checked on every hypothesis and again after the least-squares refit.
// It reads any PointCloud in place (a Cloud, a StridedView, a pcl::PointCloud through the PCL
// adapter) and counts inliers without a square root, four points at a time on float clouds.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/cloud/strided_view.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/geometry/detail/sphere_band.hpp"
#include "feeler/geometry/detail/sphere_fit.hpp"
#include "feeler/geometry/ransac.hpp"

namespace feeler {

/// SphereModel's settings (one type for every cloud type the model reads).
template <std::floating_point S>
struct SphereModelSettings {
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

/// Points on a sphere's surface. Params = feeler::Sphere<S> (center, radius_m); distance is
/// | |p - center| - radius_m |. The model views the points, it does not copy them: C is any
/// PointCloud of scalar S, held by reference (the cloud must outlive the model), or the default
/// StridedView<S>, held by value, which a span or any contiguous cloud converts to.
template <std::floating_point S = float, PointCloud C = StridedView<S>>
requires std::same_as<scalar_t<C>, S>
class SphereModel {
 public:
  using Params = Sphere<S>;
  using Settings = SphereModelSettings<S>;
  static constexpr std::size_t sample_size = 4;

  SphereModel(const C& cloud, const Settings& s) : cloud_(cloud), s_(s) { validate(s); }
  explicit SphereModel(const C& cloud) : SphereModel(cloud, Settings{}) {}
  SphereModel(std::span<const Point3<S>> points, const Settings& s) requires std::same_as<C, StridedView<S>>
      : SphereModel(view_of(points), s) {}
  explicit SphereModel(std::span<const Point3<S>> points) requires std::same_as<C, StridedView<S>>
      : SphereModel(view_of(points), Settings{}) {}

  const Settings& settings() const { return s_; }
  std::size_t size() const { return feeler::size(cloud_); }

  std::optional<Params> fit(std::span<const std::uint32_t> sample) const {
    const auto sphere = detail::sphere_through(at(sample[0]), at(sample[1]), at(sample[2]), at(sample[3]));
    if (!sphere || !within_limits(sphere->radius_m)) return std::nullopt;
    return to_params(*sphere);
  }

  /// The reference inlier measure; count_inliers and collect_inliers decide exactly as
  /// distance(sphere, i) <= threshold does.
  double distance(const Params& sphere, std::size_t i) const {
    const Point3<S> p = at(i);
    const Point3<S> radial = p - sphere.center;
    const S length = radial.norm();
    if (s_.viewpoint) {
      const Point3<S> to_view = *s_.viewpoint - p;
      if (radial.dot(to_view) < S(-0.2) * length * to_view.norm()) return std::numeric_limits<double>::infinity();
    }
    return std::abs(double(length) - double(sphere.radius_m));
  }

  /// Points with distance <= threshold when there are more than to_beat; otherwise some number
  /// <= to_beat (the scan stops once the points left cannot lift the count above to_beat).
  /// Squared distances against the band's bounds (detail/sphere_band.hpp); four points at a
  /// time on float contiguous clouds.
  std::size_t count_inliers(const Params& sphere, double threshold, std::size_t to_beat) const {
    const auto band = detail::make_band(sphere.center, sphere.radius_m, threshold, s_.viewpoint);
    if constexpr (BlockCloud<C>) {
      return band.has_view ? count_blocks<true>(band, sphere, threshold, to_beat)
                           : count_blocks<false>(band, sphere, threshold, to_beat);
    } else {
      const std::size_t n = size();
      std::size_t count = 0;
      for (std::size_t i = 0; i < n; ++i) {
        count += decide(detail::classify(band, at(i)), sphere, threshold, i);
        if (count + (n - 1 - i) <= to_beat) break;
      }
      return count;
    }
  }

  /// The indices, ascending, of the points with distance <= threshold.
  void collect_inliers(const Params& sphere, double threshold, std::vector<std::uint32_t>& out) const {
    out.clear();
    const auto band = detail::make_band(sphere.center, sphere.radius_m, threshold, s_.viewpoint);
    if constexpr (BlockCloud<C>) {
      if (band.has_view) {
        collect_blocks<true>(band, sphere, threshold, out);
      } else {
        collect_blocks<false>(band, sphere, threshold, out);
      }
    } else {
      for (std::size_t i = 0; i < size(); ++i)
        if (decide(detail::classify(band, at(i)), sphere, threshold, i)) out.push_back(static_cast<std::uint32_t>(i));
    }
  }

  /// The cap-coverage test (only with a viewpoint).
  bool accept(const Params& sphere, std::span<const std::uint32_t> inliers) const {
    if (!s_.viewpoint || inliers.empty()) return true;
    const Eigen::Vector3d c = sphere.center.template cast<double>();
    const Eigen::Vector3d w = (s_.viewpoint->template cast<double>() - c).normalized();
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (std::uint32_t i : inliers) {
      const Eigen::Vector3d u = (at(i).template cast<double>() - c).normalized();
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
    const auto n = static_cast<std::uint32_t>(size());
    if (!s_.sample_radius_m) {
      detail::random_sample(rng, n, out);
      return true;
    }
    const S r2 = *s_.sample_radius_m * *s_.sample_radius_m;
    out[0] = detail::random_index(rng, n);
    const Point3<S> first = at(out[0]);
    for (std::size_t k = 1; k < out.size(); ++k) {
      bool found = false;
      for (int attempt = 0; attempt < 64 && !found; ++attempt) {
        const std::uint32_t candidate = detail::random_index(rng, n);
        found = (at(candidate) - first).squaredNorm() <= r2;
        for (std::size_t j = 0; j < k; ++j) found = found && out[j] != candidate;
        if (found) out[k] = candidate;
      }
      if (!found) return false;
    }
    return true;
  }

  /// Least squares on the inliers (in double); nullopt if it fails or its radius leaves the limits.
  std::optional<Params> refine(const Params& sphere, std::span<const std::uint32_t> inliers) const {
    const double known = s_.known_radius_m ? double(*s_.known_radius_m) : 0.0;
    const auto refit = detail::sphere_least_squares([this](std::uint32_t i) { return at(i); }, inliers, known,
                                                    {sphere.center.template cast<double>(), double(sphere.radius_m)});
    if (!refit || !within_limits(refit->radius_m)) return std::nullopt;
    return to_params(*refit);
  }

 private:
  /// A view is held by value (it is one), any other cloud by reference.
  using Held = std::conditional_t<std::same_as<C, StridedView<S>>, StridedView<S>, const C&>;

  static StridedView<S> view_of(std::span<const Point3<S>> points) {
    return {points.empty() ? nullptr : points.data()->data(), points.size(), sizeof(Point3<S>)};
  }

  static void validate(const Settings& s) {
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

  Point3<S> at(std::size_t i) const { return cloud_traits_t<C>::point(cloud_, i); }

  /// The band's verdict, with distance() deciding the points within rounding of an edge.
  bool decide(detail::BandVerdict v, const Params& sphere, double threshold, std::size_t i) const {
    return v == detail::BandVerdict::In || (v == detail::BandVerdict::Unsure && distance(sphere, i) <= threshold);
  }

  /// Unsure lanes of a block that distance() accepts, as lane bits.
  unsigned settle(unsigned unsure, const Params& sphere, double threshold, std::size_t i0) const {
    unsigned in = 0;
    for (unsigned m = unsure; m; m &= m - 1) {
      const int lane = lowest_lane(m);
      if (distance(sphere, i0 + std::size_t(lane)) <= threshold) in |= 1u << lane;
    }
    return in;
  }

  template <bool View>
  std::size_t count_blocks(const detail::SphereBand<S>& band, const Params& sphere, double threshold,
                           std::size_t to_beat) const {
    const detail::SphereBandLanes lanes(band);
    const std::size_t n = size();
    std::size_t count = 0;
    for_each_block_from(cloud_, 0, [&](std::size_t i0, const PointBlock& b, unsigned) FEELER_ALWAYS_INLINE {
      const detail::BlockVerdict v = detail::classify_block<View>(lanes, b);
      unsigned in = v.in;
      if (v.unsure) [[unlikely]]
        in |= settle(v.unsure, sphere, threshold, i0);
      count += detail::popcount4(in);
      const std::size_t left = i0 + 4 < n ? n - (i0 + 4) : 0;
      return count + left > to_beat;  // else the rest cannot lift the count above to_beat
    });
    return count;
  }

  template <bool View>
  void collect_blocks(const detail::SphereBand<S>& band, const Params& sphere, double threshold,
                      std::vector<std::uint32_t>& out) const {
    const detail::SphereBandLanes lanes(band);
    for_each_block(cloud_, [&](std::size_t i0, const PointBlock& b, unsigned) FEELER_ALWAYS_INLINE {
      const detail::BlockVerdict v = detail::classify_block<View>(lanes, b);
      unsigned in = v.in;
      if (v.unsure) [[unlikely]]
        in |= settle(v.unsure, sphere, threshold, i0);
      for (unsigned m = in; m; m &= m - 1) out.push_back(static_cast<std::uint32_t>(i0 + lowest_lane(m)));
    });
  }

  bool within_limits(double radius_m) const { return radius_m >= s_.radius_min_m && radius_m <= s_.radius_max_m; }
  Params to_params(const detail::SphereD& sphere) const {
    return {sphere.center.template cast<S>(), s_.known_radius_m ? *s_.known_radius_m : static_cast<S>(sphere.radius_m)};
  }

  Held cloud_;
  Settings s_;
};

/// A model over `cloud` in place: contiguous clouds through a StridedView (one instantiation
/// for every contiguous type), others through their own traits.
template <PointCloud C>
auto sphere_model(const C& cloud, const SphereModelSettings<scalar_t<C>>& s) {
  if constexpr (ContiguousCloud<C>) {
    return SphereModel<scalar_t<C>>(strided(cloud), s);
  } else {
    return SphereModel<scalar_t<C>, C>(cloud, s);
  }
}

static_assert(RansacModelWithAccept<SphereModel<float>> && RansacModelWithSampler<SphereModel<double>>);
static_assert(RansacModelWithCount<SphereModel<float>> && RansacModelWithCount<SphereModel<double>>);

/// RANSAC sphere over a span of points: one call for the common case.
template <std::floating_point S>
RansacResult<Sphere<S>> find_sphere(std::span<const Point3<S>> points, const SphereModelSettings<S>& sphere,
                                    const Ransac& ransac, std::uint64_t seed) {
  return ransac.run(SphereModel<S>(points, sphere), seed);
}

/// RANSAC sphere over any PointCloud (a Cloud, a StridedView, a pcl::PointCloud ...), read in place.
template <PointCloud C>
RansacResult<Sphere<scalar_t<C>>> find_sphere(const C& cloud, const SphereModelSettings<scalar_t<C>>& sphere,
                                              const Ransac& ransac, std::uint64_t seed) {
  return ransac.run(sphere_model(cloud, sphere), seed);
}

}  // namespace feeler
