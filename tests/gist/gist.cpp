// Gist on frames with a known voxel count, and the gate on sequences shaped like Table III.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "feeler/gist.hpp"

using namespace feeler;

namespace {
/// `voxels` cubes of 1 cm along x, each holding `per_voxel` points at distinct voxel-interior spots.
Cloud<float> frame(int voxels, int per_voxel) {
  Cloud<float> c;
  for (int v = 0; v < voxels; ++v)
    for (int k = 0; k < per_voxel; ++k) c.emplace_back(0.01f * float(v) + 0.002f + 0.0005f * float(k), 0.005f, 1.005f);
  return c;
}

/// Feeds ref + d for each Table III difference d (alternating sign); returns the 1-based
/// evaluation at which the gate opened, 0 if never.
std::size_t run(GistGate& gate, double reference, const std::vector<double>& differences) {
  gate.start(reference, 0.0);
  for (std::size_t i = 0; i < differences.size(); ++i)
    if (gate.update(reference + (i % 2 ? -differences[i] : differences[i]), double(i + 1))) return i + 1;
  return 0;
}
}  // namespace

TEST_CASE("gist = voxel count / finite point count") {
  GistMeter<float> meter;  // 1 cm leaf
  const Gist g = meter.measure(frame(40, 4));
  CHECK(g.voxel_count == 40);
  CHECK(g.point_count == 160);
  CHECK(g.value == doctest::Approx(0.25));
  Cloud<float> with_invalid = frame(10, 5);
  with_invalid.emplace_back(NAN, 0.f, 1.f);
  with_invalid.emplace_back(0.f, INFINITY, 1.f);
  const Gist h = meter.measure(with_invalid);  // the meter's buffers are reused
  CHECK(h.value == doctest::Approx(10.0 / 50.0));
  CHECK(h.points.non_finite == 2);
  const Gist coarse = GistMeter<float>({.leaf_size_m = 0.02f}).measure(frame(40, 4));
  CHECK(coarse.voxel_count == 20);
  const Gist none = meter.measure(Cloud<float>{{NAN, NAN, NAN}});
  CHECK(none.value == 0);
  CHECK(none.point_count == 0);
  CHECK_THROWS_AS(GistMeter<float>({.leaf_size_m = 0.f}), InvalidArgument);
}

TEST_CASE("gate on Table III sequences, rho = 0.03") {
  GistGate gate;  // rho 0.03
  CHECK(gate.settings().rho == 0.03);
  // Differences from the reference per evaluation, as in the paper's Table III.
  CHECK(run(gate, 0.20, {0.019, 0.013, 0.014, 0.055}) == 4);  // open space at the 4th
  CHECK(gate.opened_at_evaluation() == 4);
  CHECK(run(gate, 0.20, {0.011, 0.009, 0.021, 0.031}) == 4);  // a wall at the 4th
  CHECK(run(gate, 0.20, {0.020, 0.018, 0.008}) == 0);         // B: stuck, never
  CHECK_FALSE(gate.open());
  CHECK(gate.opened_at_evaluation() == 0);
  CHECK(run(gate, 0.20, {0.014, 0.059}) == 2);  // C: at the 2nd
  // The raw series for a plot.
  REQUIRE(gate.series().size() == 2);
  CHECK(gate.series()[0].difference == doctest::Approx(0.014));
  CHECK_FALSE(gate.series()[0].exceeded);
  CHECK(gate.series()[1].gist == doctest::Approx(0.20 - 0.059));
  CHECK(gate.series()[1].open);
}

TEST_CASE("the gate stays open until the next start, which takes a new reference") {
  GistGate gate;
  gate.start(0.1);
  CHECK(gate.update(0.2));
  CHECK(gate.update(0.1));  // back to the reference: still open, not evaluated
  CHECK_FALSE(gate.series().back().evaluated);
  gate.start(0.2);
  CHECK_FALSE(gate.open());
  CHECK(gate.series().empty());
  CHECK(gate.reference() == 0.2);
  CHECK(gate.update(Gist{0.2 + 0.031, 1, 1, {}}));
  GistGate exact({.rho = 0.25});  // binary-exact values: exactly rho is not a change, |d| > rho is
  exact.start(0.5);
  CHECK_FALSE(exact.update(0.75));
  CHECK_FALSE(exact.update(0.25));
  CHECK(exact.update(0.1875));
}

TEST_CASE("hysteresis: n consecutive evaluations over rho") {
  GistGate gate({.consecutive_frames = 2});
  gate.start(0.2);
  CHECK_FALSE(gate.update(0.26));  // over, 1 in a row
  CHECK_FALSE(gate.update(0.21));  // back: streak reset
  CHECK_FALSE(gate.update(0.26));
  CHECK(gate.update(0.14));  // over again, 2 in a row (either side)
  CHECK(gate.opened_at_evaluation() == 4);
}

TEST_CASE("minimum re-check interval: frames too soon are recorded, not evaluated") {
  GistGate gate({.min_interval_s = 1.0});
  gate.start(0.2, 0.0);
  CHECK_FALSE(gate.update(0.21, 0.0));  // first evaluation
  CHECK_FALSE(gate.update(0.30, 0.5));  // too soon: ignored although over rho
  CHECK_FALSE(gate.series().back().evaluated);
  CHECK(gate.evaluations() == 1);
  CHECK(gate.update(0.30, 1.0));  // 1 s after the last evaluation
  CHECK(gate.evaluations() == 2);
  CHECK(gate.series().size() == 3);
}

TEST_CASE("gate misuse is refused") {
  GistGate gate;
  CHECK_THROWS_AS(gate.update(0.1), InvalidArgument);  // no reference yet
  gate.start(0.1, 5.0);
  CHECK_THROWS_AS(gate.update(NAN, 6.0), InvalidArgument);
  CHECK_THROWS_AS(gate.update(0.1, 4.0), InvalidArgument);  // time going back
  CHECK_THROWS_AS(GistGate({.rho = -1}), InvalidArgument);
  CHECK_THROWS_AS(GistGate({.consecutive_frames = 0}), InvalidArgument);
}
