// The whole planner: spacing, cutoff, order, shift and reachability on hand-built objects, and
// its invariances (input order, confidence monotonicity).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "feeler/planner.hpp"
#include "fixtures.hpp"

using namespace feeler;

namespace {
// The sparse bush of scoring.cpp; scores by hand: P0 0.8553, P1 0.8523, P2 0.4231, P3 0.4, P4 0.2115.
const Cloud<double> kBush = {
    {0.00, 0.30, 0.60}, {0.03, 0.30, 0.60}, {0.20, 0.20, 0.60}, {-0.20, 0.20, 0.60}, {0.01, 0.00, 0.60}};
const Point3<double> kBushCentroid(0.008, 0.2, 0.6);

std::vector<std::uint32_t> target_indices(const Plan<double>& p) {
  std::vector<std::uint32_t> out;
  for (const auto& t : p.targets) out.push_back(t.index);
  return out;
}
const CutCandidate<double>& cut_of(const Plan<double>& p, std::uint32_t index) {
  for (const auto& c : p.cut)
    if (c.index == index) return c;
  FAIL("no cut entry for " << index);
  return p.cut.front();
}
}  // namespace

TEST_CASE("sparse bush, default settings: one target, the rest cut with reasons") {
  const HapticPlanner<double> planner;
  const Plan<double> plan = planner.plan(kBush, 0.0);
  CHECK(plan.cutoff == doctest::Approx(0.5));  // max(floor 0.5, 0.8 * 0)
  REQUIRE(target_indices(plan) == std::vector<std::uint32_t>{0});
  CHECK(plan.cut.size() == 4);
  CHECK(cut_of(plan, 1).reason == CutReason::TooClose);  // 3 cm from P0, which scores higher
  CHECK(cut_of(plan, 1).conflict == 0);
  for (std::uint32_t i : {2u, 3u, 4u}) CHECK(cut_of(plan, i).reason == CutReason::BelowCutoff);
  CHECK(plan.cut.front().index == 1);  // best score first
  CHECK(plan.cut_count(CutReason::BelowCutoff) == 3);

  const ProbeTarget<double>& t = plan.targets[0];
  CHECK(t.score == doctest::Approx(0.8553).epsilon(1e-3));
  CHECK(t.height_score == doctest::Approx(1));
  CHECK(t.density_score == doctest::Approx(1));
  // Shifted 5 cm along (centroid - P0) / |centroid - P0|, |.| = sqrt(0.008^2 + 0.1^2).
  const double d0 = std::sqrt(0.008 * 0.008 + 0.01);
  CHECK(t.position_A.x() == doctest::Approx(0.05 * 0.008 / d0));
  CHECK(t.position_A.y() == doctest::Approx(0.30 - 0.05 * 0.1 / d0));
  CHECK(t.position_A.z() == doctest::Approx(0.60));
  CHECK((t.position_A - t.surface_point_A).norm() == doctest::Approx(0.05));
  CHECK((AntennaKinematics::forward(t.joints) - t.position_A).norm() < 1e-12);
  REQUIRE(plan.approach.has_value());
  CHECK(plan.approach->pan_rad == t.joints.pan_rad);
  CHECK(plan.approach->extension_m == t.joints.extension_m);
}

TEST_CASE("sparse bush, low cutoff: spacing, order rightmost then nearest, shifts, approach") {
  PlannerSettings<double> s;
  s.score_floor = 0;
  s.alpha = 0.8;
  const Plan<double> plan = HapticPlanner<double>(s).plan(kBush, 0.25);  // cutoff 0.8 * 0.25 = 0.2
  CHECK(plan.cutoff == doctest::Approx(0.2));
  // Shifted x: P2 0.15, P0 0.004, P3 -0.15, P4 0.0095. Rightmost P2; nearest to it P0 (d^2 0.0238
  // vs 0.0422 for P4); from P0, P3 (0.0262 vs 0.04); then P4.
  CHECK(target_indices(plan) == std::vector<std::uint32_t>{2, 0, 3, 4});
  CHECK(cut_of(plan, 1).reason == CutReason::TooClose);
  CHECK(plan.targets[0].position_A.x() == doctest::Approx(0.15));
  CHECK(plan.targets[2].position_A.x() == doctest::Approx(-0.15));
  for (const auto& t : plan.targets) {
    CHECK((t.position_A - t.surface_point_A).norm() == doctest::Approx(0.05));
    // the shift points at the centroid: the remaining offset is parallel to the one before
    const Point3<double> before = kBushCentroid - t.surface_point_A, after = kBushCentroid - t.position_A;
    CHECK(before.normalized().dot(after.normalized()) == doctest::Approx(1));
  }
  double furthest = 0;
  for (const auto& t : plan.targets) furthest = std::max(furthest, t.joints.extension_m);
  REQUIRE(plan.approach.has_value());
  CHECK(plan.approach->extension_m == furthest);
  CHECK(plan.approach->pan_rad == plan.targets[0].joints.pan_rad);
  CHECK(plan.approach->tilt_rad == plan.targets[0].joints.tilt_rad);
}

TEST_CASE("points within the shift of the centroid land on it, once") {
  // Two points 6 cm apart (not too close), each 3 cm from their centroid (0, 0.2, 0.6): both shift
  // onto it; the tie in score goes to the smaller index, the other is the same target.
  const Cloud<double> pair = {{-0.03, 0.2, 0.6}, {0.03, 0.2, 0.6}};
  // Both score 0.4 (C_h = C_d = 0 on this flat, symmetric pair; C_rho = 1): floor 0 keeps them.
  const Plan<double> plan = HapticPlanner<double>({.score_floor = 0.0}).plan(pair, 0.0);
  REQUIRE(plan.targets.size() == 1);
  CHECK(plan.targets[0].index == 0);
  CHECK((plan.targets[0].position_A - Point3<double>(0, 0.2, 0.6)).norm() < 1e-12);
  REQUIRE(plan.cut.size() == 1);
  CHECK(plan.cut[0].reason == CutReason::SameTarget);
  CHECK(plan.cut[0].conflict == 0);
}

TEST_CASE("unreachable points are cut with the kinematic reason, never clamped") {
  const Cloud<double> c = {{0.0, 0.3, 1.5}, {0.0, 0.3, -0.5}, {0.0, 0.3, 0.6}, {0.0, 0.3, 0.62}, {0.0, 0.29, 1.55}};
  PlannerSettings<double> s;
  s.score_floor = 0;
  const Plan<double> plan = HapticPlanner<double>(s).plan(c, 0.0);
  CHECK(cut_of(plan, 0).reason == CutReason::Unreachable);
  CHECK(cut_of(plan, 0).reach == Reach::TooFar);
  CHECK(cut_of(plan, 1).reach == Reach::PanLimit);  // behind the joint
  CHECK(cut_of(plan, 4).reach == Reach::TooFar);
  // Points 2 and 3 are 2 cm apart: one target, the other too close.
  CHECK(plan.targets.size() == 1);
  for (const auto& t : plan.targets) CHECK(AntennaKinematics().within_limits(t.joints));
}

TEST_CASE("empty, all-invalid and single-point objects") {
  const HapticPlanner<float> planner;
  const Plan<float> empty = planner.plan(Cloud<float>{}, 0.5f);
  CHECK(empty.empty());
  CHECK_FALSE(empty.approach.has_value());
  CHECK(empty.cut.empty());

  const Plan<float> invalid = planner.plan(Cloud<float>{{NAN, 0, 1}, {0, INFINITY, 1}}, 0.5f);
  CHECK(invalid.empty());
  CHECK(invalid.points.non_finite == 2);
  CHECK(invalid.cut.empty());

  // One point 0.2 m above the ground: C_h = 1 - 0.2 / 0.2 = 0, C_d = 1 (d_max = 0), C_rho = 1:
  // C = 0.3 * 0 + 0.3 + 0.4 = 0.7. It is its own centroid, so the shift leaves it in place.
  const Plan<float> one = planner.plan(Cloud<float>{{NAN, 0, 0}, {0.1f, 0.1f, 0.5f}}, 0.0f);
  REQUIRE(one.targets.size() == 1);
  CHECK(one.targets[0].index == 1);
  CHECK(one.targets[0].score == doctest::Approx(0.7f));
  CHECK(one.targets[0].position_A == Point3<float>(0.1f, 0.1f, 0.5f));
  CHECK(one.points.non_finite == 1);
  CHECK(planner.plan(Cloud<float>{{0.1f, 0.1f, 0.5f}}, 1.0f).empty());  // cutoff 0.8 > 0.7
}

TEST_CASE("bad confidence and settings are refused") {
  const HapticPlanner<float> planner;
  CHECK_THROWS_AS(planner.plan(Cloud<float>{}, 1.5f), InvalidArgument);
  CHECK_THROWS_AS(planner.plan(Cloud<float>{}, NAN), InvalidArgument);
  CHECK_THROWS_AS(HapticPlanner<float>({.weight_height = 0.9f}), InvalidArgument);
  CHECK_THROWS_AS(HapticPlanner<float>({.spacing_m = -1}), InvalidArgument);
  CHECK_THROWS_AS(HapticPlanner<float>({.score_floor = 2}), InvalidArgument);
}

TEST_CASE_TEMPLATE("plan invariants on a random bush: spacing, cutoff, order, shift", S, float, double) {
  const Cloud<S> bush = test::random_bush<S>(1500, 7);
  PlannerSettings<S> s;
  s.score_floor = S(0.3);
  const Plan<S> plan = HapticPlanner<S>(s).plan(bush, S(0));
  REQUIRE(plan.targets.size() > 5);
  CHECK(plan.targets.size() + plan.cut.size() == bush.size());
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const auto& t = plan.targets[i];
    CHECK(t.score >= plan.cutoff);
    CHECK(double((t.position_A - t.surface_point_A).norm()) <= 0.05 + 1e-6);
    for (std::size_t j = 0; j < i; ++j)
      CHECK((plan.targets[j].surface_point_A - t.surface_point_A).squaredNorm() >= s.spacing_m * s.spacing_m);
  }
  for (const auto& c : plan.cut) {
    if (c.reason == CutReason::BelowCutoff) CHECK(c.score < plan.cutoff);
    if (c.reason == CutReason::TooClose) {
      const auto it =
          std::find_if(plan.targets.begin(), plan.targets.end(), [&](const auto& t) { return t.index == c.conflict; });
      REQUIRE(it != plan.targets.end());
      CHECK(it->score >= c.score);
      CHECK((it->surface_point_A - c.point_A).squaredNorm() < s.spacing_m * s.spacing_m);
    }
  }
  // Order, by brute force: the first has the largest x, each next is the nearest remaining.
  for (const auto& t : plan.targets) CHECK(t.position_A.x() <= plan.targets[0].position_A.x());
  for (std::size_t i = 1; i < plan.targets.size(); ++i) {
    const S d2 = (plan.targets[i].position_A - plan.targets[i - 1].position_A).squaredNorm();
    for (std::size_t j = i + 1; j < plan.targets.size(); ++j)
      CHECK((plan.targets[j].position_A - plan.targets[i - 1].position_A).squaredNorm() >= d2);
  }
}

TEST_CASE("plans do not depend on the input order") {
  const Cloud<float> bush = test::random_bush<float>(1200, 11);
  const auto perm = test::permutation(bush.size(), 5);
  Cloud<float> shuffled(bush.size());
  for (std::size_t i = 0; i < bush.size(); ++i) shuffled[i] = bush[perm[i]];
  const HapticPlanner<float> planner({.score_floor = 0.3f});
  const Plan<float> a = planner.plan(bush, 0.1f), b = planner.plan(shuffled, 0.1f);
  REQUIRE(a.targets.size() == b.targets.size());
  REQUIRE(a.targets.size() > 5);
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    CHECK(a.targets[i].surface_point_A == b.targets[i].surface_point_A);
    CHECK(perm[b.targets[i].index] == a.targets[i].index);
    CHECK(a.targets[i].score == b.targets[i].score);
  }
  using Key = std::tuple<float, float, float, int>;
  auto cuts = [](const Plan<float>& p) {
    std::set<Key> out;
    for (const auto& c : p.cut) out.insert({c.point_A.x(), c.point_A.y(), c.point_A.z(), int(c.reason)});
    return out;
  };
  CHECK(cuts(a) == cuts(b));
}

TEST_CASE("a more confident memory never gives a longer plan (alpha * c)") {
  const Cloud<float> bush = test::random_bush<float>(1500, 3);
  const HapticPlanner<float> planner({.score_floor = 0.0f, .alpha = 1.0f});
  std::vector<std::uint32_t> previous;
  std::size_t previous_size = bush.size() + 1;
  std::size_t first_size = 0;
  for (int k = 0; k <= 10; ++k) {
    const Plan<float> plan = planner.plan(bush, 0.1f * float(k));
    CHECK(plan.targets.size() <= previous_size);
    std::vector<std::uint32_t> idx;
    for (const auto& t : plan.targets) idx.push_back(t.index);
    std::sort(idx.begin(), idx.end());
    if (k > 0) CHECK(std::includes(previous.begin(), previous.end(), idx.begin(), idx.end()));  // nested
    if (k == 0) first_size = idx.size();
    previous = idx;
    previous_size = plan.targets.size();
  }
  CHECK(first_size > previous_size);  // c = 1 cuts something c = 0 kept
}

TEST_CASE("camera-frame input goes through T_antenna_camera and keeps indices") {
  const Cloud<double> bush_C = {{0.0, 0.1, 0.5}, {0.03, 0.1, 0.5}, {NAN, 0, 0}, {0.2, 0.0, 0.5}};
  Isometry3<double> T = Isometry3<double>::Identity();
  T.translation() = Eigen::Vector3d(0.0, 0.2, 0.1);
  Cloud<double> bush_A;
  for (const auto& p : bush_C) bush_A.push_back(T * p);
  const HapticPlanner<double> planner({.score_floor = 0.0});
  const Plan<double> a = planner.plan(bush_C, T, 0.0), b = planner.plan(bush_A, 0.0);
  REQUIRE(a.targets.size() == b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    CHECK(a.targets[i].index == b.targets[i].index);
    CHECK((a.targets[i].position_A - b.targets[i].position_A).norm() < 1e-12);
  }
  CHECK(a.points.non_finite == 1);
}

TEST_CASE("spacing 0 keeps every reachable point above the cutoff") {
  const Cloud<double> c = {{0.0, 0.3, 0.6}, {0.001, 0.3, 0.6}, {0.2, 0.25, 0.6}, {0.0, 0.3, 1.5}};
  const Plan<double> plan = HapticPlanner<double>({.spacing_m = 0.0, .score_floor = 0.0}).plan(c, 0.0);
  CHECK(plan.targets.size() == 3);  // the 1 mm neighbour is kept; only the far point goes
  REQUIRE(plan.cut.size() == 1);
  CHECK(plan.cut[0].index == 3);
  CHECK(plan.cut[0].reason == CutReason::Unreachable);
}

// Decided: points beyond kMaxPlannerCoordinateM are dropped, counted as outside; the rest plan as without them.
TEST_CASE_TEMPLATE("two finite points 1e20 m apart: scores stay finite and the others' plan is unchanged", S, float,
                   double) {
  const Cloud<S> bush = test::random_bush<S>(600, 13);
  Cloud<S> with_pair = bush;
  with_pair.emplace_back(S(5e19), S(0.2), S(0.6));  // appended: the bush's indices stay the same
  with_pair.emplace_back(S(-5e19), S(0.2), S(0.6));
  const HapticPlanner<S> planner({.score_floor = S(0.3)});
  const Plan<S> want = planner.plan(bush, S(0.1)), got = planner.plan(with_pair, S(0.1));
  REQUIRE(want.targets.size() > 3);
  CHECK(got.points.input == bush.size() + 2);
  CHECK(got.points.outside == 2);
  CHECK(got.points.kept == bush.size());
  CHECK(got.centroid_A == want.centroid_A);
  REQUIRE(got.targets.size() == want.targets.size());
  for (std::size_t i = 0; i < want.targets.size(); ++i) {
    CHECK(std::isfinite(got.targets[i].score));
    CHECK(got.targets[i].index == want.targets[i].index);
    CHECK(got.targets[i].position_A == want.targets[i].position_A);
    CHECK(got.targets[i].score == want.targets[i].score);
  }
  REQUIRE(got.cut.size() == want.cut.size());
  for (std::size_t i = 0; i < want.cut.size(); ++i) {
    CHECK(std::isfinite(got.cut[i].score));
    CHECK(got.cut[i].index == want.cut[i].index);
    CHECK(got.cut[i].reason == want.cut[i].reason);
  }
  // score_points itself refuses such points rather than return NaN scores.
  CHECK_THROWS_WITH_AS(score_points(Cloud<S>{{0, 0, 1}, {S(1e20), 0, 1}}, PlannerSettings<S>{}),
                       doctest::Contains("1e6 m"), InvalidArgument);
}

TEST_CASE("narrow joint limits: each candidate's reach and each target's joints are inverse() of its shifted point") {
  // Points spread across the limits in every direction, so that candidates fall on both sides of each; no
  // spacing and no floor, so that every reachable candidate is a target (or lands on the centroid).
  const AntennaKinematics kin({.pan_min_rad = -0.3, .pan_max_rad = 0.35, .tilt_min_rad = -0.25, .tilt_max_rad = 0.2});
  PlannerSettings<float> s;
  s.score_floor = 0;
  s.spacing_m = 0;
  std::mt19937_64 g(29);
  Cloud<float> object;
  for (int i = 0; i < 3000; ++i)
    object.push_back(AntennaKinematics::forward(
                         {test::uniform(g, -0.45, 0.5), test::uniform(g, -0.4, 0.35), test::uniform(g, 0.3, 1.1)})
                         .cast<float>());
  const HapticPlanner<float> planner(s, kin);
  for (const Threads exec : {Threads{1}, Threads{2}}) {
    CAPTURE(exec.count);
    const Plan<float> plan = planner.plan(object, level_ground_A(s), 0.0f, exec);
    std::vector<const ProbeTarget<float>*> target_of(object.size(), nullptr);
    std::vector<const CutCandidate<float>*> cut_of(object.size(), nullptr);
    for (const auto& t : plan.targets) target_of[t.index] = &t;
    for (const auto& c : plan.cut) cut_of[c.index] = &c;
    std::set<Reach> reasons;
    for (std::uint32_t i = 0; i < object.size(); ++i) {
      CAPTURE(i);
      const Point3<float> shifted = shift_toward(object[i], plan.centroid_A, s.shift_m);
      const IkResult want = kin.inverse(shifted);
      reasons.insert(want.reach);
      if (!want.ok()) {
        REQUIRE(cut_of[i] != nullptr);
        CHECK(cut_of[i]->reason == CutReason::Unreachable);
        CHECK(cut_of[i]->reach == want.reach);
      } else if (target_of[i] != nullptr) {
        CHECK(target_of[i]->position_A == shifted);
        CHECK(target_of[i]->joints.pan_rad == want.target.pan_rad);  // bit for bit
        CHECK(target_of[i]->joints.tilt_rad == want.target.tilt_rad);
        CHECK(target_of[i]->joints.extension_m == want.target.extension_m);
      } else {
        REQUIRE(cut_of[i] != nullptr);
        CHECK(cut_of[i]->reason == CutReason::SameTarget);
      }
    }
    // Both sides of the pan and tilt limits and beyond the extension occur.
    CHECK(reasons == std::set<Reach>{Reach::Ok, Reach::TooFar, Reach::PanLimit, Reach::TiltLimit});
    CHECK(plan.targets.size() > 100);
  }
}
