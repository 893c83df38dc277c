// Fig. 10 (paper III.C): haptic interactions against the samples of novel object 1 in memory, per alpha: the
// targets the planner plans and the antenna moves the executor makes.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdio>
#include <span>
#include <utility>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

inline constexpr std::array<float, 5> kFig10Alphas = {0.6f, 0.7f, 0.8f, 0.9f, 1.0f};

/// Per memory size (samples of novel object 1 on top of data set 1): the recall confidence as the memory
/// returns it (a wrong label included: the robot cannot know), and per alpha the planned targets and the
/// antenna moves executed (approach included, up to the first block), each a mean over the new approaches.
struct Fig10Seed {
  std::vector<int> sizes;
  std::vector<double> confidence, recalled_right;
  std::vector<std::array<double, 5>> planned, moves;  ///< [size][alpha]
};

inline Fig10Seed fig10_seed(const SeedContext& c) {
  Fig10Seed f;
  std::vector<HapticPlanner<float>> planners;
  for (float a : kFig10Alphas) planners.push_back(sim::haptic_planner(a));
  const auto& T = c.agent.settings().T_antenna_camera;
  for (int n = 0; n <= c.sizes.novel_encounters; n += 2) {
    PaperMemory<> m = probed_memory_of(c.data.set1, c.data.set1_probed, 5);
    const std::vector<Label> labels = set2_labels(c);
    for (int i = 0; i < n; ++i)
      if (labels[std::size_t(i)] != Label::Unknown)
        m.add(c.data.set2[std::size_t(i)].descriptor, labels[std::size_t(i)], 1, Source::Probe);
    double conf = 0, right = 0;
    std::array<double, 5> planned{}, moves{};
    for (const Encounter& q : c.data.fig10_queries) {
      const Recall r = m.recall(q.descriptor);
      conf += r.confidence, right += r.label == q.truth();
      for (std::size_t a = 0; a < planners.size(); ++a) {
        const Plan<float> plan = planners[a].plan(q.object, T, c.agent.ground(), std::clamp(r.confidence, 0.0f, 1.0f));
        planned[a] += double(plan.targets.size());
        if (plan.targets.empty()) continue;
        std::vector<JointTarget> targets;
        for (const auto& t : plan.targets) targets.push_back(t.joints);
        sim::SimAntenna antenna(q.scene.world, q.scene.T_world_camera);
        c.agent.executor().execute(antenna, std::span<const JointTarget>(targets), plan.approach);
        moves[a] += antenna.moves();
      }
    }
    const double nq = double(c.data.fig10_queries.size());
    f.sizes.push_back(n);
    f.confidence.push_back(conf / nq), f.recalled_right.push_back(right / nq);
    for (std::size_t a = 0; a < 5; ++a) planned[a] /= nq, moves[a] /= nq;
    f.planned.push_back(planned), f.moves.push_back(moves);
  }
  return f;
}

inline void write_fig10_svg(Report& rep, const std::vector<int>& sizes, const std::vector<std::vector<Stats>>& v,
                            const char* file, const char* title, const char* y_label) {
  SvgPlot p(title, "samples of novel object 1 in memory", y_label);
  double top = 1;
  for (const auto& s : v)
    for (const Stats& x : s) top = std::max(top, x.mean + x.sd);
  p.range(0, sizes.back(), 0, top);
  for (std::size_t a = 0; a < kFig10Alphas.size(); ++a) {
    std::vector<std::pair<double, double>> xy;
    for (std::size_t j = 0; j < sizes.size(); ++j) {
      xy.emplace_back(sizes[j], v[a][j].mean);
      p.error_bar(sizes[j] + 0.1 * (double(a) - 2), v[a][j].mean, v[a][j].sd, kColours[a]);
    }
    p.line(xy, kColours[a]);
    char label[40];
    std::snprintf(label, sizeof label, "alpha = %.1f (mean +- sd)", kFig10Alphas[a]);
    p.legend(label, kColours[a], SvgPlot::Swatch::Line);
  }
  p.write(rep.path(file));
}

inline void report_fig10(Report& rep, const std::vector<Fig10Seed>& runs) {
  const std::vector<int>& sizes = runs.front().sizes;
  std::vector<std::vector<Stats>> planned(5), moves(5);
  std::vector<Stats> conf, right;
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    conf.push_back(over_seeds(runs, [&](const Fig10Seed& r) { return r.confidence[j]; }));
    right.push_back(over_seeds(runs, [&](const Fig10Seed& r) { return r.recalled_right[j]; }));
    for (std::size_t a = 0; a < 5; ++a) {
      planned[a].push_back(over_seeds(runs, [&](const Fig10Seed& r) { return r.planned[j][a]; }));
      moves[a].push_back(over_seeds(runs, [&](const Fig10Seed& r) { return r.moves[j][a]; }));
    }
  }
  std::printf(
      "\nFig. 10. Haptic interactions vs samples of novel object 1 in memory, mean over %zu seeds x %d new "
      "approaches\n  (paper: fewer with more samples and with higher alpha). Confidence as recalled, right "
      "or wrong; planned targets / executed antenna moves (approach move included)\n  samples  conf  right ",
      runs.size(), rep.sizes.fig10_queries);
  for (float a : kFig10Alphas) std::printf("     a=%.1f    ", a);
  std::printf("\n");
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    std::printf("  %5d   %.2f  %3.0f%% ", sizes[j], conf[j].mean, 100 * right[j].mean);
    for (std::size_t a = 0; a < 5; ++a) std::printf("  %5.1f / %-5.1f", planned[a][j].mean, moves[a][j].mean);
    std::printf("\n");
  }
  Json::Object o;
  o.add("samples", Json::array_of(sizes, [](int n) { return Json::integer(n); }));
  o.add("confidence_mean", Json::array_of(conf, [](const Stats& s) { return Json::number(s.mean); }));
  o.add("confidence_sd", Json::array_of(conf, [](const Stats& s) { return Json::number(s.sd); }));
  o.add("recalled_right_mean", Json::array_of(right, [](const Stats& s) { return Json::number(s.mean); }));
  std::vector<Json> series;
  for (std::size_t a = 0; a < 5; ++a)
    series.push_back(
        Json::Object()
            .add("alpha", Json::number(kFig10Alphas[a], 2))
            .add("planned_mean", Json::array_of(planned[a], [](const Stats& s) { return Json::number(s.mean, 2); }))
            .add("planned_sd", Json::array_of(planned[a], [](const Stats& s) { return Json::number(s.sd, 2); }))
            .add("moves_mean", Json::array_of(moves[a], [](const Stats& s) { return Json::number(s.mean, 2); }))
            .add("moves_sd", Json::array_of(moves[a], [](const Stats& s) { return Json::number(s.sd, 2); }))
            .json(4));
  o.add("series", Json::array(series));
  rep.results.add("fig10", o.json(2));
  write_fig10_svg(rep, sizes, planned, "fig10_alpha.svg", "Fig. 10: planned haptic targets vs samples in memory",
                  "planned targets");
  write_fig10_svg(rep, sizes, moves, "fig10_moves.svg", "Fig. 10: executed antenna moves vs samples in memory",
                  "antenna moves (approach included)");
}

}  // namespace field_trial
