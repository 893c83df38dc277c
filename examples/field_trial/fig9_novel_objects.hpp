// Fig. 9 (paper III.B): the recall confidence per encounter while the agent learns two novel objects in turn,
// each memory starting with data set 1; the paper's agent beside the robot's own.
#pragma once

#include <cstddef>
#include <cstdio>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

struct Fig9Point {
  double confidence = 0;
  Label recalled = Label::Unknown;
  Action action = Action::NoObject;
  Label label = Label::Unknown;
  bool right = false;
};

struct Fig9Seed {
  std::vector<Fig9Point> paper_agent, robot;
  LineFit object1, object2;
};

inline Fig9Point fig9_point(const Decision<float>& d, const Encounter& e) {
  return {d.recall.confidence, d.recall.label, d.action, d.label, d.label == e.truth()};
}
inline Fig9Point fig9_point(const Met& m, const Encounter& e) {
  return {m.confidence, m.recalled, m.action, m.label, m.label == e.truth()};
}

/// The paper's agent (never skips; it met data set 2 in the seed's context, whose labels are its probes') and
/// the robot's own (recommended descriptor, calibrated memory, skip at 0.8, novelty gate) meet the two novel
/// objects in turn, each memory starting with data set 1 as the robot's first probes labelled it.
inline Fig9Seed fig9_seed(const SeedContext& c) {
  Fig9Seed f;
  RobotAgent robot = make_robot_agent(c.T());
  for (std::size_t i = 0; i < c.data.set1.size(); ++i)
    if (c.data.set1_probed[i] != Label::Unknown)
      robot.learn(robot.describe(c.data.set1[i].object), c.data.set1_probed[i], 0, Source::Probe);
  std::vector<double> xa, ya, xb, yb;
  for (std::size_t i = 0; i < c.data.set2.size(); ++i) {
    const Encounter& e = c.data.set2[i];
    sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
    f.paper_agent.push_back(fig9_point(c.data.set2_met[i], e));
    f.robot.push_back(fig9_point(robot.assess(e.frame, antenna, double(i + 1)), e));
    const bool first = i < std::size_t(c.sizes.novel_encounters);
    (first ? xa : xb).push_back(double(i + 1));
    (first ? ya : yb).push_back(f.paper_agent.back().confidence);
  }
  f.object1 = fit_line(xa, ya), f.object2 = fit_line(xb, yb);
  return f;
}

/// Mean and sd of one agent's confidence at each encounter.
inline std::vector<Stats> confidence_per_encounter(const std::vector<Fig9Seed>& runs,
                                                   std::vector<Fig9Point> Fig9Seed::*agent) {
  std::vector<Stats> out;
  for (std::size_t i = 0; i < (runs.front().*agent).size(); ++i)
    out.push_back(over_seeds(runs, [&](const Fig9Seed& r) { return (r.*agent)[i].confidence; }));
  return out;
}

inline void write_fig9_svg(Report& rep, const std::vector<Fig9Seed>& runs, const std::vector<Stats>& conf) {
  const int n = rep.sizes.novel_encounters, total = 2 * n;
  SvgPlot p("Fig. 9: confidence while learning two novel objects", "encounter", "recall confidence");
  p.range(0, total + 1, 0, 1);
  for (int o = 0; o < 2; ++o) {
    std::vector<double> x, lo, hi;
    for (int i = o * n; i < (o + 1) * n; ++i)
      x.push_back(i + 1), lo.push_back(conf[std::size_t(i)].mean - conf[std::size_t(i)].sd),
          hi.push_back(conf[std::size_t(i)].mean + conf[std::size_t(i)].sd);
    p.band(x, lo, hi, kColours[o]);
    for (int i = o * n; i < (o + 1) * n; ++i) p.point(i + 1, conf[std::size_t(i)].mean, kColours[o]);
    const Stats a = over_seeds(runs, [&](const Fig9Seed& r) { return (o ? r.object2 : r.object1).intercept; });
    const Stats b = over_seeds(runs, [&](const Fig9Seed& r) { return (o ? r.object2 : r.object1).slope; });
    p.line({{o * n + 1, a.mean + b.mean * (o * n + 1)}, {(o + 1) * n, a.mean + b.mean * (o + 1) * n}}, kColours[o],
           true);
  }
  p.legend("object 1 (traversable), mean", kColours[0]);
  p.legend("object 2 (not traversable), mean", kColours[1]);
  p.legend("+- sd over the seeds", "#777777", SvgPlot::Swatch::Band);
  p.legend("linear fit per object (mean)", "#777777", SvgPlot::Swatch::Dashed);
  p.write(rep.path("fig9_confidence.svg"));
}

inline void report_fig9(Report& rep, const std::vector<Fig9Seed>& runs) {
  const int n = rep.sizes.novel_encounters;
  const std::vector<Stats> conf = confidence_per_encounter(runs, &Fig9Seed::paper_agent);
  const std::vector<Stats> robot = confidence_per_encounter(runs, &Fig9Seed::robot);
  const Stats s1 = over_seeds(runs, [](const Fig9Seed& r) { return r.object1.slope; });
  const Stats s2 = over_seeds(runs, [](const Fig9Seed& r) { return r.object2.slope; });
  const auto count = [&](std::vector<Fig9Point> Fig9Seed::*agent, auto pred) {
    return over_seeds(runs, [&](const Fig9Seed& r) {
      int c = 0;
      for (const Fig9Point& p : r.*agent) c += pred(p);
      return c;
    });
  };
  const Stats probes_right = count(&Fig9Seed::paper_agent, [](const Fig9Point& p) { return p.right; });
  const Stats robot_probed = count(&Fig9Seed::robot, [](const Fig9Point& p) { return p.action == Action::Probed; });
  const Stats robot_memory = count(&Fig9Seed::robot, [](const Fig9Point& p) { return p.action == Action::FromMemory; });
  const Stats robot_memory_wrong =
      count(&Fig9Seed::robot, [](const Fig9Point& p) { return p.action == Action::FromMemory && !p.right; });
  std::printf(
      "\nFig. 9. Recall confidence per encounter, mean over %zu seeds (paper: a rising trend for each object, "
      "low at the second's first meeting)\n  ",
      runs.size());
  for (std::size_t i = 0; i < conf.size(); ++i) std::printf("%.2f%s", conf[i].mean, (i + 1) % 10 ? " " : "\n  ");
  std::printf(
      "\n  fit slope per encounter: object 1 %s, object 2 %s; first meeting of object 2: %s "
      "(last of object 1: %s)\n",
      pm(s1).c_str(), pm(s2).c_str(), pm(conf[std::size_t(n)]).c_str(), pm(conf[std::size_t(n - 1)]).c_str());
  std::printf("  the paper agent's probes, data set 2's labels, right at %s of %d encounters\n",
              pm(probes_right).c_str(), 2 * n);
  std::printf(
      "  the robot's agent (recommended descriptor, calibrated memory, skip at 0.8): probed %s of %d "
      "encounters, acted on memory %s times (%s of them wrong); first meeting of object 2: %s\n",
      pm(robot_probed).c_str(), 2 * n, pm(robot_memory).c_str(), pm(robot_memory_wrong).c_str(),
      pm(robot[std::size_t(n)]).c_str());
  std::vector<Json> means, sds, rmeans;
  for (const Stats& s : conf) means.push_back(Json::number(s.mean)), sds.push_back(Json::number(s.sd));
  for (const Stats& s : robot) rmeans.push_back(Json::number(s.mean));
  rep.results.add("fig9", Json::Object()
                              .add("confidence_mean", Json::array(means))
                              .add("confidence_sd", Json::array(sds))
                              .add("slope_object1", stats_json(s1))
                              .add("slope_object2", stats_json(s2))
                              .add("first_meeting_object2", stats_json(conf[std::size_t(n)]))
                              .add("probes_right", stats_json(probes_right, 2))
                              .add("paper", Json::string("rising confidence for both objects; low at the second "
                                                         "object's first meeting"))
                              .add("robot_confidence_mean", Json::array(rmeans))
                              .add("robot_probed", stats_json(robot_probed, 2))
                              .add("robot_from_memory", stats_json(robot_memory, 2))
                              .add("robot_from_memory_wrong", stats_json(robot_memory_wrong, 2))
                              .json(2));
  write_fig9_svg(rep, runs, conf);
}

}  // namespace field_trial
