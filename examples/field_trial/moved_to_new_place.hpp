// Moved to a new place (not a paper experiment): the robot learns in a garden, probing as its rule says, then
// works in an orchard, where a tree's low foliage has a trunk just behind it. Its memory is partly wrong there.
// Per encounter in the orchard: the wrong decisions taken from memory and the probes, for the measured rule
// (MeasuredReliability, told of the move by enter_context or not told) and for the paper's fixed threshold.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "feeler/reliability/measured_reliability.hpp"
#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

inline constexpr std::uint64_t kMovedOffset = 80001;  // the draws of the places' encounters and exploration

/// The robot's agent acting by the reliability it measures (the library's default slot).
using MeasuredAgent = Agent<>;

/// One meeting in a place: the object in its scene and what the robot's camera saw. The places' LiDARs are not
/// used: the robot judges and probes with its own camera at the antenna's reach, as in every other experiment.
struct PlaceMeeting {
  sim::Encounter drawn;
  sim::Scene scene;
  Cloud<float> frame;
};

/// What one rule did at one encounter.
struct PlaceStep {
  Action action = Action::NoObject;
  bool wrong = false;                    ///< from memory, and not the truth
  bool obstacle_as_traversable = false;  ///< from memory "traversable" on an obstacle
};

/// One rule's run: place A worked through (its probes counted), then place B's steps.
struct RuleRun {
  int probes_a = 0;
  std::vector<PlaceStep> b;
};

struct MovedSeed {
  RuleRun told, untold, fixed;
};

/// Place `p`'s `count` encounters of this seed: new instances per seed (the place's own seeds, shifted by the
/// seed), a seeded order and approach.
inline std::vector<PlaceMeeting> place_meetings(const SeedContext& c, sim::Place p, std::size_t count,
                                                std::uint64_t order_seed) {
  p.seed_base += 10'000'000 * c.seed;
  std::vector<PlaceMeeting> out;
  for (const sim::Encounter& e : sim::encounters(p, count, order_seed)) {
    const std::uint64_t view = e.view_seed | 1;  // view 0 is the first approach of make_scene; any other is new
    PlaceMeeting m{e, sim::make_scene_view(e.kind, e.object_seed, view), {}};
    m.frame = c.camera.render(m.scene.world, m.scene.T_world_camera, e.object_seed * 7919 + view);
    out.push_back(std::move(m));
  }
  return out;
}

/// The agent meets `meetings` in turn from time `t`; a "traversable" from memory on an obstacle gets it stuck
/// (the robot drove in), which the agent learns from as its stuck() says.
template <class A>
std::vector<PlaceStep> work_through(A& agent, const std::vector<PlaceMeeting>& meetings, double& t) {
  std::vector<PlaceStep> steps;
  for (const PlaceMeeting& m : meetings) {
    sim::SimAntenna antenna(m.scene.world, m.scene.T_world_camera);
    const Decision<float> d = agent.assess(m.frame, antenna, t += 1);
    PlaceStep s{d.action};
    if (d.action == Action::FromMemory) {
      s.wrong = d.label != (m.drawn.traversable ? Label::Traversable : Label::NotTraversable);
      s.obstacle_as_traversable = d.label == Label::Traversable && !m.drawn.traversable;
      if (s.obstacle_as_traversable) agent.stuck(t);
    }
    steps.push_back(s);
  }
  return steps;
}

/// The agent works through place A, then through place B, entering `b_context` first unless it is empty (the
/// move not declared).
template <class A>
RuleRun run_rule(A agent, const std::vector<PlaceMeeting>& a, const std::vector<PlaceMeeting>& b,
                 const std::string& b_context) {
  RuleRun r;
  double t = 0;
  for (const PlaceStep& s : work_through(agent, a, t)) r.probes_a += s.action == Action::Probed;
  if (!b_context.empty()) agent.enter_context(b_context);
  r.b = work_through(agent, b, t);
  return r;
}

inline MovedSeed moved_seed(const SeedContext& c) {
  const sim::Place garden = sim::garden(), orchard = sim::orchard();
  const auto a = place_meetings(c, garden, std::size_t(c.sizes.place_a_encounters), c.seed_base + kMovedOffset);
  const auto b = place_meetings(c, orchard, std::size_t(c.sizes.place_b_encounters), c.seed_base + kMovedOffset + 1);
  AgentSettings s = calibrated_settings(c.T());
  s.exploration_seed = c.seed_base + kMovedOffset + 2;
  const auto measured = [&] {
    MeasuredAgent agent(s, LocalGeometry(), Memory<>(LocalGeometry().layout()), sim::haptic_planner());
    agent.enter_context(garden.name);
    return agent;
  };
  MovedSeed m;
  m.told = run_rule(measured(), a, b, orchard.name);
  m.untold = run_rule(measured(), a, b, "");  // the same garden run (a memory cannot be copied): never told
  m.fixed = run_rule(make_robot_agent(c.T()), a, b, "");
  return m;
}

/// One rule's counts in place B, over the seeds, and its cumulative curves per encounter.
struct RuleSummary {
  Stats wrong, obstacle_as_traversable, from_memory, probes, probes_a;
  std::vector<double> cumulative_wrong, cumulative_probes;  ///< means over the seeds, at each B encounter
};

inline RuleSummary summarise(const std::vector<MovedSeed>& runs, RuleRun MovedSeed::*rule) {
  const auto count = [&](auto pred) {
    return over_seeds(runs, [&](const MovedSeed& m) {
      int n = 0;
      for (const PlaceStep& s : (m.*rule).b) n += pred(s);
      return n;
    });
  };
  RuleSummary out;
  out.wrong = count([](const PlaceStep& s) { return s.wrong; });
  out.obstacle_as_traversable = count([](const PlaceStep& s) { return s.obstacle_as_traversable; });
  out.from_memory = count([](const PlaceStep& s) { return s.action == Action::FromMemory; });
  out.probes = count([](const PlaceStep& s) { return s.action == Action::Probed; });
  out.probes_a = over_seeds(runs, [&](const MovedSeed& m) { return (m.*rule).probes_a; });
  const std::size_t n = (runs.front().*rule).b.size();
  out.cumulative_wrong.assign(n, 0), out.cumulative_probes.assign(n, 0);
  for (const MovedSeed& m : runs) {
    double w = 0, p = 0;
    for (std::size_t i = 0; i < n; ++i) {
      w += (m.*rule).b[i].wrong, p += (m.*rule).b[i].action == Action::Probed;
      out.cumulative_wrong[i] += w / double(runs.size()), out.cumulative_probes[i] += p / double(runs.size());
    }
  }
  return out;
}

inline Json rule_json(const RuleSummary& r, const char* what) {
  return Json::Object()
      .add("rule", Json::string(what))
      .add("wrong_from_memory", stats_json(r.wrong, 2))
      .add("obstacle_as_traversable", stats_json(r.obstacle_as_traversable, 2))
      .add("from_memory", stats_json(r.from_memory, 2))
      .add("probes", stats_json(r.probes, 2))
      .add("probes_in_place_a", stats_json(r.probes_a, 2))
      .add("cumulative_wrong_mean", numbers(r.cumulative_wrong, 3))
      .add("cumulative_probes_mean", numbers(r.cumulative_probes, 3))
      .json(4);
}

inline void write_moved_svg(Report& rep, const std::vector<const RuleSummary*>& rules,
                            const std::vector<std::string>& names) {
  const std::size_t n = rules.front()->cumulative_probes.size();
  double top = 1;
  for (const RuleSummary* r : rules)
    for (double v : r->cumulative_probes) top = std::max(top, v);
  SvgPlot p("Moved from a garden to an orchard", "encounter in the orchard", "cumulative count, mean over the seeds");
  p.range(0, double(n), 0, top);
  for (std::size_t k = 0; k < rules.size(); ++k) {
    std::vector<std::pair<double, double>> probes, wrong;
    for (std::size_t i = 0; i < n; ++i)
      probes.push_back({double(i + 1), rules[k]->cumulative_probes[i]}),
          wrong.push_back({double(i + 1), rules[k]->cumulative_wrong[i]});
    p.line(probes, kColours[k]);
    p.line(wrong, kColours[k], true);
    p.legend(names[k], kColours[k], SvgPlot::Swatch::Line);
  }
  p.legend("solid: probes", "#777777", SvgPlot::Swatch::Line);
  p.legend("dashed: wrong from memory", "#777777", SvgPlot::Swatch::Dashed);
  p.write(rep.path("moved_to_new_place.svg"));
}

inline void report_moved(Report& rep, const std::vector<MovedSeed>& runs) {
  const RuleSummary told = summarise(runs, &MovedSeed::told), untold = summarise(runs, &MovedSeed::untold),
                    fixed = summarise(runs, &MovedSeed::fixed);
  const int nb = rep.sizes.place_b_encounters;
  std::printf(
      "\nMoved to a new place (ours, not the paper's): %d encounters in a garden, then %d in an orchard (a tree's "
      "foliage has its trunk behind it there), %zu seeds; counts in the orchard\n",
      rep.sizes.place_a_encounters, nb, runs.size());
  const auto row = [&](const char* name, const RuleSummary& r) {
    std::printf(
        "  %-34s wrong from memory %s (obstacle as traversable %s) of %s from memory; probes %s (%s in "
        "the garden)\n",
        name, pm(r.wrong).c_str(), pm(r.obstacle_as_traversable).c_str(), pm(r.from_memory).c_str(),
        pm(r.probes).c_str(), pm(r.probes_a).c_str());
  };
  row("measured, told (enter_context)", told);
  row("measured, not told", untold);
  row("fixed threshold (the paper's rule)", fixed);
  rep.results.add(
      "moved_to_new_place",
      Json::Object()
          .add("place_a", Json::string("garden"))
          .add("place_b", Json::string("orchard"))
          .add("encounters_a", Json::integer(long(rep.sizes.place_a_encounters)))
          .add("encounters_b", Json::integer(long(nb)))
          .add("sensor", Json::string("the robot's depth camera in both places (its probes need the object in "
                                      "reach); the places' kinds, frequencies and tree edge"))
          .add("stuck", Json::string("a traversable from memory on an obstacle gets the robot stuck: stuck()"))
          .add("measured_told", rule_json(told, "MeasuredReliability, enter_context at the move"))
          .add("measured_untold", rule_json(untold, "MeasuredReliability, the move not declared"))
          .add("fixed_threshold", rule_json(fixed, "FixedThreshold (skip at 0.8, novelty 3)"))
          .json(2));
  write_moved_svg(rep, {&told, &untold, &fixed},
                  {"measured reliability, told", "measured reliability, not told", "fixed threshold"});
}

}  // namespace field_trial
