// Table I (paper III.A): the haptic planner's probe points per score band on data set 1 at confidence 0, and
// whether probing only the points above 0.7 classifies each object right.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <span>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"

namespace field_trial {

inline constexpr int kPaperTable1[3][9] = {
    {3, 0, 0, 0, 0, 0, 0, 0, 0}, {5, 3, 2, 1, 3, 2, 2, 4, 2}, {11, 2, 14, 11, 4, 14, 10, 2, 2}};

struct Table1Row {
  int bands[3] = {0, 0, 0};  // [0.9,1], [0.7,0.9), [0.5,0.7)
  int moves = 0;             // antenna moves when probing only the targets >= 0.7 (until the first block)
  Label label = Label::Unknown;
  Label truth = Label::Unknown;
  bool correct = false;
  bool full_plan_correct = false;  // the full plan's probe (the label data set 1 holds in Fig. 9 and Fig. 10)
};
using Table1Seed = std::vector<Table1Row>;  ///< data set 1's objects, (a)-(i)

inline Table1Seed table1_seed(SeedContext& c) {
  Table1Seed rows;
  for (const Encounter& e : c.data.set1) {
    Table1Row r;
    const Plan<float> plan = c.agent.planner().plan(e.object, c.T(), c.agent.ground(), 0.0f);
    std::vector<JointTarget> high;
    double reach = 0;
    for (const auto& t : plan.targets) {
      ++r.bands[t.score >= 0.9f ? 0 : t.score >= 0.7f ? 1 : 2];
      if (t.score >= 0.7f) high.push_back(t.joints), reach = std::max(reach, t.joints.extension_m);
    }
    if (!high.empty()) {
      sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
      JointTarget approach = high.front();
      approach.extension_m = reach;
      const ProbeResult p = c.agent.executor().execute(antenna, std::span<const JointTarget>(high), approach);
      r.moves = antenna.moves();
      r.label = p.label.value_or(Label::Unknown);
    }
    r.truth = e.truth();
    r.correct = r.label == r.truth;
    r.full_plan_correct = c.data.set1_probed[rows.size()] == r.truth;
    rows.push_back(r);
  }
  return rows;
}

inline void report_table1(Report& rep, const std::vector<Table1Seed>& runs) {
  std::printf(
      "\nTable I. Probe points per score band at confidence 0 (paper / ours, mean +- sd over %zu seeds);\n"
      "         probing only the points > 0.7 classifies right in how many seeds? (and the full plan, down to 0.5)\n",
      runs.size());
  std::printf("  %-20s %-8s %-15s %-15s %-15s %s\n", "object", "", "[0.9, 1.0]", "[0.7, 0.9)", "[0.5, 0.7)",
              "> 0.7 right    full plan right");
  std::vector<Json> rows;
  for (std::size_t i = 0; i < 9; ++i) {
    Stats bands[3];
    for (int b = 0; b < 3; ++b) bands[b] = over_seeds(runs, [&](const Table1Seed& r) { return r[i].bands[b]; });
    const Stats right = over_seeds(runs, [&](const Table1Seed& r) { return r[i].correct; });
    const Stats moves = over_seeds(runs, [&](const Table1Seed& r) { return r[i].moves; });
    const Stats full = over_seeds(runs, [&](const Table1Seed& r) { return r[i].full_plan_correct; });
    std::printf("  %-20s", object_name(i).c_str());
    for (int b = 0; b < 3; ++b) std::printf(" %2d / %4.1f +- %-4.1f", kPaperTable1[b][i], bands[b].mean, bands[b].sd);
    std::printf("  yes / %.0f of %zu   %.0f of %zu\n", right.mean * double(right.n), right.n,
                full.mean * double(full.n), full.n);
    rows.push_back(
        Json::Object()
            .add("object", Json::string(object_name(i)))
            .add("traversable", Json::boolean(runs.front()[i].truth == Label::Traversable))
            .add("band_0.9_1.0", stats_json(bands[0], 2))
            .add("band_0.7_0.9", stats_json(bands[1], 2))
            .add("band_0.5_0.7", stats_json(bands[2], 2))
            .add("paper_bands", Json::array({Json::integer(kPaperTable1[0][i]), Json::integer(kPaperTable1[1][i]),
                                             Json::integer(kPaperTable1[2][i])}))
            .add("moves_above_0.7", stats_json(moves, 2))
            .add("seeds_right_above_0.7", Json::integer(std::lround(right.mean * double(right.n))))
            .add("seeds_right_full_plan", Json::integer(std::lround(full.mean * double(full.n))))
            .json(4));
  }
  rep.results.add("table1", Json::array(rows));
}

}  // namespace field_trial
