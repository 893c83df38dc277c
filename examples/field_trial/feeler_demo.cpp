// feeler_demo: the paper's field trial (section III) in simulation. Runs Table I, Fig. 7, Fig. 9,
// Table II, Fig. 10 and Table III over several seeds (each seed draws new object instances, approach
// angles and sensor noise), prints each as mean +- standard deviation beside the paper's numbers, and
// writes results.json and SVG figures. Usage: feeler_demo [--out DIR] [--seed N] [--seeds M] [--jobs J] [--quick]
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "../common/json.hpp"
#include "calibration_trial.hpp"
#include "descriptor_study.hpp"
#include "svg.hpp"
#include "trial.hpp"

using namespace field_trial;
using feeler_examples::Json;
using namespace feeler;
using feeler::sim::ObjectKind;

namespace {

struct Options {
  std::string out = "results";
  std::uint64_t seed = 1;  ///< the first seed; the run uses seed, seed + 1, ...
  int seeds = 0;           ///< 0: the mode's default (10, --quick 2)
  int jobs = 0;            ///< 0: one per core, at most one per seed
  bool quick = false;
};

/// How much each experiment draws per seed; --quick shrinks every one (CI runs it under the sanitizers).
struct Sizes {
  int seeds = 10;
  int views_per_object = 4;   ///< Fig. 7: approaches to each data set 1 object
  int novel_encounters = 20;  ///< Fig. 9: the paper's 20 encounters with each novel object
  int fig10_queries = 3;      ///< Fig. 10: new approaches to novel object 1 per memory size
  /// The descriptor study (not a section III experiment, and the run's costliest part): replicates of
  /// instances per kind and half. Four instances, so that leaving an object out leaves three of its kind.
  int study_replicates = 3;
  int study_instances = 4;
  /// The calibration experiment's noise columns (2x and 4x the Kinect model); without them only 1x.
  bool calibration_noise_study = true;
  /// A 320 x 240 camera with the same field of view: a quarter of the pixels to render and read.
  bool half_vga = false;
};

Sizes sizes_for(const Options& o) {
  Sizes s;
  if (o.quick) s = {2, 2, 6, 2, 1, 1, false, true};  // CI (twice, once under the sanitizers): the path, not the numbers
  if (o.seeds > 0) s.seeds = o.seeds;
  s.study_replicates = std::min(s.study_replicates, s.seeds);  // the first seeds' tasks run them
  return s;
}

// Paper values (section III).
constexpr int kPaperTable1[3][9] = {
    {3, 0, 0, 0, 0, 0, 0, 0, 0}, {5, 3, 2, 1, 3, 2, 2, 4, 2}, {11, 2, 14, 11, 4, 14, 10, 2, 2}};
constexpr double kPaperFig7[2] = {0.67, 0.78};                                      // k = 1, k = 3
constexpr int kPaperFig7Confusion[2][2][2] = {{{2, 2}, {1, 4}}, {{3, 1}, {1, 4}}};  // [k][actual T, N][pred T, N]
constexpr double kPaperTable2Confidence[9] = {0.42, 0.37, 0.33, 0.65, 0.48, 0.49, 0.60, 0.44, 0.23};
constexpr bool kPaperTable2Correct[9] = {true, false, true, true, true, true, true, false, false};
constexpr double kPaperTable3[4][4] = {
    {0.019, 0.013, 0.014, 0.055}, {0.011, 0.009, 0.021, 0.031}, {0.020, 0.018, 0.008, -1}, {0.014, 0.059, -1, -1}};
constexpr bool kPaperTable3Detected[4] = {true, true, false, true};
constexpr float kAlpha = 0.8f;      // the paper agent's cutoff (the planner's default, 1, suits the calibrated memory)
constexpr float kSkip = 0.9f;       // the paper agent's skip level for 1 - d, reported in results.json
constexpr float kNeverSkip = 2.0f;  // experiments that must probe every time
constexpr double kTable3Step_m = 0.1;      // the robot's progression between evaluations
constexpr int kTable3MaxEvaluations = 12;  // per traversal
const char* kLetters = "abcdefghi";
const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

const char* yes_no(bool b) { return b ? "yes" : "no"; }
std::string object_name(std::size_t i) { return std::string("(") + kLetters[i] + ") " + to_string(sim::kDataSet1[i]); }

Json stats_json(const Stats& s, int digits = 4) {
  return Json::Object()
      .add("mean", Json::number(s.mean, digits))
      .add("sd", Json::number(s.sd, digits))
      .add("min", Json::number(s.min, digits))
      .add("max", Json::number(s.max, digits))
      .json(0);
}
Json numbers(const std::vector<double>& v, int digits = 4) {
  return Json::array_of(v, [digits](double x) { return Json::number(x, digits); });
}
/// "0.78 +- 0.09" (percent: "78 +- 9%").
std::string pm(const Stats& s, bool percent = false) {
  char b[48];
  if (percent)
    std::snprintf(b, sizeof b, "%.0f +- %.0f%%", 100 * s.mean, 100 * s.sd);
  else
    std::snprintf(b, sizeof b, "%.2f +- %.2f", s.mean, s.sd);
  return b;
}

// ================================================================ one seed: every experiment's raw results
/// The data one seed draws: data set 1 (first approach to each object), further approaches to the same
/// instances (Fig. 7), and the two novel objects met from many approaches (data set 2, Fig. 9, Fig. 10).
struct DataSets {
  std::vector<Encounter> set1;
  std::vector<Encounter> set1_views;      ///< views_per_object approaches to each set 1 object, the first is set1's
  std::vector<std::uint64_t> view_group;  ///< the object (index into data set 1) of each view
  std::vector<Encounter> set2;            ///< novel object 1's encounters, then novel object 2's
  std::vector<Encounter> fig10_queries;   ///< further approaches to novel object 1
};

struct SeedContext {
  const sim::DepthCamera& camera;
  const Sizes& sizes;
  std::uint64_t seed;
  std::uint64_t seed_base;       ///< the seed spread out: each experiment adds its own offset
  TrialCalibration calibration;  ///< run first; every agent of this seed uses its T_antenna_camera
  PaperAgent agent;              ///< never skips; perceives every encounter, plans Table I and Fig. 4
  DataSets data;
  const Isometry3<float>& T() const { return calibration.T_antenna_camera; }
};

void draw_data_sets(SeedContext& c) {
  for (ObjectKind k : sim::kDataSet1)
    c.data.set1.push_back(encounter(c.agent, c.camera, k, c.seed_base + 1 + std::uint64_t(k)));
  for (std::size_t i = 0; i < 9; ++i)
    for (int v = 0; v < c.sizes.views_per_object; ++v) {
      const Encounter& first = c.data.set1[i];
      c.data.set1_views.push_back(v == 0 ? first
                                         : encounter_view(c.agent, c.camera, first.kind, first.seed, std::uint64_t(v)));
      c.data.view_group.push_back(i);
    }
  // The novel objects: one instance each, met from novel_encounters approaches (paper III.B: "from various angles").
  const int n = c.sizes.novel_encounters;
  for (std::size_t o = 0; o < 2; ++o)
    for (int v = 0; v < n; ++v)
      c.data.set2.push_back(
          encounter_view(c.agent, c.camera, sim::kDataSet2[o], c.seed_base + 20001 + o, std::uint64_t(v)));
  for (int q = 0; q < c.sizes.fig10_queries; ++q)
    c.data.fig10_queries.push_back(
        encounter_view(c.agent, c.camera, ObjectKind::NovelTraversable, c.seed_base + 20001, std::uint64_t(n + q)));
}

PaperMemory<> memory_of(const std::vector<Encounter>& es, std::size_t k) {
  PaperMemory<> m({.layout = LineHistogram<>().layout(), .k = k});
  for (std::size_t i = 0; i < es.size(); ++i) m.add(es[i].descriptor, es[i].truth(), double(i), Source::External);
  return m;
}

// ---------------------------------------------------------------- Table I (one seed)
struct Table1Row {
  int bands[3] = {0, 0, 0};  // [0.9,1], [0.7,0.9), [0.5,0.7)
  int moves = 0;             // antenna moves when probing only the targets >= 0.7 (until the first block)
  Label label = Label::Unknown;
  bool correct = false;
};

std::vector<Table1Row> table1_seed(SeedContext& c) {
  std::vector<Table1Row> rows;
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
    r.correct = r.label == e.truth();
    rows.push_back(r);
  }
  return rows;
}

// ---------------------------------------------------------------- Fig. 7 (one seed)
enum Protocol {
  kOneView,    ///< data set 1 as the paper has it (one view per object)
  kObjectOut,  ///< several views per object, every view of the held-out object left out
  kViewOut,    ///< the same views, only the held-out view left out (its siblings stay): not the paper's protocol
};
struct Fig7Seed {
  std::array<std::array<LeaveOneOut, 2>, 3> loo;  ///< [protocol][k = 1, 3]
};

Fig7Seed fig7_seed(const SeedContext& c) {
  Fig7Seed f;
  const PaperMemory<> m1 = memory_of(c.data.set1, 5), mv = memory_of(c.data.set1_views, 5);
  std::map<RecordId, std::uint64_t> group_of;  // memory_of adds in order: ids follow the views
  for (std::size_t s = 0; s < mv.store().slots(); ++s) group_of[mv.store().id(s)] = c.data.view_group[s];
  const std::size_t ks[2] = {1, 3};
  for (int i = 0; i < 2; ++i) {
    f.loo[kOneView][i] = leave_one_out(m1, ks[i]);
    f.loo[kObjectOut][i] = leave_one_out(mv, ks[i], [&](RecordId id) { return group_of.at(id); });
    f.loo[kViewOut][i] = leave_one_out(mv, ks[i]);
  }
  return f;
}

// ---------------------------------------------------------------- Fig. 9 (one seed)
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

Fig9Point fig9_point(const Decision<float>& d, const Encounter& e) {
  return {d.recall.confidence, d.recall.label, d.action, d.label, d.label == e.truth()};
}

/// The paper's agent (never skips) and the robot's own (recommended descriptor, calibrated memory, skip at
/// 0.8, novelty gate) meet the two novel objects in turn, each memory starting with data set 1.
Fig9Seed fig9_seed(const SeedContext& c) {
  Fig9Seed f;
  PaperAgent learner = make_agent(c.T(), kNeverSkip, kAlpha);
  Agent<> robot = make_robot_agent(c.T());
  for (const Encounter& e : c.data.set1) {
    learner.learn(e.descriptor, e.truth(), 0, Source::External);
    robot.learn(robot.describe(e.object), e.truth(), 0, Source::External);
  }
  std::vector<double> xa, ya, xb, yb;
  for (std::size_t i = 0; i < c.data.set2.size(); ++i) {
    const Encounter& e = c.data.set2[i];
    sim::SimAntenna a1(e.scene.world, e.scene.T_world_camera), a2(e.scene.world, e.scene.T_world_camera);
    f.paper_agent.push_back(fig9_point(learner.assess(e.frame, a1, double(i + 1)), e));
    f.robot.push_back(fig9_point(robot.assess(e.frame, a2, double(i + 1)), e));
    const bool first = i < std::size_t(c.sizes.novel_encounters);
    (first ? xa : xb).push_back(double(i + 1));
    (first ? ya : yb).push_back(f.paper_agent.back().confidence);
  }
  f.object1 = fit_line(xa, ya), f.object2 = fit_line(xb, yb);
  return f;
}

// ---------------------------------------------------------------- Table II (one seed)
std::vector<Recall> table2_seed(const SeedContext& c) {
  const PaperMemory<> m2 = memory_of(c.data.set2, 5);
  std::vector<Recall> out;
  for (const Encounter& e : c.data.set1) out.push_back(m2.recall(e.descriptor, 5));
  return out;
}

// ---------------------------------------------------------------- Fig. 10 (one seed)
constexpr std::array<float, 5> kFig10Alphas = {0.6f, 0.7f, 0.8f, 0.9f, 1.0f};

/// Per memory size (samples of novel object 1 on top of data set 1): the recall confidence as the memory
/// returns it (a wrong label included: the robot cannot know), and per alpha the planned targets and the
/// antenna moves executed (approach included, up to the first block), each a mean over the new approaches.
struct Fig10Seed {
  std::vector<int> sizes;
  std::vector<double> confidence, recalled_right;
  std::vector<std::array<double, 5>> planned, moves;  ///< [size][alpha]
};

Fig10Seed fig10_seed(const SeedContext& c) {
  Fig10Seed f;
  std::vector<HapticPlanner<float>> planners;
  for (float a : kFig10Alphas) planners.push_back(sim::haptic_planner(a));
  const auto& T = c.agent.settings().T_antenna_camera;
  for (int n = 0; n <= c.sizes.novel_encounters; n += 2) {
    PaperMemory<> m = memory_of(c.data.set1, 5);
    for (int i = 0; i < n; ++i) m.add(c.data.set2[std::size_t(i)].descriptor, Label::Traversable, 1, Source::Probe);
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

// ---------------------------------------------------------------- Table III (one seed)
struct Table3Row {
  std::vector<double> differences;        // |gist - reference| per evaluation
  std::vector<double> stuck_differences;  // the same while stuck (no progress: not evaluated)
  bool detected = false, stuck = false, relabelled = false;
  Label first_label = Label::Unknown;
};

/// One of Table III's objects; are the same shrub patch, with open space or a wall behind.
struct Table3Case {
  const char* name;
  ObjectKind kind;
  sim::Backdrop backdrop;
  std::uint64_t offset;
};
constexpr std::array<Table3Case, 4> kTable3Cases = {{{"A-1", ObjectKind::ShrubPatch, sim::Backdrop::Open, 40001},
                                                     {"A-2", ObjectKind::ShrubPatch, sim::Backdrop::Wall, 40001},
                                                     {"B", ObjectKind::FlimsyCanes, sim::Backdrop::Open, 40002},
                                                     {"C", ObjectKind::Twigs, sim::Backdrop::Open, 40003}}};

/// Probe, drive up to the object's near side, take the gist's reference there, then evaluate after every
/// kTable3Step_m of progress until the gate opens; a robot that makes no progress is stuck (three tries). The
/// camera is where it is in every experiment: at the centre of the robot's front face.
Table3Row traverse(const SeedContext& c, const Table3Case& tc, std::uint64_t seed) {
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

std::array<Table3Row, 4> table3_seed(const SeedContext& c) {
  std::array<Table3Row, 4> rows;
  for (std::size_t i = 0; i < 4; ++i) rows[i] = traverse(c, kTable3Cases[i], c.seed_base + kTable3Cases[i].offset);
  return rows;
}

// ---------------------------------------------------------------- the Fig. 3 loop on Table III's objects (one seed)
/// The mission runner's clock in the demo: the step count, so results.json does not depend on the machine.
struct StepClock {
  double t = 0;
  double now_s() { return t += 1; }
};
constexpr double kLoopGoal_m = 2.0;  // far enough past A-2's patch to meet its wall (0.5 m behind)

/// The robot's own agent, fresh, runs the whole loop (assess, probe if unsure, traverse with the gist gate,
/// verify again by touch when the gate opens, stop when stuck) on each of Table III's objects.
std::array<MissionReport, 4> loop_seed(const SeedContext& c) {
  std::array<MissionReport, 4> out;
  for (std::size_t i = 0; i < 4; ++i) {
    const Table3Case& tc = kTable3Cases[i];
    const std::uint64_t seed = c.seed_base + tc.offset;
    const sim::Scene scene = sim::make_scene(tc.kind, seed, tc.backdrop);
    sim::MissionRig rig(scene.world, c.camera, {}, seed * 37 + 5);
    Agent<> agent = make_robot_agent(c.T());
    MissionRunner<StepClock> runner({.goal_m = kLoopGoal_m});
    out[i] = runner.run(agent, rig.base(), rig.camera(), rig.antenna());
  }
  return out;
}

// ---------------------------------------------------------------- descriptors for real views (one seed)
template <class D>
std::vector<float> describe_object(const D& descriptor, const Encounter& e) {
  Cloud<float> ground = e.object;
  for (auto& p : ground) p.y() -= 0.3f;  // the camera is 0.3 m above the simulated ground
  return describe(descriptor, ground);
}

struct PaperSetRow {
  double ds1_k1 = 0, ds1_k3 = 0, ds1_views = 0, ds2 = 0, table2_right = 0;
};

/// Data sets 1 and 2 for one descriptor and its memory: leave-one-out on data set 1 (one view per object), on
/// several views per object with the object left out, on data set 2 (two objects: leaving one out would leave
/// a memory of one label, so views are left out), and Table II (data set 2 -> 1).
template <class MemoryT, class D>
PaperSetRow paper_sets(const D& descriptor, const DataSets& d) {
  std::map<RecordId, std::uint64_t> group_of;
  const auto memory_of = [&](const std::vector<Encounter>& es, bool groups) {
    MemoryT m({.layout = descriptor.layout(), .k = 5});
    for (std::size_t i = 0; i < es.size(); ++i) {
      const RecordId id = m.add(describe_object(descriptor, es[i]), es[i].truth(), 0, Source::External).id;
      if (groups) group_of[id] = d.view_group[i];
    }
    return m;
  };
  PaperSetRow r;
  const MemoryT m1 = memory_of(d.set1, false), mv = memory_of(d.set1_views, true), m2 = memory_of(d.set2, false);
  r.ds1_k1 = leave_one_out(m1, 1).accuracy;
  r.ds1_k3 = leave_one_out(m1, 3).accuracy;
  r.ds1_views = leave_one_out(mv, 5, [&](RecordId id) { return group_of.at(id); }).accuracy;
  r.ds2 = leave_one_out(m2, 5).accuracy;
  for (const Encounter& e : d.set1) r.table2_right += m2.recall(describe_object(descriptor, e)).label == e.truth();
  return r;
}

/// The line histogram and local geometry side by side.
using BothDescriptors = Concatenation<LineHistogram<>, LocalGeometry>;
BothDescriptors both_descriptors() { return BothDescriptors(LineHistogram<>(), LocalGeometry()); }

struct DescriptorSeed {
  std::array<PaperSetRow, 3> paper_sets;
  std::array<DescriptorStudy, 3> study;  ///< the study's replicate this seed's task ran, if any
};

/// `replicate` < 0: only the paper's data sets; otherwise that replicate of the descriptor study too.
DescriptorSeed descriptors_seed(const SeedContext& c, std::uint64_t first_seed, int replicate) {
  DescriptorSeed s;
  s.paper_sets = {paper_sets<PaperMemory<>>(LineHistogram<>(), c.data), paper_sets<Memory<>>(LocalGeometry(), c.data),
                  paper_sets<Memory<>>(both_descriptors(), c.data)};
  s.study = {DescriptorStudy{"line_histogram", "paper", {}, {}}, DescriptorStudy{"local_geometry", "default", {}, {}},
             DescriptorStudy{"line_histogram+local_geometry", "default", {}, {}}};
  if (replicate < 0) return s;
  // Far from the seeds the recommended defaults were chosen on (instances 1-12, 501-512, 1001-1012).
  const StudyData data =
      make_study_data(1000000 + 10000 * first_seed + 1000 * std::uint64_t(replicate), c.sizes.study_instances);
  study_descriptor<PaperMemory<>>(s.study[0], LineHistogram<>(), data);
  study_descriptor<Memory<>>(s.study[1], LocalGeometry(), data);
  study_descriptor<Memory<>>(s.study[2], both_descriptors(), data);
  return s;
}

/// Every experiment's results for one seed.
struct SeedRun {
  std::uint64_t seed = 0;
  std::vector<Label> set1_truth;  ///< data set 1's labels, (a)-(i)
  std::vector<Table1Row> table1;
  Fig7Seed fig7;
  Fig9Seed fig9;
  std::vector<Recall> table2;
  Fig10Seed fig10;
  std::array<Table3Row, 4> table3;
  std::array<MissionReport, 4> loop;  ///< the Fig. 3 loop on Table III's objects
  DescriptorSeed descriptors;
  Plan<float> shrub_plan;                                ///< Fig. 4 and Fig. 5: data set 1's shrub (d) at confidence 0
  CalibrationError calibration;                          ///< the trial's own calibration against the truth
  std::vector<std::vector<CalibrationError>> cal_study;  ///< [grid][noise] (calibration_trial.hpp)
};

SeedRun run_seed(const sim::DepthCamera& camera, const Sizes& sizes, std::uint64_t first_seed, int index) {
  const std::uint64_t seed = first_seed + std::uint64_t(index);
  const std::uint64_t seed_base = seed * 1000003;
  // The robot calibrates its antenna before anything else (paper II.B); only the estimate reaches the agents.
  TrialCalibration calibration = calibrate_in_trial(camera, study_seed(seed_base + 50001, kTrialGrid, 0));
  if (!calibration.result.ok())
    throw std::runtime_error("seed " + std::to_string(seed) +
                             ": the babbling calibration failed: " + to_string(calibration.result.status));
  const Isometry3<float> T = calibration.T_antenna_camera;
  SeedContext c{camera, sizes, seed, seed_base, std::move(calibration), make_agent(T, kNeverSkip, kAlpha), {}};
  draw_data_sets(c);
  SeedRun r;
  r.seed = seed;
  r.calibration = c.calibration.error;
  r.cal_study = calibration_study(camera, seed_base + 50001, r.calibration, sizes.calibration_noise_study);
  for (const Encounter& e : c.data.set1) r.set1_truth.push_back(e.truth());
  r.table1 = table1_seed(c);
  r.fig7 = fig7_seed(c);
  r.fig9 = fig9_seed(c);
  r.table2 = table2_seed(c);
  r.fig10 = fig10_seed(c);
  r.table3 = table3_seed(c);
  r.loop = loop_seed(c);
  r.descriptors = descriptors_seed(c, first_seed, index < sizes.study_replicates ? index : -1);
  r.shrub_plan = c.agent.planner().plan(c.data.set1[3].object, c.T(), c.agent.ground(), 0.0f);
  return r;
}

/// Runs the seeds on `jobs` threads; each seed is independent, so the results do not depend on `jobs`.
std::vector<SeedRun> run_seeds(const Options& opt, const Sizes& sizes, int jobs) {
  const sim::DepthCamera camera =
      sizes.half_vga
          ? sim::DepthCamera(
                {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5})
          : sim::DepthCamera();
  std::vector<SeedRun> runs(std::size_t(sizes.seeds));
  std::atomic<int> next{0}, done{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;  // the first seed that threw: rethrown once every thread has stopped
  const auto worker = [&] {
    for (int i; (i = next++) < sizes.seeds;) {
      try {
        runs[std::size_t(i)] = run_seed(camera, sizes, opt.seed, i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = sizes.seeds;
        return;
      }
      std::fprintf(stderr, "  seed %llu done (%d/%d)\n", static_cast<unsigned long long>(opt.seed + std::uint64_t(i)),
                   ++done, sizes.seeds);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return runs;
}

// ================================================================ reports: over the seeds, beside the paper
struct Report {
  const Options& opt;
  const Sizes& sizes;
  const std::vector<SeedRun>& runs;
  Json::Object& results;
  std::vector<std::string>& figures;

  template <class F>
  Stats over_seeds(F&& f) const {
    std::vector<double> v;
    for (const SeedRun& r : runs) v.push_back(double(f(r)));
    return stats_of(v);
  }
  template <class F>
  std::vector<double> per_seed(F&& f) const {
    std::vector<double> v;
    for (const SeedRun& r : runs) v.push_back(double(f(r)));
    return v;
  }
  std::string path(const std::string& name) {
    figures.push_back(name);
    return opt.out + "/" + name;
  }
};

void add_settings(Report& rep) {
  std::vector<Json> seeds;
  for (const SeedRun& r : rep.runs) seeds.push_back(Json::integer(long(r.seed)));
  rep.results.add("seed", Json::integer(long(rep.opt.seed)));
  rep.results.add("seeds", Json::array(seeds));
  rep.results.add(
      "settings",
      Json::Object()
          .add("quick", Json::boolean(rep.opt.quick))
          .add("camera", Json::string(rep.sizes.half_vga ? "320x240, fx = fy = 262.5, at the robot's front face"
                                                         : "640x480, fx = fy = 525, at the robot's front face"))
          .add("skip_confidence", Json::number(kSkip))
          .add("alpha", Json::number(kAlpha))
          .add("voxel_leaf_m", Json::number(0.01))
          .add("descriptor", Json::string("line histogram 16 x 14, 56 floats"))
          .add("metric", Json::string("weighted L1, equal weights"))
          .add("rho", Json::number(GistGate::Settings{}.rho))
          .add("views_per_object", Json::integer(rep.sizes.views_per_object))
          .add("novel_encounters_each", Json::integer(rep.sizes.novel_encounters))
          .add("fig10_queries", Json::integer(rep.sizes.fig10_queries))
          .add("spread", Json::string("sample standard deviation over the seeds"))
          .json(2));
}

// ---------------------------------------------------------------- Table I
// ---------------------------------------------------------------- calibration (paper II.B, thesis ch. 4.3)
/// Translation and rotation error of the calibrations that succeeded, and how many failed.
struct CalibrationCell {
  Stats translation_mm, rotation_deg, rms_mm;
  std::size_t failed = 0;
};
CalibrationCell cell_over(const Report& rep, const std::function<const CalibrationError&(const SeedRun&)>& of) {
  std::vector<double> t, r, rms;
  CalibrationCell c;
  for (const SeedRun& run : rep.runs) {
    const CalibrationError& e = of(run);
    if (!e.ok) {
      ++c.failed;
      continue;
    }
    t.push_back(e.translation_mm), r.push_back(e.rotation_deg), rms.push_back(e.rms_mm);
  }
  c.translation_mm = stats_of(t), c.rotation_deg = stats_of(r), c.rms_mm = stats_of(rms);
  return c;
}

void write_calibration_svg(Report& rep, const std::vector<std::vector<CalibrationCell>>& cells, bool rotation) {
  SvgPlot p(
      rotation ? "Calibration: rotation error vs babbling poses" : "Calibration: translation error vs babbling poses",
      "babbling poses", rotation ? "rotation error (deg)" : "translation error (mm)");
  double top = 0;
  for (const auto& row : cells)
    for (const CalibrationCell& c : row) {
      const Stats& s = rotation ? c.rotation_deg : c.translation_mm;
      top = std::max(top, s.mean + s.sd);
    }
  p.range(0, double(study_grids().back().poses()), 0, top > 0 ? top : 1);
  for (std::size_t n = 0; n < cells.front().size(); ++n) {
    std::vector<std::pair<double, double>> xy;
    for (std::size_t g = 0; g < cells.size(); ++g) {
      const Stats& s = rotation ? cells[g][n].rotation_deg : cells[g][n].translation_mm;
      if (s.n == 0) continue;  // every seed failed: nothing to draw
      const double x = double(study_grids()[g].poses()) + 0.4 * (double(n) - 1);
      xy.emplace_back(x, s.mean);
      p.error_bar(x, s.mean, s.sd, kColours[n]);
    }
    p.line(xy, kColours[n]);
    char label[48];
    std::snprintf(label, sizeof label, "noise %gx Kinect (mean +- sd)", kStudyNoise[n]);
    p.legend(label, kColours[n], SvgPlot::Swatch::Line);
  }
  p.write(rep.path(rotation ? "calibration_rotation.svg" : "calibration_error.svg"));
}

void report_calibration(Report& rep) {
  const std::size_t n = rep.runs.size();
  const CalibrationCell trial =
      cell_over(rep, [](const SeedRun& r) -> const CalibrationError& { return r.calibration; });
  std::printf(
      "\nCalibration (paper II.B), run first in every seed: %zu babbling poses in front of an empty scene, the\n"
      "  background learned, the tip found by RANSAC, T_antenna_camera fitted to the pairs; every experiment below\n"
      "  uses that estimate. Against the simulator's mount, over %zu seeds: translation %.2f +- %.2f mm, rotation\n"
      "  %.3f +- %.3f deg (fit rms %.2f mm, which is what a robot without the truth sees)\n",
      study_grids()[kTrialGrid].poses(), n, trial.translation_mm.mean, trial.translation_mm.sd, trial.rotation_deg.mean,
      trial.rotation_deg.sd, trial.rms_mm.mean);

  const std::size_t columns = rep.runs.front().cal_study.front().size();
  std::vector<std::vector<CalibrationCell>> cells(study_grids().size());
  for (std::size_t g = 0; g < cells.size(); ++g)
    for (std::size_t k = 0; k < columns; ++k)
      cells[g].push_back(
          cell_over(rep, [g, k](const SeedRun& r) -> const CalibrationError& { return r.cal_study[g][k]; }));
  std::printf(
      "Calibration error vs babbling poses and sensor noise (thesis ch. 4.3; the text we have gives no figures to\n"
      "  compare), translation mm / rotation deg, mean +- sd over %zu seeds\n  poses",
      n);
  for (std::size_t k = 0; k < columns; ++k) std::printf("   noise %gx Kinect        ", kStudyNoise[k]);
  std::printf("\n");
  for (std::size_t g = 0; g < cells.size(); ++g) {
    std::printf("  %5zu", study_grids()[g].poses());
    for (const CalibrationCell& c : cells[g]) {
      if (c.failed == n) {
        std::printf("   failed in every seed     ");
        continue;
      }
      std::printf("   %5.2f+-%4.2f / %5.3f+-%5.3f", c.translation_mm.mean, c.translation_mm.sd, c.rotation_deg.mean,
                  c.rotation_deg.sd);
      if (c.failed) std::printf(" (%zu failed)", c.failed);
    }
    std::printf("\n");
  }

  auto cell_json = [](const CalibrationCell& c) {
    return Json::Object()
        .add("translation_mm", stats_json(c.translation_mm, 3))
        .add("rotation_deg", stats_json(c.rotation_deg, 4))
        .add("rms_mm", stats_json(c.rms_mm, 3))
        .add("seeds_failed", Json::integer(long(c.failed)))
        .json(6);
  };
  std::vector<Json> rows;
  for (std::size_t g = 0; g < cells.size(); ++g)
    rows.push_back(Json::Object()
                       .add("poses", Json::integer(long(study_grids()[g].poses())))
                       .add("by_noise", Json::array_of(cells[g], cell_json))
                       .json(4));
  std::vector<double> noise(kStudyNoise, kStudyNoise + columns);
  rep.results.add("calibration", Json::Object()
                                     .add("trial_poses", Json::integer(long(study_grids()[kTrialGrid].poses())))
                                     .add("trial", cell_json(trial))
                                     .add("noise_scales", numbers(noise, 2))
                                     .add("study", Json::array(rows))
                                     .json(2));
  write_calibration_svg(rep, cells, false);
  write_calibration_svg(rep, cells, true);
}

void report_table1(Report& rep) {
  std::printf(
      "\nTable I. Probe points per score band at confidence 0 (paper / ours, mean +- sd over %zu seeds);\n"
      "         probing only the points > 0.7 classifies right in how many seeds?\n",
      rep.runs.size());
  std::printf("  %-20s %-8s %-15s %-15s %-15s %s\n", "object", "", "[0.9, 1.0]", "[0.7, 0.9)", "[0.5, 0.7)",
              "> 0.7 right");
  std::vector<Json> rows;
  for (std::size_t i = 0; i < 9; ++i) {
    Stats bands[3];
    for (int b = 0; b < 3; ++b) bands[b] = rep.over_seeds([&](const SeedRun& r) { return r.table1[i].bands[b]; });
    const Stats right = rep.over_seeds([&](const SeedRun& r) { return r.table1[i].correct; });
    const Stats moves = rep.over_seeds([&](const SeedRun& r) { return r.table1[i].moves; });
    std::printf("  %-20s", object_name(i).c_str());
    for (int b = 0; b < 3; ++b) std::printf(" %2d / %4.1f +- %-4.1f", kPaperTable1[b][i], bands[b].mean, bands[b].sd);
    std::printf("  yes / %.0f of %zu\n", right.mean * double(right.n), right.n);
    rows.push_back(
        Json::Object()
            .add("object", Json::string(object_name(i)))
            .add("traversable", Json::boolean(rep.runs.front().set1_truth[i] == Label::Traversable))
            .add("band_0.9_1.0", stats_json(bands[0], 2))
            .add("band_0.7_0.9", stats_json(bands[1], 2))
            .add("band_0.5_0.7", stats_json(bands[2], 2))
            .add("paper_bands", Json::array({Json::integer(kPaperTable1[0][i]), Json::integer(kPaperTable1[1][i]),
                                             Json::integer(kPaperTable1[2][i])}))
            .add("moves_above_0.7", stats_json(moves, 2))
            .add("seeds_right_above_0.7", Json::integer(std::lround(right.mean * double(right.n))))
            .json(4));
  }
  rep.results.add("table1", Json::array(rows));
}

// ---------------------------------------------------------------- Fig. 7
Json loo_json(Report& rep, Protocol protocol, int ki) {
  const auto acc = rep.per_seed([&](const SeedRun& r) { return r.fig7.loo[protocol][ki].accuracy; });
  std::vector<Json> rows;  // the confusion summed over the seeds; rows actual T, N; columns predicted T, N
  for (Label t : {Label::Traversable, Label::NotTraversable}) {
    std::vector<Json> row;
    for (Label p : {Label::Traversable, Label::NotTraversable}) {
      std::size_t sum = 0;
      for (const SeedRun& r : rep.runs) sum += r.fig7.loo[protocol][ki].at(t, p);
      row.push_back(Json::integer(long(sum)));
    }
    rows.push_back(Json::array(row));
  }
  return Json::Object()
      .add("accuracy", stats_json(stats_of(acc)))
      .add("per_seed", numbers(acc))
      .add("confusion_summed_actual_T_N_predicted_T_N", Json::array(rows))
      .json(4);
}

/// Per data set 1 object: in how many seeds leave-one-out at k = 3 (one view per object) got it right.
std::vector<int> fig7_right_per_object(const Report& rep) {
  std::vector<int> right(9, 0);
  for (const SeedRun& r : rep.runs)
    for (std::size_t i = 0; i < 9; ++i)  // predictions in record id order: data set 1's order
      right[i] += r.fig7.loo[kOneView][1].predictions[i].predicted == r.fig7.loo[kOneView][1].predictions[i].truth;
  return right;
}

void write_fig7_svg(Report& rep, const Stats acc[3][2]) {
  SvgPlot p("Fig. 7: leave-one-out accuracy on data set 1", "neighbours k", "accuracy");
  p.x_categories({"k = 1", "k = 3"});
  p.range(0, 1, 0, 1);
  const char* names[3] = {"one view per object", "views per object, object left out",
                          "views per object, view left out"};
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 2; ++k) {
      const double x = k + 0.15 * (s - 1);
      p.error_bar(x, acc[s][k].mean, acc[s][k].sd, kColours[s]);
      p.point(x, acc[s][k].mean, kColours[s], 4);
    }
    p.legend(std::string("ours: ") + names[s] + " (mean +- sd)", kColours[s]);
  }
  for (int k = 0; k < 2; ++k) p.paper_point(k - 0.15, kPaperFig7[k]);
  p.legend("paper (9 objects, one view each)", "black", SvgPlot::Swatch::Paper);
  p.write(rep.path("fig7_loo.svg"));
}

void report_fig7(Report& rep) {
  Stats acc[3][2];
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < 2; ++k) acc[s][k] = rep.over_seeds([&](const SeedRun& r) { return r.fig7.loo[s][k].accuracy; });
  const std::size_t n = rep.runs.size();
  std::printf("\nFig. 7. Leave-one-out on data set 1, accuracy (paper / ours, mean +- sd over %zu seeds)\n", n);
  for (int k = 0; k < 2; ++k) {
    const auto sum = [&](Label t, Label p) {
      std::size_t s = 0;
      for (const SeedRun& r : rep.runs) s += r.fig7.loo[kOneView][k].at(t, p);
      return double(s) / double(n);
    };
    std::printf(
        "  k = %d, one view per object (the paper's protocol): %.0f%% / %s   mean confusion actual T: %d %d / "
        "%.1f %.1f  actual N: %d %d / %.1f %.1f\n",
        k ? 3 : 1, 100 * kPaperFig7[k], pm(acc[0][k], true).c_str(), kPaperFig7Confusion[k][0][0],
        kPaperFig7Confusion[k][0][1], sum(Label::Traversable, Label::Traversable),
        sum(Label::Traversable, Label::NotTraversable), kPaperFig7Confusion[k][1][0], kPaperFig7Confusion[k][1][1],
        sum(Label::NotTraversable, Label::Traversable), sum(Label::NotTraversable, Label::NotTraversable));
  }
  std::printf("  %d views per object, every view of the held-out object left out: k = 1 %s, k = 3 %s\n",
              rep.sizes.views_per_object, pm(acc[1][0], true).c_str(), pm(acc[1][1], true).c_str());
  std::printf("  (only the view left out, its sibling views kept: k = 1 %s, k = 3 %s; not the paper's protocol)\n",
              pm(acc[2][0], true).c_str(), pm(acc[2][1], true).c_str());
  const std::vector<int> right = fig7_right_per_object(rep);
  std::printf("  k = 3, one view: seeds right per object:");
  for (std::size_t i = 0; i < 9; ++i) std::printf(" (%c) %d", kLetters[i], right[i]);
  std::printf(" of %zu\n", n);
  std::vector<Json> per_object;
  for (std::size_t i = 0; i < 9; ++i) per_object.push_back(Json::integer(right[i]));
  rep.results.add("fig7_loo", Json::Object()
                                  .add("paper_accuracy_k1", Json::number(kPaperFig7[0], 2))
                                  .add("paper_accuracy_k3", Json::number(kPaperFig7[1], 2))
                                  .add("one_view_k1", loo_json(rep, kOneView, 0))
                                  .add("one_view_k3", loo_json(rep, kOneView, 1))
                                  .add("views_per_object", Json::integer(rep.sizes.views_per_object))
                                  .add("object_out_k1", loo_json(rep, kObjectOut, 0))
                                  .add("object_out_k3", loo_json(rep, kObjectOut, 1))
                                  .add("view_out_k1", loo_json(rep, kViewOut, 0))
                                  .add("view_out_k3", loo_json(rep, kViewOut, 1))
                                  .add("one_view_k3_seeds_right_per_object", Json::array(per_object))
                                  .json(2));
  write_fig7_svg(rep, acc);
}

// ---------------------------------------------------------------- Fig. 9
/// Mean and sd of one agent's confidence at each encounter.
std::vector<Stats> confidence_per_encounter(const Report& rep, std::vector<Fig9Point> Fig9Seed::*agent) {
  std::vector<Stats> out;
  for (std::size_t i = 0; i < (rep.runs.front().fig9.*agent).size(); ++i)
    out.push_back(rep.over_seeds([&](const SeedRun& r) { return (r.fig9.*agent)[i].confidence; }));
  return out;
}

void write_fig9_svg(Report& rep, const std::vector<Stats>& conf) {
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
    const Stats a = rep.over_seeds([&](const SeedRun& r) { return (o ? r.fig9.object2 : r.fig9.object1).intercept; });
    const Stats b = rep.over_seeds([&](const SeedRun& r) { return (o ? r.fig9.object2 : r.fig9.object1).slope; });
    p.line({{o * n + 1, a.mean + b.mean * (o * n + 1)}, {(o + 1) * n, a.mean + b.mean * (o + 1) * n}}, kColours[o],
           true);
  }
  p.legend("object 1 (traversable), mean", kColours[0]);
  p.legend("object 2 (not traversable), mean", kColours[1]);
  p.legend("+- sd over the seeds", "#777777", SvgPlot::Swatch::Band);
  p.legend("linear fit per object (mean)", "#777777", SvgPlot::Swatch::Dashed);
  p.write(rep.path("fig9_confidence.svg"));
}

void report_fig9(Report& rep) {
  const int n = rep.sizes.novel_encounters;
  const std::vector<Stats> conf = confidence_per_encounter(rep, &Fig9Seed::paper_agent);
  const std::vector<Stats> robot = confidence_per_encounter(rep, &Fig9Seed::robot);
  const Stats s1 = rep.over_seeds([](const SeedRun& r) { return r.fig9.object1.slope; });
  const Stats s2 = rep.over_seeds([](const SeedRun& r) { return r.fig9.object2.slope; });
  const auto count = [&](std::vector<Fig9Point> Fig9Seed::*agent, auto pred) {
    return rep.over_seeds([&](const SeedRun& r) {
      int c = 0;
      for (const Fig9Point& p : r.fig9.*agent) c += pred(p);
      return c;
    });
  };
  const Stats robot_probed = count(&Fig9Seed::robot, [](const Fig9Point& p) { return p.action == Action::Probed; });
  const Stats robot_memory = count(&Fig9Seed::robot, [](const Fig9Point& p) { return p.action == Action::FromMemory; });
  const Stats robot_memory_wrong =
      count(&Fig9Seed::robot, [](const Fig9Point& p) { return p.action == Action::FromMemory && !p.right; });
  std::printf(
      "\nFig. 9. Recall confidence per encounter, mean over %zu seeds (paper: a rising trend for each object, "
      "low at the second's first meeting)\n  ",
      rep.runs.size());
  for (std::size_t i = 0; i < conf.size(); ++i) std::printf("%.2f%s", conf[i].mean, (i + 1) % 10 ? " " : "\n  ");
  std::printf(
      "\n  fit slope per encounter: object 1 %s, object 2 %s; first meeting of object 2: %s "
      "(last of object 1: %s)\n",
      pm(s1).c_str(), pm(s2).c_str(), pm(conf[std::size_t(n)]).c_str(), pm(conf[std::size_t(n - 1)]).c_str());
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
                              .add("paper", Json::string("rising confidence for both objects; low at the second "
                                                         "object's first meeting"))
                              .add("robot_confidence_mean", Json::array(rmeans))
                              .add("robot_probed", stats_json(robot_probed, 2))
                              .add("robot_from_memory", stats_json(robot_memory, 2))
                              .add("robot_from_memory_wrong", stats_json(robot_memory_wrong, 2))
                              .json(2));
  write_fig9_svg(rep, conf);
}

// ---------------------------------------------------------------- Table II
void write_table2_svg(Report& rep, const std::vector<Stats>& conf) {
  SvgPlot p("Table II: data set 1 recalled from data set 2, k = 5", "object of data set 1", "recall confidence");
  std::vector<std::string> cats;
  for (std::size_t i = 0; i < 9; ++i) cats.push_back(std::string("(") + kLetters[i] + ")");
  p.x_categories(cats);
  p.range(0, 8, 0, 1);
  for (std::size_t i = 0; i < 9; ++i) {
    p.error_bar(double(i) + 0.1, conf[i].mean, conf[i].sd, kColours[0]);
    p.point(double(i) + 0.1, conf[i].mean, kColours[0], 4);
    p.paper_point(double(i) - 0.1, kPaperTable2Confidence[i]);
  }
  p.legend("ours (mean +- sd over the seeds)", kColours[0]);
  p.legend("paper", "black", SvgPlot::Swatch::Paper);
  p.write(rep.path("table2_confidence.svg"));
}

void report_table2(Report& rep) {
  const std::size_t n = rep.runs.size();
  std::printf(
      "\nTable II. Data set 1 classified from data set 2 only, k = 5 (paper / ours, mean +- sd over %zu seeds)\n"
      "  object               traversable  confidence          classified right\n",
      n);
  std::vector<Json> rows;
  std::vector<Stats> conf;
  for (std::size_t i = 0; i < 9; ++i) {
    const Label truth = rep.runs.front().set1_truth[i];
    const bool truth_t = truth == Label::Traversable;
    conf.push_back(rep.over_seeds([&](const SeedRun& r) { return r.table2[i].confidence; }));
    const Stats right = rep.over_seeds([&](const SeedRun& r) { return r.table2[i].label == truth; });
    std::printf("  %-20s %-11s  %.2f / %s  %s / %.0f of %zu\n", object_name(i).c_str(), yes_no(truth_t),
                kPaperTable2Confidence[i], pm(conf[i]).c_str(), kPaperTable2Correct[i] ? "right" : "wrong",
                right.mean * double(n), n);
    rows.push_back(Json::Object()
                       .add("object", Json::string(object_name(i)))
                       .add("traversable", Json::boolean(truth_t))
                       .add("confidence", stats_json(conf[i]))
                       .add("seeds_right", Json::integer(std::lround(right.mean * double(n))))
                       .add("paper_confidence", Json::number(kPaperTable2Confidence[i], 2))
                       .add("paper_correct", Json::boolean(kPaperTable2Correct[i]))
                       .json(4));
  }
  const Stats right = rep.over_seeds([](const SeedRun& r) {
    int c = 0;
    for (std::size_t i = 0; i < 9; ++i) c += r.table2[i].label == r.set1_truth[i];
    return c;
  });
  // Do errors come with low confidence (the paper's observation)? Mean confidence of right and of wrong recalls.
  std::vector<double> c_right, c_wrong;
  for (const SeedRun& r : rep.runs)
    for (std::size_t i = 0; i < 9; ++i)
      (r.table2[i].label == r.set1_truth[i] ? c_right : c_wrong).push_back(r.table2[i].confidence);
  const Stats sr = stats_of(c_right), sw = stats_of(c_wrong);
  std::printf("  right: 6/9 / %s of 9; mean confidence of right recalls %s, of wrong ones %s\n", pm(right).c_str(),
              pm(sr).c_str(), pm(sw).c_str());
  rep.results.add("table2", Json::Object()
                                .add("right_of_9", stats_json(right, 2))
                                .add("paper_right_of_9", Json::integer(6))
                                .add("confidence_right", stats_json(sr))
                                .add("confidence_wrong", stats_json(sw))
                                .add("rows", Json::array(rows))
                                .json(2));
  write_table2_svg(rep, conf);
}

// ---------------------------------------------------------------- Fig. 10
void write_fig10_svg(Report& rep, const std::vector<int>& sizes, const std::vector<std::vector<Stats>>& v,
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

void report_fig10(Report& rep) {
  const std::vector<int>& sizes = rep.runs.front().fig10.sizes;
  std::vector<std::vector<Stats>> planned(5), moves(5);
  std::vector<Stats> conf, right;
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    conf.push_back(rep.over_seeds([&](const SeedRun& r) { return r.fig10.confidence[j]; }));
    right.push_back(rep.over_seeds([&](const SeedRun& r) { return r.fig10.recalled_right[j]; }));
    for (std::size_t a = 0; a < 5; ++a) {
      planned[a].push_back(rep.over_seeds([&](const SeedRun& r) { return r.fig10.planned[j][a]; }));
      moves[a].push_back(rep.over_seeds([&](const SeedRun& r) { return r.fig10.moves[j][a]; }));
    }
  }
  std::printf(
      "\nFig. 10. Haptic interactions vs samples of novel object 1 in memory, mean over %zu seeds x %d new "
      "approaches\n  (paper: fewer with more samples and with higher alpha). Confidence as recalled, right "
      "or wrong; planned targets / executed antenna moves (approach move included)\n  samples  conf  right ",
      rep.runs.size(), rep.sizes.fig10_queries);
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

// ---------------------------------------------------------------- Table III
void write_table3_svg(Report& rep, const std::vector<std::vector<Stats>>& diff) {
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

void report_table3(Report& rep) {
  const std::size_t n = rep.runs.size();
  std::printf(
      "\nTable III. |gist - reference| per evaluation, rho = 0.03 (paper | ours: mean +- sd over the seeds "
      "that reached that evaluation; detected in how many of %zu seeds)\n",
      n);
  std::vector<Json> rows;
  std::vector<std::vector<Stats>> diff(4);
  for (std::size_t i = 0; i < 4; ++i) {
    for (int e = 0; e < kTable3MaxEvaluations; ++e) {
      std::vector<double> v;
      for (const SeedRun& r : rep.runs)
        if (std::size_t(e) < r.table3[i].differences.size()) v.push_back(r.table3[i].differences[std::size_t(e)]);
      diff[i].push_back(stats_of(v));
    }
    const Stats detected = rep.over_seeds([&](const SeedRun& r) { return r.table3[i].detected; });
    const Stats stuck = rep.over_seeds([&](const SeedRun& r) { return r.table3[i].stuck; });
    const Stats relabelled = rep.over_seeds([&](const SeedRun& r) { return r.table3[i].relabelled; });
    const Stats evaluations = rep.over_seeds([&](const SeedRun& r) { return r.table3[i].differences.size(); });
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

// ---------------------------------------------------------------- descriptors for real views
/// One study experiment's balanced accuracy per replicate (the first seeds' tasks ran them).
std::vector<double> replicates(const Report& rep, std::size_t d, const std::string& key) {
  std::vector<double> v;
  for (int i = 0; i < rep.sizes.study_replicates; ++i)
    v.push_back(rep.runs[std::size_t(i)].descriptors.study[d].balanced.at(key).front());
  return v;
}

// ---------------------------------------------------------------- the Fig. 3 loop
void write_loop_svg(Report& rep) {
  const SeedRun& first = rep.runs.front();
  SvgPlot p("The Fig. 3 loop on Table III's objects (seed " + std::to_string(first.seed) + ")", "measured progress (m)",
            "|gist - reference|");
  double top = 2 * GistGate::Settings{}.rho, right = 0.5;
  for (const MissionReport& m : first.loop)
    for (const MissionEvent& e : m.trace) {
      right = std::max(right, e.measured_m);
      if (e.kind == MissionEvent::Kind::Step) top = std::max(top, e.traverse.difference);
    }
  p.range(0, right, 0, top);
  for (std::size_t i = 0; i < 4; ++i) {
    std::vector<std::pair<double, double>> xy;
    for (const MissionEvent& e : first.loop[i].trace) {
      if (e.kind == MissionEvent::Kind::Step) {
        xy.emplace_back(e.measured_m, e.traverse.difference);
        if (e.traverse.reassess) p.point(e.measured_m, e.traverse.difference, kColours[i], 4);
      } else if (e.kind == MissionEvent::Kind::Stuck) {
        p.point(e.measured_m, 0, kColours[i], 6);
      }
    }
    p.line(xy, kColours[i]);
    p.legend(std::string(kTable3Cases[i].name) + ": " + to_string(first.loop[i].outcome) + ", " +
                 std::to_string(first.loop[i].assessments) + " assessments",
             kColours[i], SvgPlot::Swatch::Line);
  }
  p.line({{0, GistGate::Settings{}.rho}, {right, GistGate::Settings{}.rho}}, "black", true);
  p.legend("large dot: the gate opened, a new probe", "black");
  p.legend("dot on the axis: stuck", "black");
  p.legend("rho = 0.03", "black", SvgPlot::Swatch::Dashed);
  p.write(rep.path("loop_trace.svg"));
}

void report_loop(Report& rep) {
  const std::size_t n = rep.runs.size();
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
          std::lround(rep.over_seeds([&](const SeedRun& r) { return r.loop[i].outcome == o; }).mean * double(n));
      std::printf(" %s %ld,", to_string(o), k);
      counts.add(to_string(o), Json::integer(k));
    }
    const Stats assessments = rep.over_seeds([&](const SeedRun& r) { return r.loop[i].assessments; });
    const Stats moves = rep.over_seeds([&](const SeedRun& r) { return r.loop[i].probe_moves; });
    const Stats measured = rep.over_seeds([&](const SeedRun& r) { return r.loop[i].measured_m; });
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
    std::ofstream(rep.opt.out + "/loop_trace_" + kTable3Cases[i].name + ".csv") << trace_csv(rep.runs.front().loop[i]);
  }
  rep.results.add("loop", Json::Object()
                              .add("goal_m", Json::number(kLoopGoal_m, 2))
                              .add("step_m", Json::number(MissionSettings{}.step_m, 3))
                              .add("objects", Json::array(rows))
                              .json(2));
  std::printf("  the first seed's traces: loop_trace_<object>.csv (one line per assessment, step and relabel)\n");
  write_loop_svg(rep);
}

void report_descriptors(Report& rep) {
  const std::size_t n = rep.runs.size();
  const auto& names = rep.runs.front().descriptors.study;
  std::printf(
      "\nDescriptors for real views. Data sets 1 and 2, accuracy, mean +- sd over %zu seeds (paper: k = 1 "
      "67%%, k = 3 78%%, Table II 6/9)\n  %-31s %-8s %-11s %-11s %-15s %-11s %s\n",
      n, "descriptor", "memory", "DS1 k1", "DS1 k3", "DS1 views k5", "DS2 k5", "Table II");
  Json::Object descriptors;
  std::array<std::vector<feeler::Prediction>, 3> pooled;
  for (std::size_t d = 0; d < 3; ++d) {
    const auto get = [&](double PaperSetRow::*f) {
      return rep.over_seeds([&](const SeedRun& r) { return r.descriptors.paper_sets[d].*f; });
    };
    const Stats k1 = get(&PaperSetRow::ds1_k1), k3 = get(&PaperSetRow::ds1_k3), vw = get(&PaperSetRow::ds1_views),
                ds2 = get(&PaperSetRow::ds2), t2 = get(&PaperSetRow::table2_right);
    std::printf("  %-31s %-8s %-11s %-11s %-15s %-11s %.1f/9\n", names[d].name.c_str(), names[d].memory.c_str(),
                pm(k1, true).c_str(), pm(k3, true).c_str(), pm(vw, true).c_str(), pm(ds2, true).c_str(), t2.mean);
    Json::Object experiments;
    for (const StudyExperiment& e : study_experiments()) {
      const auto v = replicates(rep, d, e.key);
      experiments.add(
          e.key,
          Json::Object().add("balanced_accuracy", stats_json(stats_of(v))).add("per_replicate", numbers(v)).json(8));
    }
    for (int i = 0; i < rep.sizes.study_replicates; ++i) {
      const auto& c = rep.runs[std::size_t(i)].descriptors.study[d].calibration;
      pooled[d].insert(pooled[d].end(), c.begin(), c.end());
    }
    descriptors.add(names[d].name, Json::Object()
                                       .add("memory", Json::string(names[d].memory))
                                       .add("data_set_1_k1", stats_json(k1))
                                       .add("data_set_1_k3", stats_json(k3))
                                       .add("data_set_1_views_object_out_k5", stats_json(vw))
                                       .add("data_set_2_k5", stats_json(ds2))
                                       .add("table2_right_of_9", stats_json(t2, 2))
                                       .add("experiments", experiments.json(6))
                                       .add("ece", Json::number(reliability(pooled[d]).ece))
                                       .json(4));
  }
  std::printf(
      "  Balanced accuracy, k = 5, mean +- sd over %d replicates of %d instances per kind and half (15 kinds, 2 "
      "views each):\n  %-27s",
      rep.sizes.study_replicates, rep.sizes.study_instances, "");
  for (const auto& s : names) std::printf(" %20s", s.name.substr(0, 20).c_str());
  std::printf("\n");
  for (const StudyExperiment& e : study_experiments()) {
    std::printf("  %-27s", e.title);
    for (std::size_t d = 0; d < 3; ++d) std::printf("         %s", pm(stats_of(replicates(rep, d, e.key))).c_str());
    std::printf("\n");
  }
  std::printf("  Calibration, pooled over the replicates and the first four rows: expected calibration error");
  for (std::size_t d = 0; d < 3; ++d) std::printf(" %s %.3f", names[d].name.c_str(), reliability(pooled[d]).ece);
  std::printf("\n  recommended: %s\n", kRecommendedDescriptorName);
  rep.results.add("descriptors", Json::Object()
                                     .add("recommended", Json::string(kRecommendedDescriptorName))
                                     .add("replicates", Json::integer(rep.sizes.study_replicates))
                                     .add("instances_per_kind", Json::integer(rep.sizes.study_instances))
                                     .add("results", descriptors.json(4))
                                     .json(2));
}

// ---------------------------------------------------------------- Fig. 4 and Fig. 5: one plan, seen from the front
/// The data range of a plan's points in the front view (antenna frame, height upward).
std::array<double, 4> front_view_range(const Plan<float>& plan) {
  std::array<double, 4> r = {1e9, -1e9, 1e9, -1e9};
  const auto grow = [&](const Point3<float>& q) {
    r[0] = std::min(r[0], double(q.x())), r[1] = std::max(r[1], double(q.x()));
    r[2] = std::min(r[2], double(-q.y())), r[3] = std::max(r[3], double(-q.y()));
  };
  for (const auto& c : plan.cut) grow(c.point_A);
  for (const auto& t : plan.targets) grow(t.surface_point_A), grow(t.position_A);
  return r;
}

void write_plan_figures(Report& rep) {
  const Plan<float>& plan = rep.runs.front().shrub_plan;
  const auto r = front_view_range(plan);
  const std::string seed = " (seed " + std::to_string(rep.runs.front().seed) + ")";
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

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) {
      o.out = argv[++i];
    } else if (a == "--seed" && has_value) {
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--seeds" && has_value) {
      o.seeds = std::atoi(argv[++i]);
      if (o.seeds < 2) return std::fprintf(stderr, "--seeds needs at least 2 (a spread)\n"), false;
    } else if (a == "--jobs" && has_value) {
      o.jobs = std::atoi(argv[++i]);
      if (o.jobs < 1) return std::fprintf(stderr, "--jobs needs at least 1\n"), false;
    } else if (a == "--quick") {
      o.quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--seed N] [--seeds M >= 2] [--jobs J] [--quick]\n", argv[0]);
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  const Sizes sizes = sizes_for(opt);
  std::filesystem::create_directories(opt.out);
  const int jobs = std::min(sizes.seeds, opt.jobs ? opt.jobs : std::max(1, int(std::thread::hardware_concurrency())));
  const auto t0 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "feeler_demo: %d seeds from %llu on %d thread%s\n", sizes.seeds,
               static_cast<unsigned long long>(opt.seed), jobs, jobs == 1 ? "" : "s");
  std::vector<SeedRun> runs;
  try {
    runs = run_seeds(opt, sizes, jobs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "feeler_demo: %s\n", e.what());
    return 1;
  }

  Json::Object results;
  std::vector<std::string> figures;
  Report rep{opt, sizes, runs, results, figures};
  add_settings(rep);
  report_calibration(rep);
  report_table1(rep);
  report_fig7(rep);
  report_fig9(rep);
  report_table2(rep);
  report_fig10(rep);
  report_table3(rep);
  report_loop(rep);
  report_descriptors(rep);
  write_plan_figures(rep);
  std::ofstream(opt.out + "/results.json") << results.json().text() << "\n";
  std::printf("\nwrote results.json");
  for (const std::string& f : figures) std::printf(", %s", f.c_str());
  std::printf(" to %s (%.1f s)\n", std::filesystem::absolute(opt.out).string().c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
