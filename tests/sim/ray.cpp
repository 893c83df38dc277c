// Ray-primitive intersections against analytic values and a brute-force ray march.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "feeler/sim/detail/rng.hpp"
#include "feeler/sim/ray.hpp"
#include "support/draws.hpp"

using namespace feeler::sim;

namespace {

Eigen::Matrix3d rot_y(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

// Independent inside tests for the brute-force reference.
bool inside(const Eigen::Vector3d& p, const Box& b) {
  return ((b.rotation.transpose() * (p - b.center)).cwiseAbs().array() <= b.half_extents_m.array()).all();
}
bool inside(const Eigen::Vector3d& p, const Ellipsoid& e) {
  return (e.rotation.transpose() * (p - e.center)).cwiseQuotient(e.radii_m).squaredNorm() <= 1.0;
}
bool inside(const Eigen::Vector3d& p, const Cylinder& c) {
  const Eigen::Vector3d w = p - c.center;
  const double a = w.dot(c.axis);
  return std::abs(a) <= c.half_length_m && (w - a * c.axis).norm() <= c.radius_m;
}
bool inside(const Eigen::Vector3d& p, const Plane& pl) { return (p - pl.point).dot(pl.normal) <= 0; }

// First t in [0, t_max] where the ray is inside the solid, marching in steps of dt.
template <class S>
double march(const Ray& r, const S& s, double t_max, double dt) {
  for (double t = 0; t <= t_max; t += dt) {
    if (inside(r.origin + t * r.direction, s)) return t;
  }
  return -1;
}

Eigen::Matrix3d random_rotation(detail::Rng& rng) { return feeler::test::random_quaternion(rng).toRotationMatrix(); }

template <class S>
void check_against_march(const S& shape, std::uint64_t seed) {
  detail::Rng rng(seed);
  int hits = 0, misses = 0;
  for (int k = 0; k < 300; ++k) {
    // Rays from a shell 3 m out aimed near the centre: hits, misses and grazes.
    const Eigen::Vector3d o = feeler::test::normal3(rng).normalized() * 3.0;
    const Eigen::Vector3d aim = feeler::test::uniform3(rng, -0.6, 0.6);
    const Ray r{o, (aim - o).normalized()};
    const double dt = 1e-3;
    const double ref = march(r, shape, 6.0, dt);
    const auto t = intersect(r, shape);
    if (ref < 0) {
      // The march can step over a graze thinner than dt; then the analytic hit must be a graze.
      if (t) CHECK(march(Ray{r.origin + (*t - 2 * dt) * r.direction, r.direction}, shape, 4 * dt, 1e-6) >= 0);
      ++misses;
    } else {
      REQUIRE(t.has_value());
      CHECK(*t <= ref + 1e-9);
      CHECK(*t >= ref - dt - 1e-9);
      ++hits;
    }
  }
  CHECK(hits > 30);  // the fixture exercises both outcomes
  CHECK(misses > 30);
}

}  // namespace

TEST_CASE("plane: hit, parallel, behind") {
  const Plane p{{0, 0, 2}, {0, 0, -1}};
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 1}}, p) == doctest::Approx(2.0));
  CHECK(*intersect(Ray{{0, 0, 0}, {0.5, 0.2, 1}}, p) == doctest::Approx(2.0));  // t is depth for z = 1
  CHECK_FALSE(intersect(Ray{{0, 0, 0}, {1, 0, 0}}, p).has_value());
  CHECK_FALSE(intersect(Ray{{0, 0, 0}, {0, 0, -1}}, p).has_value());
  CHECK_FALSE(intersect(Ray{{0, 0, 0}, {0, 0, 1}}, p, 2.5).has_value());  // t_min beyond the plane
}

TEST_CASE("ellipsoid: sphere, rotated ellipsoid, from inside") {
  const Ellipsoid sphere{{0, 0, 5}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(1)};
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 1}}, sphere) == doctest::Approx(4.0));
  CHECK(*intersect(Ray{{0.5, 0, 0}, {0, 0, 1}}, sphere) == doctest::Approx(5.0 - std::sqrt(0.75)));
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 2}}, sphere) == doctest::Approx(2.0));  // t in direction units
  CHECK_FALSE(intersect(Ray{{1.01, 0, 0}, {0, 0, 1}}, sphere).has_value());
  // Radii (2, 1, 0.5) turned 90 degrees about y: its 2 m axis now lies along z.
  const Ellipsoid e{{0, 0, 5}, rot_y(std::numbers::pi / 2), {2, 1, 0.5}};
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 1}}, e) == doctest::Approx(3.0));
  CHECK(*intersect(Ray{{0, 0, 5}, {0, 0, 1}}, e) == doctest::Approx(2.0));  // inside: the exit
  CHECK(*intersect(Ray{{0, 0, 0}, {1, 0, 0}}, Ellipsoid{{3, 0, 0}, rot_y(std::numbers::pi / 2), {2, 1, 0.5}}) ==
        doctest::Approx(2.5));
}

TEST_CASE("box: axis aligned, rotated, from inside, miss") {
  const Box b{{0, 0, 10}, Eigen::Matrix3d::Identity(), {1, 2, 3}};
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 1}}, b) == doctest::Approx(7.0));
  CHECK(*intersect(Ray{{0, 0, 10}, {0, 0, 1}}, b) == doctest::Approx(3.0));
  CHECK(*intersect(Ray{{0.9, 1.9, 0}, {0, 0, 1}}, b) == doctest::Approx(7.0));
  CHECK_FALSE(intersect(Ray{{1.1, 0, 0}, {0, 0, 1}}, b).has_value());
  // A unit cube turned 45 degrees about y shows its vertical edge, sqrt(2)/2... from the centre.
  const Box d{{0, 0, 10}, rot_y(std::numbers::pi / 4), {0.5, 0.5, 0.5}};
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 1}}, d) == doctest::Approx(10 - std::sqrt(0.5)));
  CHECK(*intersect(Ray{{0.2, 0, 0}, {0, 0, 1}}, d) == doctest::Approx(10 - std::sqrt(0.5) + 0.2));
  CHECK_FALSE(intersect(Ray{{0.71, 0, 0}, {0, 0, 1}}, d).has_value());
}

TEST_CASE("cylinder: side, caps, tilted axis, miss") {
  const Cylinder c{{0, 0, 5}, {0, 1, 0}, 0.5, 1.0};
  CHECK(*intersect(Ray{{0, 0, 0}, {0, 0, 1}}, c) == doctest::Approx(4.5));
  CHECK(*intersect(Ray{{0.3, 0.9, 0}, {0, 0, 1}}, c) == doctest::Approx(5 - std::sqrt(0.25 - 0.09)));
  CHECK_FALSE(intersect(Ray{{0, 1.01, 0}, {0, 0, 1}}, c).has_value());         // passes beyond the cap
  CHECK(*intersect(Ray{{0.2, -5, 5}, {0, 1, 0}}, c) == doctest::Approx(4.0));  // hits the top cap
  CHECK(*intersect(Ray{{0, 0, 5}, {0, 1, 0}}, c) == doctest::Approx(1.0));     // inside: exits a cap
  const Cylinder lying{{0, 0, 5}, {1, 0, 0}, 0.5, 1.0};
  CHECK(*intersect(Ray{{0.9, 0, 0}, {0, 0, 1}}, lying) == doctest::Approx(4.5));
  CHECK_FALSE(intersect(Ray{{1.1, 0, 0}, {0, 0, 1}}, lying).has_value());
}

TEST_CASE("every primitive agrees with a brute-force march on random rays") {
  detail::Rng rng(11);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix3d R = random_rotation(rng);
    check_against_march(Box{{0.1, -0.1, 0.2}, R, {0.5, 0.3, 0.7}}, 100 + k);
    check_against_march(Ellipsoid{{0.1, -0.1, 0.2}, R, {0.6, 0.3, 0.4}}, 200 + k);
    check_against_march(Cylinder{{0.1, -0.1, 0.2}, R.col(0), 0.35, 0.6}, 300 + k);
  }
}

TEST_CASE("bounds contain the solid and are tight") {
  detail::Rng rng(5);
  const Eigen::Matrix3d R = random_rotation(rng);
  const Shape shapes[] = {Box{{1, 2, 3}, R, {0.5, 0.3, 0.7}}, Ellipsoid{{1, 2, 3}, R, {0.6, 0.3, 0.4}},
                          Cylinder{{1, 2, 3}, R.col(1), 0.35, 0.6}};
  for (const auto& s : shapes) {
    const Aabb box = bounds(s);
    REQUIRE(box.bounded);
    // Sample points in the box; those inside the solid must reach close to every face of the box.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    int outside_bounds = 0;
    for (int k = 0; k < 50000; ++k) {
      Eigen::Vector3d p;
      for (int i = 0; i < 3; ++i) p[i] = rng.uniform(box.min[i] - 0.05, box.max[i] + 0.05);
      const bool in = std::visit([&](const auto& sh) { return inside(p, sh); }, s);
      if (!in) continue;
      if (!((p.array() >= box.min.array() - 1e-12) && (p.array() <= box.max.array() + 1e-12)).all()) ++outside_bounds;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    CHECK(outside_bounds == 0);
    CHECK((lo - box.min).maxCoeff() < 0.05);
    CHECK((box.max - hi).maxCoeff() < 0.05);
  }
  CHECK_FALSE(bounds(Plane{}).bounded);
}

TEST_CASE("transformed moves the shape with the transform") {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(1, 0, 0)).rotate(rot_y(std::numbers::pi / 2));
  const Shape moved = transformed(Cylinder{{0, 0, 2}, {0, 0, 1}, 0.1, 0.5}, T);
  const auto& c = std::get<Cylinder>(moved);
  CHECK((c.center - Eigen::Vector3d(3, 0, 0)).norm() < 1e-12);
  CHECK((c.axis - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  const Shape moved_plane = transformed(Plane{{0, 0, 0}, {0, -1, 0}}, T);
  const auto& p = std::get<Plane>(moved_plane);
  CHECK((p.point - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK((p.normal - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);
}
