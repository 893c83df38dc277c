// Table III (paper III.D): the gist's distance from its reference at each evaluation while the robot traverses
// four objects, and whether the gate opens where the paper's change is (the object's far side), before it, or
// not at all. The drive is the mission loop (agent/mission.hpp) with the paper's agent, evaluating every 0.1 m:
// it sees and measures only what the robot would. Only the scoring below reads the simulator's truth.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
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
inline constexpr double kTable3Step_m = 0.1;     // the robot's progression between evaluations ("periodically")
inline constexpr double kTable3Goal_m = 2.5;     // measured from the start: past every object's far side
inline constexpr double kRobotLength_m = 0.45;   // paper II: a 45 cm x 35 cm x 65 cm robot
inline constexpr std::size_t kTable3Drawn = 13;  // evaluations drawn: past every far side and the robot's length

/// One traversal: what the robot measured, and (for scoring only) where the object's far side was.
struct Table3Row {
  std::vector<double> differences;    ///< |gist - the near-side reference| at each evaluation, gate restarts or not
  std::vector<double> far_ahead_m;    ///< truth: the object's far side ahead of the camera at each evaluation
  std::vector<std::size_t> openings;  ///< evaluations (0-based) at which the gate opened
  MissionOutcome outcome = MissionOutcome::GaveUp;
  Label first_label = Label::Unknown;  ///< the first probe's (the paper: traversable in every case)
  bool relabelled = false;             ///< stuck, and the object relabelled not traversable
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

/// The rig's camera, noting where the simulated robot truly was at each frame: for the scoring, never the agent.
struct CameraWithTruth {
  sim::MissionRig& rig;
  std::vector<double> camera_z_m;  ///< the camera's true position along the heading (+z) at each frame
  Cloud<float> capture() {
    camera_z_m.push_back(rig.robot().pose().z_m);
    return rig.camera().capture();
  }
};

/// The paper's agent, fresh, probes the object, drives up to its near side on measured progress, takes the
/// reference there, then evaluates every kTable3Step_m; an open gate stops it for a new probe and restarts the
/// gate, and no measured progress is being stuck (MissionRunner, as in the Fig. 3 loop).
inline Table3Row traverse(const SeedContext& c, const Table3Case& tc, std::uint64_t seed) {
  const sim::Scene scene = sim::make_scene(tc.kind, seed, tc.backdrop);
  sim::MissionRig rig(scene.world, c.camera, {}, seed * 31 + 7);
  CameraWithTruth camera{rig, {}};
  PaperAgent agent = make_agent(c.T(), kNeverSkip, kAlpha);
  MissionRunner<StepClock> runner({.step_m = kTable3Step_m, .goal_m = kTable3Goal_m});
  const MissionReport m = runner.run(agent, rig.base(), camera, rig.antenna());

  Table3Row row;
  row.outcome = m.outcome;
  const double far_z = scene.object.bounds().max.z();
  std::optional<double> reference;
  std::size_t frame = 0;  // the frames in capture order: the assessment's, the reference's, one per step
  for (const MissionEvent& e : m.trace) {
    switch (e.kind) {
      case MissionEvent::Kind::Assess:
        row.first_label = e.label;
        ++frame;
        break;
      case MissionEvent::Kind::Reference:
        reference = e.traverse.gist.value;
        ++frame;
        break;
      case MissionEvent::Kind::Step:
        if (reference) {
          if (e.traverse.reassess) row.openings.push_back(row.differences.size());
          row.differences.push_back(std::abs(e.traverse.gist.value - *reference));
          row.far_ahead_m.push_back(far_z - camera.camera_z_m.at(frame));
        }
        ++frame;
        break;
      case MissionEvent::Kind::Stuck:
        row.relabelled = e.relabel.changed();
        break;
      case MissionEvent::Kind::Approach:
      case MissionEvent::Kind::Reassess:
        break;
    }
  }
  return row;
}

inline Table3Seed table3_seed(const SeedContext& c) {
  Table3Seed rows;
  for (std::size_t i = 0; i < 4; ++i) rows[i] = traverse(c, kTable3Cases[i], c.seed_base + kTable3Cases[i].offset);
  return rows;
}

/// The scoring (the simulator's truth). The change the paper reports is where the object ends: from the shrub
/// patch to open space or to the wall behind it, from the twigs to open space (C); B's robot gets stuck
/// inside. The camera measures nothing nearer than its minimum range, so a frame shows that change once every
/// depth it can measure lies beyond the far side: far side ahead <= min range. From there until the robot's rear
/// has left the object (far side kRobotLength_m behind the camera) the change is in view; an opening then is a
/// detection, one before it an early opening (the gate reacted to something else: the object's near parts
/// leaving the camera's range as the robot enters), and a traversal that reached the window without an opening
/// in it is a miss.
struct Table3Score {
  int early = 0;                        ///< openings before the change was in view
  std::optional<std::size_t> detected;  ///< the first evaluation in the window with an opening
  bool reached = false;                 ///< the drive got to the window (B's robot is stuck before it)
  bool missed() const { return reached && !detected; }
  const char* verdict() const { return detected ? "detected" : reached ? "missed" : "never in view"; }
};
inline bool change_in_view(double far_ahead_m, double min_range_m) {
  return far_ahead_m <= min_range_m && far_ahead_m >= -kRobotLength_m;
}
inline Table3Score score(const Table3Row& r, double min_range_m) {
  Table3Score s;
  for (std::size_t e = 0; e < r.far_ahead_m.size(); ++e) s.reached |= change_in_view(r.far_ahead_m[e], min_range_m);
  for (std::size_t e : r.openings) {
    if (r.far_ahead_m[e] > min_range_m)
      ++s.early;
    else if (!s.detected && change_in_view(r.far_ahead_m[e], min_range_m))
      s.detected = e;
  }
  return s;
}

inline void write_table3_svg(Report& rep, const std::vector<std::vector<Stats>>& diff) {
  SvgPlot p("Table III: |gist - near-side reference| while traversing", "evaluation (every 0.1 m)",
            "|gist - reference|");
  double top = 0.06, right = 4;
  for (const auto& c : diff)
    for (std::size_t e = 0; e < c.size() && e < kTable3Drawn; ++e)
      top = std::max(top, c[e].mean + c[e].sd), right = std::max(right, double(e + 1));
  p.range(0, right, 0, top);
  for (std::size_t i = 0; i < 4; ++i) {
    std::vector<std::pair<double, double>> xy;
    for (std::size_t e = 0; e < diff[i].size() && e < kTable3Drawn; ++e) {
      const double x = double(e + 1) + 0.1 * (double(i) - 1.5);
      xy.emplace_back(x, diff[i][e].mean);
      p.error_bar(x, diff[i][e].mean, diff[i][e].sd, kColours[i]);
      p.text(x, diff[i][e].mean, std::to_string(diff[i][e].n), kColours[i]);
    }
    p.line(xy, kColours[i]);
    for (int e = 0; e < 4; ++e)
      if (kPaperTable3[i][e] >= 0) p.paper_point(e + 1, kPaperTable3[i][e], kColours[i]);
    p.legend(std::string("ours ") + kTable3Cases[i].name + " (mean +- sd; n: seeds)", kColours[i],
             SvgPlot::Swatch::Line);
  }
  p.line({{0, 0.03}, {right, 0.03}}, "black", true);
  p.legend("paper (colour: the same object)", "black", SvgPlot::Swatch::Paper);
  p.legend("rho = 0.03", "black", SvgPlot::Swatch::Dashed);
  p.write(rep.path("table3_gist.svg"));
}

inline void report_table3(Report& rep, const std::vector<Table3Seed>& runs) {
  const std::size_t n = runs.size();
  const double min_range = trial_camera(rep.sizes).settings().min_range_m;
  std::printf(
      "\nTable III. The mission loop with the paper's agent, an evaluation every %.1f m from the object's near side;\n"
      "  |gist - near-side reference| per evaluation (paper | ours: mean +- sd (seeds that reached it)), rho = 0.03.\n"
      "  The change is in view once the far side is within the camera's %.1f m minimum range (until the robot has\n"
      "  left the object): an opening then is a detection, one before it early; no opening in view is a miss.\n",
      kTable3Step_m, min_range);
  std::vector<Json> rows;
  std::vector<std::vector<Stats>> diff(4);
  for (std::size_t i = 0; i < 4; ++i) {
    std::size_t longest = 0;
    for (const Table3Seed& r : runs) longest = std::max(longest, r[i].differences.size());
    for (std::size_t e = 0; e < longest; ++e) {
      std::vector<double> v;
      for (const Table3Seed& r : runs)
        if (e < r[i].differences.size()) v.push_back(r[i].differences[e]);
      diff[i].push_back(stats_of(v));
    }
    std::vector<Table3Score> scores;
    for (const Table3Seed& r : runs) scores.push_back(score(r[i], min_range));
    long detected = 0, missed = 0, missed_after_early = 0, reached = 0, early = 0, seeds_early = 0;
    std::vector<double> detected_at, early_ahead;
    std::vector<Json> per_seed;
    for (std::size_t s = 0; s < n; ++s) {
      const Table3Score& sc = scores[s];
      const Table3Row& r = runs[s][i];
      detected += sc.detected.has_value(), missed += sc.missed(), reached += sc.reached;
      missed_after_early += sc.missed() && sc.early > 0;
      early += sc.early, seeds_early += sc.early > 0;
      if (sc.detected) detected_at.push_back(double(*sc.detected + 1));
      std::vector<double> ahead_at_openings;
      for (std::size_t e : r.openings) {
        ahead_at_openings.push_back(r.far_ahead_m[e]);
        if (r.far_ahead_m[e] > min_range) early_ahead.push_back(r.far_ahead_m[e]);
      }
      per_seed.push_back(
          Json::Object()
              .add("verdict", Json::string(sc.verdict()))
              .add("evaluations", Json::integer(long(r.differences.size())))
              .add("openings", Json::array_of(r.openings, [](std::size_t e) { return Json::integer(long(e + 1)); }))
              .add("far_side_ahead_at_openings_m", numbers(ahead_at_openings, 3))
              .add("outcome", Json::string(to_string(r.outcome)))
              .json(0));
    }
    const Stats evaluations = over_seeds(runs, [&](const Table3Seed& r) { return r[i].differences.size(); });
    const Stats at = stats_of(detected_at), ahead = stats_of(early_ahead);
    Json::Object outcomes;
    for (MissionOutcome o : {MissionOutcome::Completed, MissionOutcome::TurnedBack, MissionOutcome::Stuck,
                             MissionOutcome::Undecided, MissionOutcome::GaveUp})
      outcomes.add(to_string(o),
                   Json::integer(std::lround(
                       over_seeds(runs, [&](const Table3Seed& r) { return r[i].outcome == o; }).mean * double(n))));
    const long stuck = std::lround(
        over_seeds(runs, [&](const Table3Seed& r) { return r[i].outcome == MissionOutcome::Stuck; }).mean * double(n));
    const long relabelled =
        std::lround(over_seeds(runs, [&](const Table3Seed& r) { return r[i].relabelled; }).mean * double(n));
    const long probed_traversable = std::lround(
        over_seeds(runs, [&](const Table3Seed& r) { return r[i].first_label == Label::Traversable; }).mean * double(n));

    std::printf("  %-4s paper:", kTable3Cases[i].name);
    for (double v : kPaperTable3[i]) v >= 0 ? std::printf(" %.3f", v) : std::printf("   -  ");
    std::printf(" detected %-3s | ours:", yes_no(kPaperTable3Detected[i]));
    for (std::size_t e = 0; e < 4 && e < diff[i].size(); ++e)
      std::printf(" %.3f+-%.3f (%zu)", diff[i][e].mean, diff[i][e].sd, diff[i][e].n);
    std::printf(
        " ...\n       %.1f evaluations; detected %ld/%zu (at evaluation %s), missed %ld (%ld after an early"
        " opening), never in view %ld;\n       early openings %ld in %ld seeds (far side %s m ahead);"
        " first probe traversable %ld/%zu, stuck %ld (relabelled %ld)\n",
        evaluations.mean, detected, n, detected_at.empty() ? "-" : pm(at).c_str(), missed, missed_after_early,
        long(n) - reached, early, seeds_early, early_ahead.empty() ? "-" : pm(ahead).c_str(), probed_traversable, n,
        stuck, relabelled);
    std::vector<Json> dm, ds, dn;
    for (const Stats& s : diff[i])
      dm.push_back(Json::number(s.mean)), ds.push_back(Json::number(s.sd)), dn.push_back(Json::integer(long(s.n)));
    rows.push_back(
        Json::Object()
            .add("object", Json::string(kTable3Cases[i].name))
            .add("differences_mean", Json::array(dm))
            .add("differences_sd", Json::array(ds))
            .add("differences_seeds", Json::array(dn))
            .add("evaluations", stats_json(evaluations, 2))
            .add("seeds_detected", Json::integer(detected))
            .add("detected_at_evaluation", numbers(detected_at, 0))
            .add("seeds_missed", Json::integer(missed))
            .add("seeds_missed_after_early_opening", Json::integer(missed_after_early))
            .add("seeds_never_in_view", Json::integer(long(n) - reached))
            .add("early_openings", Json::integer(early))
            .add("seeds_with_early_openings", Json::integer(seeds_early))
            .add("early_far_side_ahead_m", numbers(early_ahead, 3))
            .add("first_probe_traversable", Json::integer(probed_traversable))
            .add("outcomes", outcomes.json(6))
            .add("seeds_relabelled", Json::integer(relabelled))
            .add("per_seed", Json::array(per_seed))
            .add("paper_differences", Json::array_of(std::vector<double>(kPaperTable3[i], kPaperTable3[i] + 4),
                                                     [](double v) { return Json::number(v, 3); }))
            .add("paper_detected", Json::boolean(kPaperTable3Detected[i]))
            .json(4));
  }
  rep.results.add("table3", Json::Object()
                                .add("rho", Json::number(GistGate::Settings{}.rho, 3))
                                .add("step_m", Json::number(kTable3Step_m, 2))
                                .add("goal_m", Json::number(kTable3Goal_m, 2))
                                .add("camera_min_range_m", Json::number(min_range, 2))
                                .add("robot_length_m", Json::number(kRobotLength_m, 2))
                                .add("camera", Json::string("at the robot's front face, as in every experiment"))
                                .add("reference", Json::string("read at the object's near side, as the robot saw it"))
                                .add("rows", Json::array(rows))
                                .json(2));
  write_table3_svg(rep, diff);
}

}  // namespace field_trial
