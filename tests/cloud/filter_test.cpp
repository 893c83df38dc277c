// finite, crop (Sphere, Box), crop_indices and transform against brute-force filters, for every model.
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"

namespace {

using feeler::test::finite3;
using feeler::test::Ref;

using feeler::test::check_counts;
using feeler::test::P3;

/// Brute-force filter: indices of finite points with inside(p), and the counts it implies.
template <class S, class Inside>
std::pair<std::vector<std::uint32_t>, feeler::FilterCounts> ref_filter(const Ref<S>& cloud, Inside inside) {
  std::vector<std::uint32_t> idx;
  feeler::FilterCounts c;
  c.input = cloud.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite3(cloud[i])) {
      ++c.non_finite;
    } else if (inside(cloud[i])) {
      idx.push_back(static_cast<std::uint32_t>(i));
      ++c.kept;
    } else {
      ++c.outside;
    }
  }
  return {idx, c};
}

/// A filter's counts partition its input: input == kept + non_finite + outside.
void check_filter_counts(const feeler::FilterCounts& got, const feeler::FilterCounts& want) {
  feeler::test::check_counts(got, want);
  CHECK(got.input == got.kept + got.non_finite + got.outside);
}

template <class M, class Region, class Inside>
void check_region(const Ref<typename M::Scalar>& ref, const Region& region, Inside inside) {
  using S = typename M::Scalar;
  const M model(ref);
  const auto [want_idx, want_counts] = ref_filter(ref, inside);

  const feeler::Filtered<S> cropped = feeler::crop(model.cloud(), region);
  check_filter_counts(cropped.counts, want_counts);
  REQUIRE(cropped.points.size() == want_idx.size());
  Ref<S> want_points;
  for (auto i : want_idx) want_points.push_back(ref[i]);
  CHECK(feeler::test::identical(cropped.points, want_points));  // copied exactly, in input order

  const feeler::FilteredIndices indices = feeler::crop_indices(model.cloud(), region);
  check_filter_counts(indices.counts, want_counts);
  CHECK(indices.indices == want_idx);

  // Determinism: the same input gives the identical output.
  CHECK(feeler::test::identical(feeler::crop(model.cloud(), region).points, cropped.points));
}

}  // namespace

TEST_CASE_TEMPLATE("finite, crop and crop_indices match a brute-force filter on seeded clouds", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const Ref<S> ref = feeler::test::random_cloud<S>(seed, {.n = 1500});
    SUBCASE("finite") {
      const M model(ref);
      const auto [want_idx, want_counts] = ref_filter(ref, [](const P3<S>&) { return true; });
      const auto f = feeler::finite(model.cloud());
      check_filter_counts(f.counts, want_counts);
      CHECK(f.counts.outside == 0);
      Ref<S> want;
      for (auto i : want_idx) want.push_back(ref[i]);
      CHECK(feeler::test::identical(f.points, want));
      check_region<M>(ref, feeler::Everywhere{}, [](const P3<S>&) { return true; });
    }
    SUBCASE("sphere") {
      const feeler::Sphere<S> sphere{.center = P3<S>(S(0.25), S(-0.125), S(0.5)), .radius_m = S(0.75)};
      check_region<M>(ref, sphere, [&](const P3<S>& p) {
        return feeler::test::dist2(p, sphere.center) <= sphere.radius_m * sphere.radius_m;
      });
    }
    SUBCASE("box") {
      const feeler::Box<S> box{.min = P3<S>(S(-0.5), S(-0.25), S(-1)), .max = P3<S>(S(0.5), S(0.75), S(0.125))};
      check_region<M>(ref, box, [&](const P3<S>& p) {
        for (int d = 0; d < 3; ++d)
          if (p[d] < box.min[d] || p[d] > box.max[d]) return false;
        return true;
      });
    }
  }
}

TEST_CASE_TEMPLATE("sphere and box are closed: points exactly on the surface are kept", S, float, double) {
  const Ref<S> ref = {P3<S>(S(0.5), 0, 0),
                      P3<S>(0, 0, S(-0.5)),
                      P3<S>(S(0.5), S(1e-3), 0),
                      P3<S>(0, 0, 0),
                      P3<S>(1, 1, 1),
                      P3<S>(-1, -1, -1),
                      P3<S>(1, 1, std::nextafter(S(1), S(2)))};
  const auto in_sphere = feeler::crop_indices(ref, feeler::Sphere<S>{.radius_m = S(0.5)});
  CHECK(in_sphere.indices == std::vector<std::uint32_t>{0, 1, 3});
  CHECK(in_sphere.counts.outside == 4);
  const auto in_box = feeler::crop_indices(ref, feeler::Box<S>{});  // [-1, 1]^3
  CHECK(in_box.indices == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5});
  // A zero-radius sphere keeps exactly the points at its centre, and a degenerate box its corner.
  CHECK(feeler::crop(ref, feeler::Sphere<S>{.radius_m = 0}).points.size() == 1);
  CHECK(feeler::crop(ref, feeler::Box<S>{.min = P3<S>(1, 1, 1), .max = P3<S>(1, 1, 1)}).points.size() == 1);
}

TEST_CASE_TEMPLATE("filters on empty, single-point, all-NaN and Inf-containing clouds", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const feeler::Sphere<S> sphere{.radius_m = 10};
  {
    const M empty(Ref<S>{});
    const auto f = feeler::finite(empty.cloud());
    CHECK(f.points.empty());
    CHECK(f.counts.input == 0);
    CHECK(feeler::crop_indices(empty.cloud(), sphere).indices.empty());
  }
  {
    const M single(Ref<S>{P3<S>(1, 2, 3)});
    const auto f = feeler::crop(single.cloud(), sphere);
    REQUIRE(f.points.size() == 1);
    CHECK(f.points[0] == P3<S>(1, 2, 3));
  }
  {
    const M all_nan(Ref<S>(50, P3<S>(nan, nan, nan)));
    const auto f = feeler::crop(all_nan.cloud(), sphere);
    CHECK(f.points.empty());
    CHECK(f.counts.non_finite == 50);
    CHECK(f.counts.kept == 0);
  }
  {
    // Each coordinate alone being NaN or +-Inf makes the point non-finite (Inf is never "inside").
    const M mixed(Ref<S>{P3<S>(inf, 0, 0), P3<S>(0, -inf, 0), P3<S>(0, 0, nan), P3<S>(0, 0, 0), P3<S>(inf, inf, inf)});
    const auto f = feeler::crop_indices(mixed.cloud(), feeler::Box<S>{});
    CHECK(f.indices == std::vector<std::uint32_t>{3});
    CHECK(f.counts.non_finite == 4);
    CHECK(feeler::finite(mixed.cloud()).points.size() == 1);
  }
}

TEST_CASE_TEMPLATE("huge finite coordinates are outside, never non-finite (squared distance may overflow)", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S big = std::numeric_limits<S>::max() / 2, inf = std::numeric_limits<S>::infinity();
  const Ref<S> ref = {P3<S>(big, 0, 0),
                      P3<S>(0, -big, big),
                      P3<S>(S(1e5), S(-1e5), S(1e5)),
                      P3<S>(0, 0, 0),
                      P3<S>(inf, 0, 0),
                      P3<S>(S(1e30), 0, 0),
                      P3<S>(std::numeric_limits<S>::quiet_NaN(), 0, 0),
                      P3<S>(S(0.5), 0, 0)};
  const M model(ref);
  for (S radius : {S(1), S(2e5)}) {
    CAPTURE(radius);
    const feeler::Sphere<S> sphere{.radius_m = radius};
    check_region<M>(ref, sphere,
                    [&](const P3<S>& p) { return feeler::test::dist2(p, sphere.center) <= radius * radius; });
    const auto f = feeler::crop_indices(model.cloud(), sphere);
    CHECK(f.counts.non_finite == 2);
    CHECK(f.counts.outside == (radius == 1 ? 4u : 3u));
  }
  check_region<M>(ref, feeler::Box<S>{}, [](const P3<S>& p) { return p.cwiseAbs().maxCoeff() <= 1; });
}

TEST_CASE_TEMPLATE("region validation: bad spheres and boxes throw", S, float, double) {
  const Ref<S> ref = {P3<S>(0, 0, 0)};
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_WITH_AS(feeler::crop(ref, feeler::Sphere<S>{.radius_m = -1}), doctest::Contains("radius_m"),
                       feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::crop(ref, feeler::Sphere<S>{.radius_m = nan}), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::crop(ref, feeler::Sphere<S>{.radius_m = std::numeric_limits<S>::infinity()}),
                  feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::crop_indices(ref, feeler::Sphere<S>{.center = P3<S>(nan, 0, 0)}), feeler::InvalidArgument);
  CHECK_THROWS_WITH_AS(feeler::crop(ref, feeler::Box<S>{.min = P3<S>(0, 2, 0), .max = P3<S>(1, 1, 1)}),
                       doctest::Contains("Box"), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::crop(ref, feeler::Box<S>{.min = P3<S>(0, nan, 0)}), feeler::InvalidArgument);
}

TEST_CASE_TEMPLATE("a sphere whose squared radius overflows is refused: infinite points never pass a crop", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const S root_max = std::sqrt(std::numeric_limits<S>::max());  // about 1.8e19 for float
  const Ref<S> ref = {P3<S>(inf, 0, 0), P3<S>(0, -inf, 0),    P3<S>(0, 0, nan),
                      P3<S>(1, 2, 3),   P3<S>(inf, inf, inf), P3<S>(root_max / 4, 0, 0)};
  const M model(ref);
  // radius^2 = Inf would make d^2 = Inf <= r^2 true for the infinite points: refused.
  for (S radius : {S(2) * root_max, std::is_same_v<S, float> ? S(1e20) : S(1e155), std::numeric_limits<S>::max()}) {
    CAPTURE(radius);
    const feeler::Sphere<S> huge{.radius_m = radius};
    CHECK_THROWS_WITH_AS(feeler::crop(model.cloud(), huge), doctest::Contains("radius_m^2"), feeler::InvalidArgument);
    CHECK_THROWS_AS(feeler::crop_indices(model.cloud(), huge), feeler::InvalidArgument);
    const feeler::ReachAboveGround<S> reach{huge, feeler::GroundPlane<S>::level(S(0.3)), S(0.02)};
    CHECK_THROWS_WITH_AS(feeler::crop(model.cloud(), reach), doctest::Contains("radius_m^2"), feeler::InvalidArgument);
    feeler::VoxelGrid<S> voxels;
    CHECK_THROWS_AS(voxels.downsample(model.cloud(), huge), feeler::InvalidArgument);
  }
  // Just below the bound the crop is defined: exactly the finite points are kept, the rest non-finite.
  const feeler::Sphere<S> largest{.radius_m = root_max * S(0.99)};
  const auto f = feeler::crop_indices(model.cloud(), largest);
  CHECK(f.indices == std::vector<std::uint32_t>{3, 5});
  CHECK(f.counts.non_finite == 4);
  CHECK(f.counts.outside == 0);
  const feeler::ReachAboveGround<S> reach{largest, feeler::GroundPlane<S>::level(S(1e9)), S(0)};
  CHECK(feeler::crop_indices(model.cloud(), reach).indices == std::vector<std::uint32_t>{3, 5});
}

TEST_CASE_TEMPLATE("transform applies R p + t to the finite points, in input order", M, FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const Ref<S> ref = feeler::test::random_cloud<S>(7, {.n = 800, .half_extent_m = 3});
  const M model(ref);
  // An independent rotation: Rodrigues' formula from an axis and an angle, in double.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const double angle = 0.7;
  Eigen::Matrix3d K;
  K << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() + std::sin(angle) * K + (1 - std::cos(angle)) * K * K;
  const Eigen::Vector3d t(0.3, -1.25, 2);
  feeler::Isometry3<S> T = feeler::Isometry3<S>::Identity();
  T.linear() = R.cast<S>();
  T.translation() = t.cast<S>();

  const auto out = feeler::transform(model.cloud(), T);
  const auto [want_idx, want_counts] = ref_filter(ref, [](const P3<S>&) { return true; });
  check_filter_counts(out.counts, want_counts);
  REQUIRE(out.points.size() == want_idx.size());
  const double tol = std::is_same_v<S, float> ? 2e-5 : 1e-12;
  for (std::size_t k = 0; k < want_idx.size(); ++k) {
    const Eigen::Vector3d want = R * ref[want_idx[k]].template cast<double>() + t;
    CHECK((out.points[k].template cast<double>() - want).norm() < tol * (1 + want.norm()));
  }
  CHECK(feeler::test::identical(feeler::transform(model.cloud(), T).points, out.points));

  // The identity maps every finite point to itself exactly.
  CHECK(feeler::test::identical(feeler::transform(model.cloud(), feeler::Isometry3<S>::Identity()).points,
                                feeler::finite(model.cloud()).points));
  feeler::Isometry3<S> bad = T;
  bad.translation().x() = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_AS(feeler::transform(model.cloud(), bad), feeler::InvalidArgument);
}
