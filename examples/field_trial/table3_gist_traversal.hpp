// Table III (paper III.D): the gist's distance from its reference at each evaluation while the robot traverses
// four objects, and whether the gate detects the change (or the robot gets stuck and relabels the object).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

inline constexpr double kPaperTable3[4][4] = {
    {0.019, 0.013, 0.014, 0.055}, {0.011, 0.009, 0.021, 0.031}, {0.020, 0.018, 0.008, -1}, {0.014, 0.059, -1, -1}};
inline constexpr bool kPaperTable3Detected[4] = {true, true, false, true};
inline constexpr double kTable3Step_m = 0.1;      // the robot's progression between evaluations
inline constexpr int kTable3MaxEvaluations = 12;  // per traversal

struct Table3Row {
  std::vector<double> differences;        // |gist - reference| per evaluation
  std::vector<double> stuck_differences;  // the same while stuck (no progress: not evaluated)
  bool detected = false, stuck = false, relabelled = false;
  Label first_label = Label::Unknown;
};
using Table3Seed = std::array<Table3Row, 4>;  ///< kTable3Cases' order

/// One of Table III's objects; are the same shrub patch, with open space or a wall behind.
struct Table3Case {
  const char* name;
  ObjectKind kind;
  sim::Backdrop backdrop;
  std::uint64_t offset;
};
inline constexpr std::array<Table3Case, 4> kTable3Cases = {{{"A-1", ObjectKind::ShrubPatch, sim::Backdrop::Open, 40001},
                                                            {"A-2", ObjectKind::ShrubPatch, sim::Backdrop::Wall, 40001},
                                                            {"B", ObjectKind::FlimsyCanes, sim::Backdrop::Open, 40002},
                                                            {"C", ObjectKind::Twigs, sim::Backdrop::Open, 40003}}};

/// Probe, drive up to the object's near side, take the gist's reference there, then evaluate after every
/// kTable3Step_m of progress until the gate opens; a robot that makes no progress is stuck (three tries). The
/// camera is where it is in every experiment: at the centre of the robot's front face.
inline Table3Row traverse(const SeedContext& c, const Table3Case& tc, std::uint64_t seed) {
  const sim::DepthCamera& camera = c.camera;
  PaperAgent agent = make_agent(c.T(), kNeverSkip, kAlpha);
  Table3Row row;
  const Encounter e = encounter(agent, camera, tc.kind, seed, tc.backdrop);
  sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
  row.first_label = agent.assess(e.frame, antenna, 0).label;
  sim::SimRobot robot(e.scene.world);
  const double near_z = e.scene.object.bounds().min.z();
  while (!robot.stuck() && robot.pose().z_m < near_z - 1e-6) robot.step(std::min(0.02, near_z - robot.pose().z_m));
  agent.begin_traversal(camera.render(e.scene.world, robot.T_world_camera(), seed * 29), 0);
  int attempts_stuck = 0;
  for (int i = 1; i <= kTable3MaxEvaluations && !row.detected; ++i) {
    const sim::StepResult moved = robot.step(kTable3Step_m);
    const Cloud<float> frame = camera.render(e.scene.world, robot.T_world_camera(), seed * 31 + std::uint64_t(i));
    if (moved.advanced_m > 1e-3) {  // an evaluation per progression step (paper II.G: "periodically")
      const TraverseStep s = agent.traverse_step(frame, i);
      row.differences.push_back(s.difference);
      row.detected = s.reassess;
      continue;
    }
    // No progress: nothing moved, so nothing is evaluated; the difference is recorded for the table.
    row.stuck = true;
    row.stuck_differences.push_back(std::abs(agent.gist(frame).value - agent.gate().reference()));
    if (++attempts_stuck == 3) break;
  }
  if (row.stuck) row.relabelled = agent.stuck(double(kTable3MaxEvaluations)).changed();
  return row;
}

inline Table3Seed table3_seed(const SeedContext& c) {
  Table3Seed rows;
  for (std::size_t i = 0; i < 4; ++i) rows[i] = traverse(c, kTable3Cases[i], c.seed_base + kTable3Cases[i].offset);
  return rows;
}

inline void write_table3_svg(Report& rep, const std::vector<std::vector<Stats>>& diff) {
  SvgPlot p("Table III: |gist - reference| while traversing", "evaluation", "|gist - reference|");
  double top = 0.06;
  for (const auto& c : diff)
    for (const Stats& s : c) top = std::max(top, s.mean + s.sd);
  p.range(0, kTable3MaxEvaluations, 0, top);
  for (std::size_t i = 0; i < 4; ++i) {
    std::vector<std::pair<double, double>> xy;
    for (std::size_t e = 0; e < diff[i].size(); ++e) {
      if (diff[i][e].n == 0) continue;
      const double x = double(e + 1) + 0.08 * (double(i) - 1.5);
      xy.emplace_back(x, diff[i][e].mean);
      p.error_bar(x, diff[i][e].mean, diff[i][e].sd, kColours[i]);
    }
    p.line(xy, kColours[i]);
    for (int e = 0; e < 4; ++e)
      if (kPaperTable3[i][e] >= 0) p.paper_point(e + 1, kPaperTable3[i][e], kColours[i]);
    p.legend(std::string("ours ") + kTable3Cases[i].name + " (mean +- sd)", kColours[i], SvgPlot::Swatch::Line);
  }
  p.line({{0, 0.03}, {kTable3MaxEvaluations, 0.03}}, "black", true);
  p.legend("paper (colour: the same object)", "black", SvgPlot::Swatch::Paper);
  p.legend("rho = 0.03", "black", SvgPlot::Swatch::Dashed);
  p.write(rep.path("table3_gist.svg"));
}

inline void report_table3(Report& rep, const std::vector<Table3Seed>& runs) {
  const std::size_t n = runs.size();
  std::printf(
      "\nTable III. |gist - reference| per evaluation, rho = 0.03 (paper | ours: mean +- sd over the seeds "
      "that reached that evaluation; detected in how many of %zu seeds)\n",
      n);
  std::vector<Json> rows;
  std::vector<std::vector<Stats>> diff(4);
  for (std::size_t i = 0; i < 4; ++i) {
    for (int e = 0; e < kTable3MaxEvaluations; ++e) {
      std::vector<double> v;
      for (const Table3Seed& r : runs)
        if (std::size_t(e) < r[i].differences.size()) v.push_back(r[i].differences[std::size_t(e)]);
      diff[i].push_back(stats_of(v));
    }
    const Stats detected = over_seeds(runs, [&](const Table3Seed& r) { return r[i].detected; });
    const Stats stuck = over_seeds(runs, [&](const Table3Seed& r) { return r[i].stuck; });
    const Stats relabelled = over_seeds(runs, [&](const Table3Seed& r) { return r[i].relabelled; });
    const Stats evaluations = over_seeds(runs, [&](const Table3Seed& r) { return r[i].differences.size(); });
    std::printf("  %-4s paper:", kTable3Cases[i].name);
    for (double v : kPaperTable3[i]) v >= 0 ? std::printf(" %.3f", v) : std::printf("   -  ");
    std::printf(" %-3s | ours:", yes_no(kPaperTable3Detected[i]));
    for (int e = 0; e < 4 && diff[i][std::size_t(e)].n; ++e)
      std::printf(" %.3f+-%.3f", diff[i][std::size_t(e)].mean, diff[i][std::size_t(e)].sd);
    std::printf(" ...; %.1f evaluations; detected %.0f/%zu, stuck %.0f/%zu", evaluations.mean,
                detected.mean * double(n), n, stuck.mean * double(n), n);
    if (stuck.mean > 0) std::printf(" (relabelled not traversable %.0f/%zu)", relabelled.mean * double(n), n);
    std::printf("\n");
    std::vector<Json> dm, ds, dn;
    for (const Stats& s : diff[i])
      if (s.n)
        dm.push_back(Json::number(s.mean)), ds.push_back(Json::number(s.sd)), dn.push_back(Json::integer(long(s.n)));
    rows.push_back(
        Json::Object()
            .add("object", Json::string(kTable3Cases[i].name))
            .add("differences_mean", Json::array(dm))
            .add("differences_sd", Json::array(ds))
            .add("differences_seeds", Json::array(dn))
            .add("evaluations", stats_json(evaluations, 2))
            .add("seeds_detected", Json::integer(std::lround(detected.mean * double(n))))
            .add("seeds_stuck", Json::integer(std::lround(stuck.mean * double(n))))
            .add("seeds_relabelled", Json::integer(std::lround(relabelled.mean * double(n))))
            .add("paper_differences", Json::array_of(std::vector<double>(kPaperTable3[i], kPaperTable3[i] + 4),
                                                     [](double v) { return Json::number(v, 3); }))
            .add("paper_detected", Json::boolean(kPaperTable3Detected[i]))
            .json(4));
  }
  rep.results.add("table3", Json::Object()
                                .add("rho", Json::number(0.03, 3))
                                .add("step_m", Json::number(kTable3Step_m, 2))
                                .add("camera", Json::string("at the robot's front face, as in every experiment"))
                                .add("rows", Json::array(rows))
                                .json(2));
  write_table3_svg(rep, diff);
}

}  // namespace field_trial
