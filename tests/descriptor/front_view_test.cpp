// The front view (descriptor/front_view.hpp): the ridge depth-plane fit against a least-squares solve of the
// augmented system, per-point roughness and steps against a brute-force scan, and analytic planes.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <feeler/cloud/disc_grid.hpp>
#include <feeler/core/random.hpp>
#include <feeler/descriptor/front_view.hpp>
#include <limits>
#include <vector>

#include <Eigen/Dense>

using namespace feeler;

namespace front_view_test {

// The ridge fit as its own least-squares problem: minimise sum (d - c0 - a u - b v)^2 + n s^2 (a^2 + b^2), by a
// QR solve of the design matrix with two rows sqrt(n) s appended for the slopes (the intercept is not shrunk).
struct Reference {
  double a = 0, b = 0, rms = 0;
};
Reference reference_fit(const std::vector<ViewPoint>& pts, double s) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 2, 3);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n + 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ViewPoint& p = pts[static_cast<std::size_t>(i)];
    A(i, 0) = 1, A(i, 1) = p.across, A(i, 2) = p.height, y(i) = p.depth;
  }
  A(n, 1) = A(n + 1, 2) = std::sqrt(static_cast<double>(n)) * s;
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
  double ss = 0;
  for (Eigen::Index i = 0; i < n; ++i) ss += std::pow(y(i) - A.row(i).dot(c), 2);
  return {c(1), c(2), std::sqrt(ss / static_cast<double>(n))};
}

// Per point, by scanning every point: the neighbours within r across and in height (compared as front_view
// documents: in float, relative to the first point), their reference fit, and the nearest other point's depth
// step (lowest index on a tie).
FrontView brute_force(const std::vector<ViewPoint>& pts, double r, double s) {
  const auto flat = [&](std::size_t i, bool across) {
    return static_cast<float>(across ? pts[i].across - pts[0].across : pts[i].height - pts[0].height);
  };
  const float r2 = static_cast<float>(r) * static_cast<float>(r);
  FrontView out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::vector<ViewPoint> near;
    float best = std::numeric_limits<float>::infinity();
    std::size_t nearest = pts.size();
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const float du = flat(i, true) - flat(j, true), dv = flat(i, false) - flat(j, false);
      const float d2 = (du * du + dv * dv) + 0.0f * 0.0f;
      if (!(d2 < r2)) continue;
      near.push_back(pts[j]);
      if (j != i && d2 < best) best = d2, nearest = j;
    }
    if (near.size() >= 3) out.roughness.push_back(reference_fit(near, s).rms);
    if (nearest < pts.size()) out.step.push_back(std::abs(pts[nearest].depth - pts[i].depth));
  }
  return out;
}

// A shrub-like front: depths that wander by up to 0.3 m, 20 m from the sensor (sums relative to a point).
std::vector<ViewPoint> scattered(SplitMix64& g, std::size_t n) {
  std::vector<ViewPoint> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double depth = 20 + g.uniform(0, 0.3), height = g.uniform(0, 0.7), across = g.uniform(-0.5, 0.5);
    pts.push_back({across, height, depth});
  }
  return pts;
}

}  // namespace front_view_test

using namespace front_view_test;

TEST_CASE("the ridge depth-plane fit matches the augmented least-squares solve") {
  SplitMix64 g(11);
  for (double s : {0.0, 0.02, 0.1}) {
    CAPTURE(s);
    const std::vector<ViewPoint> pts = scattered(g, 60);
    DepthPlaneSums sums(pts[7]);
    for (const auto& p : pts) sums.add(p);
    const auto fit = sums.fit(s);
    const Reference ref = reference_fit(pts, s);
    CHECK(fit.slope_across == doctest::Approx(ref.a).epsilon(1e-9).scale(1e-9));
    CHECK(fit.slope_height == doctest::Approx(ref.b).epsilon(1e-9).scale(1e-9));
    CHECK(fit.rms_residual == doctest::Approx(ref.rms).epsilon(1e-7));
    double mean_residual = 0;
    for (const auto& p : pts) mean_residual += fit.residual(p);
    CHECK(std::abs(mean_residual) < 1e-9);  // the plane passes through the mean
  }
}

TEST_CASE("an exact plane: its slopes, no residual; one scan line: no steep plane") {
  // depth = 5 + 0.3 across - 0.8 height on a 5 cm grid, no ridge: exact.
  std::vector<ViewPoint> grid;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 14; ++j) grid.push_back({-0.5 + 0.05 * i, 0.05 * j, 5 + 0.3 * (-0.5 + 0.05 * i) - 0.04 * j});
  DepthPlaneSums sums(grid[0]);
  for (const auto& p : grid) sums.add(p);
  const auto exact = sums.fit(0);
  CHECK(exact.slope_across == doctest::Approx(0.3).epsilon(1e-9));
  CHECK(exact.slope_height == doctest::Approx(-0.8).epsilon(1e-9));
  CHECK(exact.rms_residual < 1e-7);
  // With the ridge s, each slope shrinks by var / (var + s^2) (across and height are uncorrelated on the grid).
  const double var_u = 0.05 * 0.05 * (21 * 21 - 1) / 12.0, var_v = 0.05 * 0.05 * (15 * 15 - 1) / 12.0;
  const auto ridge = sums.fit(0.02);
  CHECK(ridge.slope_across == doctest::Approx(0.3 * var_u / (var_u + 4e-4)).epsilon(1e-9));
  CHECK(ridge.slope_height == doctest::Approx(-0.8 * var_v / (var_v + 4e-4)).epsilon(1e-9));
  // One scan line 1 mm up and down, its depths jumping 20 cm at random: the ridge keeps the height slope small
  // and the jumps stay in the residual.
  SplitMix64 g(12);
  DepthPlaneSums line({0, 0, 0});
  std::vector<double> depths;
  for (int i = 0; i < 40; ++i) {
    const double d = g.uniform(0, 1) < 0.5 ? 10.0 : 10.2;
    line.add({-0.2 + 0.01 * i, 0.001 * (d - 10) / 0.2, d});  // height follows depth by a millimetre
    depths.push_back(d);
  }
  double mean = 0, var = 0;
  for (double d : depths) mean += d / 40;
  for (double d : depths) var += (d - mean) * (d - mean) / 40;
  CHECK(line.fit(0).rms_residual < 1e-6);                            // no ridge: the millimetre explains it all
  CHECK(line.fit(0.02).rms_residual > 0.9 * std::sqrt(var) - 1e-3);  // with it, the jumps remain
}

TEST_CASE("per-point roughness and steps match a brute-force scan") {
  SplitMix64 g(13);
  const std::vector<ViewPoint> pts = scattered(g, 300);
  // The grid's cells at 3 cm are a radius wide (a few points a disc: one pass), at 10 and 20 cm a third of it.
  const auto cells_per_radius = [](const std::vector<ViewPoint>& v, double r) {
    Cloud<float> flat;
    for (const ViewPoint& p : v) flat.emplace_back(float(p.across - v[0].across), float(p.height - v[0].height), 0.0f);
    return DiscGrid<float>(flat, float(r)).cells_per_radius();
  };
  for (double r : {0.03, 0.1, 0.2}) {
    CAPTURE(r);
    REQUIRE(cells_per_radius(pts, r) == (r < 0.05 ? 1 : 3));
    const FrontView fv = front_view(pts, r, 0.02), ref = brute_force(pts, r, 0.02);
    REQUIRE(fv.roughness.size() == ref.roughness.size());
    REQUIRE(fv.step.size() == ref.step.size());
    for (std::size_t i = 0; i < ref.roughness.size(); ++i)
      CHECK(fv.roughness[i] == doctest::Approx(ref.roughness[i]).epsilon(1e-6).scale(1e-9));
    for (std::size_t i = 0; i < ref.step.size(); ++i) CHECK(fv.step[i] == doctest::Approx(ref.step[i]).epsilon(1e-12));
  }
  // Dense, about 130 points a disc: most of a neighbourhood comes as whole grid cells, summed in one step.
  const std::vector<ViewPoint> dense = scattered(g, 3000);
  REQUIRE(cells_per_radius(dense, 0.1) == 3);
  const FrontView fv = front_view(dense, 0.1, 0.02), ref = brute_force(dense, 0.1, 0.02);
  REQUIRE(fv.roughness.size() == ref.roughness.size());
  REQUIRE(fv.step == ref.step);  // the same nearest point: the same bits
  double worst = 0;
  for (std::size_t i = 0; i < ref.roughness.size(); ++i)
    worst = std::max(worst, std::abs(fv.roughness[i] - ref.roughness[i]));
  MESSAGE("dense front view: roughness within " << worst << " m of the direct fit");
  CHECK(worst < 1e-12);
  // A smooth oblique front 1.5 m wide, no noise: the roughness of a plane, where the running sums' roundings
  // (they grow with the front's extent) show most.
  std::vector<ViewPoint> plane;
  for (int i = 0; i < 3000; ++i) {
    const double across = g.uniform(-0.75, 0.75), height = g.uniform(0, 1);
    plane.push_back({across, height, 20 + 0.3 * across + 0.5 * height});
  }
  REQUIRE(cells_per_radius(plane, 0.1) == 3);
  const FrontView smooth = front_view(plane, 0.1, 0.0), exact = brute_force(plane, 0.1, 0.0);
  REQUIRE(smooth.roughness.size() == exact.roughness.size());
  double worst_plane = 0;
  for (std::size_t i = 0; i < exact.roughness.size(); ++i)
    worst_plane = std::max(worst_plane, std::abs(smooth.roughness[i] - exact.roughness[i]));
  MESSAGE("smooth front: roughness within " << worst_plane << " m of the direct fit");
  CHECK(worst_plane < 1e-6);
  // Alone: no roughness, no step; two points: a step but no roughness (a plane needs three).
  CHECK(front_view({{0, 0, 1}}, 0.2, 0.02).step.empty());
  const FrontView two = front_view({{0, 0, 1}, {0.05, 0, 1.3}}, 0.2, 0.02);
  CHECK(two.roughness.empty());
  REQUIRE(two.step.size() == 2);
  CHECK(two.step[0] == doctest::Approx(0.3));
  CHECK(front_view({}, 0.2, 0.02).step.empty());
  CHECK_THROWS_AS(front_view(pts, 0.0, 0.02), InvalidArgument);
  CHECK_THROWS_AS(front_view(pts, 0.2, -1.0), InvalidArgument);
}
