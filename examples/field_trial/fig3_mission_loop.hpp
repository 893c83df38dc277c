// The Fig. 3 loop (paper II.A, II.G) on Table III's objects: the robot's own agent runs the whole mission
// (assess, probe if unsure, traverse with the gist gate, verify by touch when it opens, stop when stuck);
// its outcome, assessments, antenna moves and progress per object.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"
#include "table3_gist_traversal.hpp"

namespace field_trial {

inline constexpr double kLoopGoal_m = 2.0;  // far enough past A-2's patch to meet its wall (0.5 m behind)

using LoopSeed = std::array<MissionReport, 4>;  ///< kTable3Cases' order

/// The robot's own agent, fresh, runs the whole loop on each of Table III's objects.
inline LoopSeed loop_seed(const SeedContext& c) {
  LoopSeed out;
  for (std::size_t i = 0; i < 4; ++i) {
    const Table3Case& tc = kTable3Cases[i];
    const std::uint64_t seed = c.seed_base + tc.offset;
    const sim::Scene scene = sim::make_scene(tc.kind, seed, tc.backdrop);
    sim::MissionRig rig(scene.world, c.camera, {}, seed * 37 + 5);
    RobotAgent agent = make_robot_agent(c.T());
    MissionRunner<StepClock> runner({.goal_m = kLoopGoal_m});
    out[i] = runner.run(agent, rig.base(), rig.camera(), rig.antenna());
  }
  return out;
}

/// The first seed's traversals: |gist - reference| against measured progress, the gate's openings, the stuck point.
inline void write_loop_svg(Report& rep, const LoopSeed& first) {
  SvgPlot p("The Fig. 3 loop on Table III's objects (seed " + std::to_string(rep.seeds.front()) + ")",
            "measured progress (m)", "|gist - reference|");
  double top = 2 * GistGate::Settings{}.rho, right = 0.5;
  for (const MissionReport& m : first)
    for (const MissionEvent& e : m.trace) {
      right = std::max(right, e.measured_m);
      if (e.kind == MissionEvent::Kind::Step) top = std::max(top, e.traverse.difference);
    }
  p.range(0, right, 0, top);
  for (std::size_t i = 0; i < 4; ++i) {
    std::vector<std::pair<double, double>> xy;
    for (const MissionEvent& e : first[i].trace) {
      if (e.kind == MissionEvent::Kind::Step) {
        xy.emplace_back(e.measured_m, e.traverse.difference);
        if (e.traverse.reassess) p.point(e.measured_m, e.traverse.difference, kColours[i], 4);
      } else if (e.kind == MissionEvent::Kind::Stuck) {
        p.point(e.measured_m, 0, kColours[i], 6);
      }
    }
    p.line(xy, kColours[i]);
    p.legend(std::string(kTable3Cases[i].name) + ": " + to_string(first[i].outcome) + ", " +
                 std::to_string(first[i].assessments) + " assessments",
             kColours[i], SvgPlot::Swatch::Line);
  }
  p.line({{0, GistGate::Settings{}.rho}, {right, GistGate::Settings{}.rho}}, "black", true);
  p.legend("large dot: the gate opened, a new probe", "black");
  p.legend("dot on the axis: stuck", "black");
  p.legend("rho = 0.03", "black", SvgPlot::Swatch::Dashed);
  p.write(rep.path("loop_trace.svg"));
}

inline void report_loop(Report& rep, const std::vector<LoopSeed>& runs) {
  const std::size_t n = runs.size();
  std::printf(
      "\nThe Fig. 3 loop (agent/mission.hpp) on Table III's objects: the robot's own agent, fresh, assesses, probes,\n"
      "  drives %.2f m steps with the gist gate, probes again whenever the gate opens, and stops when stuck; goal %.1f "
      "m.\n"
      "  Outcomes over %zu seeds (paper III.D: A-1 crossed, A-2's wall found, B stuck and relabelled, C crossed)\n",
      MissionSettings{}.step_m, kLoopGoal_m, n);
  constexpr MissionOutcome kOutcomes[] = {MissionOutcome::Completed, MissionOutcome::TurnedBack, MissionOutcome::Stuck,
                                          MissionOutcome::Undecided, MissionOutcome::GaveUp};
  std::vector<Json> rows;
  for (std::size_t i = 0; i < 4; ++i) {
    std::printf("  %-4s", kTable3Cases[i].name);
    Json::Object counts;
    for (MissionOutcome o : kOutcomes) {
      const long k =
          std::lround(over_seeds(runs, [&](const LoopSeed& r) { return r[i].outcome == o; }).mean * double(n));
      std::printf(" %s %ld,", to_string(o), k);
      counts.add(to_string(o), Json::integer(k));
    }
    const Stats assessments = over_seeds(runs, [&](const LoopSeed& r) { return r[i].assessments; });
    const Stats moves = over_seeds(runs, [&](const LoopSeed& r) { return r[i].probe_moves; });
    const Stats measured = over_seeds(runs, [&](const LoopSeed& r) { return r[i].measured_m; });
    std::printf(" assessments %s, antenna moves %s, progress %s m\n", pm(assessments).c_str(), pm(moves).c_str(),
                pm(measured).c_str());
    rows.push_back(Json::Object()
                       .add("object", Json::string(kTable3Cases[i].name))
                       .add("outcomes", counts.json(6))
                       .add("assessments", stats_json(assessments, 2))
                       .add("antenna_moves", stats_json(moves, 2))
                       .add("measured_m", stats_json(measured, 3))
                       .json(4));
    // The first seed's trace, as a user of MissionRunner would save it.
    std::ofstream(rep.opt.out + "/loop_trace_" + kTable3Cases[i].name + ".csv") << trace_csv(runs.front()[i]);
  }
  rep.results.add("loop", Json::Object()
                              .add("goal_m", Json::number(kLoopGoal_m, 2))
                              .add("step_m", Json::number(MissionSettings{}.step_m, 3))
                              .add("objects", Json::array(rows))
                              .json(2));
  std::printf("  the first seed's traces: loop_trace_<object>.csv (one line per assessment, step and relabel)\n");
  write_loop_svg(rep, runs.front());
}

}  // namespace field_trial
