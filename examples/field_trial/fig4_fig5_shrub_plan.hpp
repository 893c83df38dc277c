// Fig. 4 and Fig. 5 (paper II.E-F): one haptic plan seen from the front, data set 1's shrub (d) at
// confidence 0: every point's score band, and the targets in the order the antenna visits them.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

inline Plan<float> shrub_plan_seed(const SeedContext& c) {
  return c.agent.planner().plan(c.data.set1[3].object, c.T(), c.agent.ground(), 0.0f);
}

/// The data range of a plan's points in the front view (antenna frame, height upward).
inline std::array<double, 4> front_view_range(const Plan<float>& plan) {
  std::array<double, 4> r = {1e9, -1e9, 1e9, -1e9};
  const auto grow = [&](const Point3<float>& q) {
    r[0] = std::min(r[0], double(q.x())), r[1] = std::max(r[1], double(q.x()));
    r[2] = std::min(r[2], double(-q.y())), r[3] = std::max(r[3], double(-q.y()));
  };
  for (const auto& c : plan.cut) grow(c.point_A);
  for (const auto& t : plan.targets) grow(t.surface_point_A), grow(t.position_A);
  return r;
}

/// The first seed's plan (`plan`) as Fig. 4 (scores) and Fig. 5 (path).
inline void write_plan_figures(Report& rep, const Plan<float>& plan) {
  const auto r = front_view_range(plan);
  const std::string seed = " (seed " + std::to_string(rep.seeds.front()) + ")";
  SvgPlot p("Fig. 4: probe scores on a shrub, front view" + seed, "x, antenna frame (m)", "height above joint (m)");
  p.equal_aspect();
  p.range(r[0], r[1], r[2], r[3]);
  for (const auto& c : plan.cut) p.point(c.point_A.x(), -c.point_A.y(), score_band_colour(c.score, plan.cutoff), 1.5);
  for (const auto& t : plan.targets)
    p.point(t.surface_point_A.x(), -t.surface_point_A.y(), score_band_colour(t.score, plan.cutoff), 4);
  p.legend("score in [0.9, 1.0]", score_band_colour(0.95, 0));
  p.legend("score in [0.7, 0.9)", score_band_colour(0.8, 0));
  p.legend("score in [0.5, 0.7)", score_band_colour(0.6, 0));
  p.legend("cut (below the cutoff or too close)", score_band_colour(0, 1));
  p.legend("large: a target", "black");
  p.write(rep.path("fig4_scores.svg"));

  SvgPlot q("Fig. 5: haptic plan path on a shrub, front view" + seed, "x, antenna frame (m)", "height above joint (m)");
  q.equal_aspect();
  q.range(r[0], r[1], r[2], r[3]);
  std::vector<std::pair<double, double>> path;
  for (const auto& t : plan.targets) path.emplace_back(t.position_A.x(), -t.position_A.y());
  for (const auto& c : plan.cut) q.point(c.point_A.x(), -c.point_A.y(), "#cccccc", 1.2);
  q.line(path, "#d62728");
  for (std::size_t i = 0; i < path.size(); ++i) {
    q.point(path[i].first, path[i].second, "#d62728", 3);
    q.text(path[i].first, path[i].second, std::to_string(i + 1));
  }
  q.legend("object voxels", "#cccccc");
  q.legend("targets in execution order", "#d62728", SvgPlot::Swatch::Line);
  q.write(rep.path("fig5_plan.svg"));
}

}  // namespace field_trial
