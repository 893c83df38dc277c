// feeler_demo: the paper's field trial (section III) in simulation. Runs Table I, Fig. 7, Fig. 9,
// Table II, Fig. 10 and Table III, prints each beside the paper's numbers, and writes
// results.json and SVG figures. Usage: feeler_demo [--out DIR] [--seed N] [--quick]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "../common/json.hpp"
#include "svg.hpp"
#include "descriptor_study.hpp"
#include "trial.hpp"

using namespace field_trial;
using feeler_examples::Json;
using namespace feeler;
using feeler::sim::ObjectKind;

namespace {

struct Options {
  std::string out = "results";
  std::uint64_t seed = 1;
  bool quick = false;
};

// Paper values (section III).
constexpr int kPaperTable1[3][9] = {
    {3, 0, 0, 0, 0, 0, 0, 0, 0}, {5, 3, 2, 1, 3, 2, 2, 4, 2}, {11, 2, 14, 11, 4, 14, 10, 2, 2}};
constexpr double kPaperTable2Confidence[9] = {0.42, 0.37, 0.33, 0.65, 0.48, 0.49, 0.60, 0.44, 0.23};
constexpr bool kPaperTable2Correct[9] = {true, false, true, true, true, true, true, false, false};
constexpr double kPaperTable3[4][4] = {
    {0.019, 0.013, 0.014, 0.055}, {0.011, 0.009, 0.021, 0.031}, {0.020, 0.018, 0.008, -1}, {0.014, 0.059, -1, -1}};
constexpr float kAlpha = 0.8f;  // planner default (paper: value not given)
constexpr float kSkip = 0.9f;   // AgentSettings default
constexpr float kNeverSkip = 2.0f;
/// Table III: the camera sits this far behind the bumper while traversing (paper Fig. 2: the Kinect
/// is on top of the 45 cm robot; the exact mount is not in the paper).
constexpr double kCameraSetback_m = 0.4;  // experiments that must probe every time
const char* kLetters = "abcdefghi";

class Progress {
 public:
  explicit Progress(int total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  void begin(const char* what) {
    ++n_;
    std::fprintf(stderr, "[%d/%d] %s ...\n", n_, total_, what);
  }
  void step(const char* what, int i, int n) const {
    if (!tty_) return;
    std::fprintf(stderr, "\r      %s %d/%d", what, i, n);
    if (i == n) std::fprintf(stderr, "\n");
  }
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  int total_, n_ = 0;
  bool tty_ = isatty(fileno(stderr)) != 0;
  std::chrono::steady_clock::time_point t0_;
};

const char* yes_no(bool b) { return b ? "yes" : "no"; }
const char* tn(Label l) { return l == Label::Traversable ? "T" : l == Label::NotTraversable ? "N" : "?"; }

// ---------------------------------------------------------------- Table I
struct Table1Row {
  int bands[3] = {0, 0, 0};  // [0.9,1], [0.7,0.9), [0.5,0.7)
  int probed = 0;            // targets >= 0.7 sent to the antenna (until the first block)
  Label label = Label::Unknown;
  bool correct = false;
};

std::vector<Table1Row> table1(PaperAgent& agent, const std::vector<Encounter>& set1) {
  std::vector<Table1Row> rows;
  for (const Encounter& e : set1) {
    Table1Row r;
    const Plan<float> plan = agent.planner.plan(e.object, agent.settings().T_antenna_camera, 0.0f);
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
      const ProbeResult p = agent.executor.execute(antenna, std::span<const JointTarget>(high), approach);
      r.probed = int(p.trace.size());
      r.label = p.label.value_or(Label::Unknown);
    }
    r.correct = r.label == e.truth();
    rows.push_back(r);
  }
  return rows;
}

// ---------------------------------------------------------------- Fig. 7 / Table II helpers
PaperMemory<> memory_of(const std::vector<Encounter>& es, std::size_t k) {
  PaperMemory<> m({.layout = LineHistogram<>().layout(), .k = k});
  for (std::size_t i = 0; i < es.size(); ++i) m.add(es[i].descriptor, es[i].truth(), double(i), Source::External);
  return m;
}

Json confusion_json(const LeaveOneOut& l) {
  // rows actual T, N; columns predicted T, N (the paper's layout)
  const auto row = [&](Label t) {
    return Json::array(
        {Json::integer(long(l.at(t, Label::Traversable))), Json::integer(long(l.at(t, Label::NotTraversable)))});
  };
  return Json::Object()
      .add("k", Json::integer(long(l.k)))
      .add("accuracy", Json::number(l.accuracy))
      .add("correct", Json::integer(long(l.correct)))
      .add("evaluated", Json::integer(long(l.evaluated)))
      .add("confusion_actual_T_N_predicted_T_N", Json::array({row(Label::Traversable), row(Label::NotTraversable)}))
      .json(4);
}

// ---------------------------------------------------------------- Fig. 9
struct Fig9Point {
  int encounter = 0;
  ObjectKind kind{};
  double confidence = 0;
  Label recalled = Label::Unknown;
  Label label = Label::Unknown;  // the probe's
  std::size_t targets = 0;
};

// ---------------------------------------------------------------- Table III
struct Table3Row {
  std::string name;
  std::vector<double> differences;        // |gist - reference| per evaluation
  std::vector<double> stuck_differences;  // the same while stuck (no progress: not evaluated)
  bool detected = false;
  bool stuck = false;
  double travelled_m = 0;
  Label first_label = Label::Unknown;
  bool relabelled = false;
};

Table3Row traverse(const sim::DepthCamera& camera, const char* name, ObjectKind kind, sim::Backdrop backdrop,
                   std::uint64_t seed, double step_m, int max_evaluations) {
  PaperAgent agent = make_agent(kNeverSkip, kAlpha);
  Table3Row row;
  row.name = name;
  const Encounter e = encounter(agent, camera, kind, seed, backdrop);
  sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
  row.first_label = agent.assess(e.frame, antenna, 0).label;
  // Drive up to the object's near side in short steps (or until stuck): traversal, and the
  // gist's reference, start there, as when the paper's robot "tries to traverse the object".
  sim::SimRobot robot(e.scene.world);
  const double near_z = e.scene.object.bounds().min.z();
  while (!robot.stuck() && robot.pose().z_m < near_z - 1e-6) robot.step(std::min(0.02, near_z - robot.pose().z_m));
  // While traversing, the camera looks from kCameraSetback_m behind the bumper: the Kinect sees
  // nothing nearer than 0.4 m, so a camera at the bumper would be blind to the object it is in.
  const auto view = [&robot] {
    Eigen::Isometry3d T = robot.T_world_camera();
    T.translate(Eigen::Vector3d(0, 0, -kCameraSetback_m));
    return T;
  };
  agent.begin_traversal(camera.render(e.scene.world, view(), seed * 29), 0);
  const double entered_m = robot.travelled_m();
  int attempts_stuck = 0;
  for (int i = 1; i <= max_evaluations && !row.detected; ++i) {
    const sim::StepResult moved = robot.step(step_m);
    const Cloud<float> frame = camera.render(e.scene.world, view(), seed * 31 + std::uint64_t(i));
    if (moved.advanced_m > 1e-3) {
      // An evaluation per progression step (paper II.G: "periodically" while traversing).
      const TraverseStep s = agent.traverse_step(frame, i);
      row.differences.push_back(s.difference);
      row.detected = s.reassess;
      continue;
    }
    // No progress: the robot is stuck. Nothing moved, so nothing is evaluated (the gate stays
    // as it was); the difference is still recorded for the table. The paper's B: three tries.
    row.stuck = true;
    row.stuck_differences.push_back(std::abs(agent.gist_meter.measure(frame).value - agent.gate.reference()));
    if (++attempts_stuck == 3) break;
  }
  if (row.stuck) row.relabelled = agent.stuck(double(max_evaluations)).changed();
  row.travelled_m = robot.travelled_m() - entered_m;
  return row;
}


// ---------------------------------------------------------------- descriptors for real views
// A descriptor's view of an encounter: the agent's object voxels in the levelled ground frame.
template <class D>
std::vector<float> describe_object(const D& descriptor, const Encounter& e) {
  Cloud<float> ground = e.object;
  for (auto& p : ground) p.y() -= 0.3f;  // the camera is 0.3 m above the simulated ground
  return describe(descriptor, ground);
}

struct PaperSetRow {
  double ds1_k1 = 0, ds1_k3 = 0, ds1x5 = 0, ds2 = 0;
  int table2_right = 0;
};

/// Data sets 1 and 2 for one descriptor and its memory: leave-one-out on data set 1 (one view per object, the
/// paper's protocol), on five instances per kind (each met once, so leaving the object out is leaving the view
/// out), on data set 2 (two objects: leaving one out leaves a memory of one label, so views are left out), and
/// Table II (data set 2 -> 1).
template <class MemoryT, class D>
PaperSetRow paper_sets(const D& descriptor, const std::vector<Encounter>& set1, const std::vector<Encounter>& set1x5,
                       const std::vector<Encounter>& set2) {
  const auto memory_of = [&](const std::vector<Encounter>& es, std::size_t k) {
    MemoryT m({.layout = descriptor.layout(), .k = k});
    for (const Encounter& e : es) m.add(describe_object(descriptor, e), e.truth(), 0, Source::External);
    return m;
  };
  PaperSetRow r;
  const MemoryT m1 = memory_of(set1, 5), m5 = memory_of(set1x5, 5), m2 = memory_of(set2, 5);
  r.ds1_k1 = leave_one_out(m1, 1).accuracy;
  r.ds1_k3 = leave_one_out(m1, 3).accuracy;
  r.ds1x5 = leave_one_out(m5, 5).accuracy;  // every encounter is an instance of its own: one view per group
  r.ds2 = leave_one_out(m2, 5).accuracy;
  for (const Encounter& e : set1) r.table2_right += m2.recall(describe_object(descriptor, e)).label == e.truth();
  return r;
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      o.out = argv[++i];
    } else if (a == "--seed" && i + 1 < argc) {
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--quick") {
      o.quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--seed N] [--quick]\n", argv[0]);
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  std::filesystem::create_directories(opt.out);
  const sim::DepthCamera camera;
  const std::uint64_t S = opt.seed * 1000003;
  const int novel_encounters = opt.quick ? 6 : 20;
  Progress progress(7);
  Json::Object results;
  results.add("seed", Json::integer(long(opt.seed)));
  results.add("settings", Json::Object()
                              .add("quick", Json::boolean(opt.quick))
                              .add("camera", Json::string("640x480, fx = fy = 525"))
                              .add("skip_confidence", Json::number(kSkip))
                              .add("alpha", Json::number(kAlpha))
                              .add("voxel_leaf_m", Json::number(0.01))
                              .add("descriptor", Json::string("line histogram 16 x 14, 56 floats"))
                              .add("metric", Json::string("weighted L1, equal weights"))
                              .add("rho", Json::number(GistGate::Settings{}.rho))
                              .add("novel_encounters_each", Json::integer(novel_encounters))
                              .json(2));

  PaperAgent agent = make_agent(kNeverSkip, kAlpha);
  std::vector<Encounter> set1;
  for (ObjectKind k : sim::kDataSet1) set1.push_back(encounter(agent, camera, k, S + 1 + std::uint64_t(k)));

  // ---------------- Table I
  progress.begin("Table I: probe points per score band, data set 1");
  const auto t1 = table1(agent, set1);
  std::printf("\nTable I. Probe points per score band (paper / ours); probing > 0.7 classifies correctly?\n");
  std::printf("%-12s", "score");
  for (int i = 0; i < 9; ++i) std::printf("   (%c)  ", kLetters[i]);
  std::printf("\n");
  const char* bands[3] = {"[0.9,1.0]", "[0.7,0.9]", "[0.5,0.7]"};
  for (int b = 0; b < 3; ++b) {
    std::printf("%-12s", bands[b]);
    for (int i = 0; i < 9; ++i) std::printf(" %3d/%-3d ", kPaperTable1[b][i], t1[std::size_t(i)].bands[b]);
    std::printf("\n");
  }
  std::printf("%-12s", "correct");
  for (int i = 0; i < 9; ++i) std::printf(" yes/%-3s ", yes_no(t1[std::size_t(i)].correct));
  std::printf("\n");
  {
    std::vector<Json> rows;
    for (std::size_t i = 0; i < 9; ++i) {
      const auto& r = t1[i];
      rows.push_back(
          Json::Object()
              .add("object", Json::string(std::string("(") + kLetters[i] + ") " + to_string(set1[i].kind)))
              .add("traversable", Json::boolean(set1[i].traversable()))
              .add("band_0.9_1.0", Json::integer(r.bands[0]))
              .add("band_0.7_0.9", Json::integer(r.bands[1]))
              .add("band_0.5_0.7", Json::integer(r.bands[2]))
              .add("paper_bands", Json::array({Json::integer(kPaperTable1[0][i]), Json::integer(kPaperTable1[1][i]),
                                               Json::integer(kPaperTable1[2][i])}))
              .add("moves_above_0.7", Json::integer(r.probed))
              .add("label_above_0.7", Json::string(to_string(r.label)))
              .add("correct", Json::boolean(r.correct))
              .json(4));
    }
    results.add("table1", Json::array(rows));
  }

  // ---------------- Fig. 7
  progress.begin("Fig. 7: leave-one-out on data set 1, k = 1 and k = 3");
  const PaperMemory<> m1 = memory_of(set1, 5);
  const LeaveOneOut loo1 = leave_one_out(m1, 1), loo3 = leave_one_out(m1, 3);
  // Also with five approaches per object (45 samples): the paper's 9 samples make 1 sample = 11%.
  std::vector<Encounter> set1x5;
  for (int a = 0; a < (opt.quick ? 2 : 5); ++a)
    for (ObjectKind k : sim::kDataSet1)
      set1x5.push_back(encounter(agent, camera, k, S + 5000 + 100 * std::uint64_t(a) + std::uint64_t(k)));
  const PaperMemory<> m5 = memory_of(set1x5, 5);
  const LeaveOneOut loo1x = leave_one_out(m5, 1), loo3x = leave_one_out(m5, 3);
  std::printf("\nFig. 7. Leave-one-out on data set 1 (paper / ours)\n");
  std::printf("  k = 1: accuracy 67%% / %.0f%%   confusion actual T: %d %d / %zu %zu   actual N: %d %d / %zu %zu\n",
              100 * loo1.accuracy, 2, 2, loo1.at(Label::Traversable, Label::Traversable),
              loo1.at(Label::Traversable, Label::NotTraversable), 1, 4,
              loo1.at(Label::NotTraversable, Label::Traversable),
              loo1.at(Label::NotTraversable, Label::NotTraversable));
  std::printf("  k = 3: accuracy 78%% / %.0f%%   confusion actual T: %d %d / %zu %zu   actual N: %d %d / %zu %zu\n",
              100 * loo3.accuracy, 3, 1, loo3.at(Label::Traversable, Label::Traversable),
              loo3.at(Label::Traversable, Label::NotTraversable), 1, 4,
              loo3.at(Label::NotTraversable, Label::Traversable),
              loo3.at(Label::NotTraversable, Label::NotTraversable));
  std::printf("  with %zu samples (several approaches per object): k = 1 %.0f%%, k = 3 %.0f%%\n", set1x5.size(),
              100 * loo1x.accuracy, 100 * loo3x.accuracy);
  results.add("fig7_loo", Json::Object()
                              .add("paper_accuracy_k1", Json::number(0.67, 2))
                              .add("paper_accuracy_k3", Json::number(0.78, 2))
                              .add("k1", confusion_json(loo1))
                              .add("k3", confusion_json(loo3))
                              .add("samples_more_approaches", Json::integer(long(set1x5.size())))
                              .add("k1_more_approaches", confusion_json(loo1x))
                              .add("k3_more_approaches", confusion_json(loo3x))
                              .json(2));

  // ---------------- Fig. 9
  progress.begin("Fig. 9: learning the two novel objects (memory starts with data set 1)");
  PaperAgent learner = make_agent(kNeverSkip, kAlpha);
  for (std::size_t i = 0; i < set1.size(); ++i)
    learner.memory.add(set1[i].descriptor, set1[i].truth(), 0, Source::External);
  std::vector<Fig9Point> fig9;
  std::vector<Encounter> set2;
  const int total9 = 2 * novel_encounters;
  for (int i = 0; i < total9; ++i) {
    const ObjectKind kind = i < novel_encounters ? ObjectKind::NovelTraversable : ObjectKind::NovelNonTraversable;
    Encounter e = encounter(learner, camera, kind, S + 20000 + std::uint64_t(i));
    sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
    const auto d = learner.assess(e.frame, antenna, double(i + 1));
    fig9.push_back({i + 1, kind, d.recall.confidence, d.recall.label, d.label, d.plan ? d.plan->targets.size() : 0});
    set2.push_back(std::move(e));
    progress.step("encounter", i + 1, total9);
  }
  std::vector<double> xa, ya, xb, yb;
  for (const auto& p : fig9) {
    const bool first = p.encounter <= novel_encounters;
    (first ? xa : xb).push_back(p.encounter);
    (first ? ya : yb).push_back(p.confidence);
  }
  const LineFit fa = fit_line(xa, ya), fb = fit_line(xb, yb);
  std::printf(
      "\nFig. 9. Recall confidence per encounter (paper: rising trend for each object, low at the first "
      "meeting of the second)\n  ");
  for (const auto& p : fig9) std::printf("%.2f%s%s", p.confidence, tn(p.recalled), p.encounter % 10 ? " " : "\n  ");
  std::printf("\n  linear fit object 1: %.3f + %.4f x   object 2: %.3f + %.4f x   first meeting of object 2: %.2f\n",
              fa.intercept, fa.slope, fb.intercept, fb.slope, fig9[std::size_t(novel_encounters)].confidence);
  // The robot's own agent on the same encounters: the recommended descriptor, the calibrated memory and the
  // thresholds derived for it (skip at 0.8, novel beyond 3 spreads), starting from data set 1 too.
  std::vector<Fig9Point> robot9;
  int robot_probed = 0, robot_memory = 0, robot_memory_right = 0;
  {
    Agent<> robot = make_robot_agent();
    for (const Encounter& e : set1) robot.memory.add(robot.describe(e.object), e.truth(), 0, Source::External);
    for (int i = 0; i < total9; ++i) {
      const Encounter& e = set2[std::size_t(i)];
      sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
      const auto d = robot.assess(e.frame, antenna, double(i + 1));
      robot9.push_back({i + 1, e.kind, d.recall.confidence, d.recall.label, d.label, d.plan ? d.plan->targets.size() : 0});
      robot_probed += d.action == Action::Probed;
      if (d.action == Action::FromMemory) ++robot_memory, robot_memory_right += d.label == e.truth();
    }
  }
  std::printf("  the robot's agent (recommended descriptor, calibrated memory, skip at 0.8):\n  ");
  for (const auto& p : robot9) std::printf("%.2f%s%s", p.confidence, tn(p.recalled), p.encounter % 10 ? " " : "\n  ");
  std::printf("\n  probed %d of %d encounters, acted on memory %d times (%d right), first meeting of object 2: %.2f\n",
              robot_probed, total9, robot_memory, robot_memory_right, robot9[std::size_t(novel_encounters)].confidence);
  results.add(
      "fig9",
      Json::Object()
          .add("confidence", Json::array_of(fig9, [](const Fig9Point& p) { return Json::number(p.confidence); }))
          .add("recalled", Json::array_of(fig9, [](const Fig9Point& p) { return Json::string(tn(p.recalled)); }))
          .add("probe_label", Json::array_of(fig9, [](const Fig9Point& p) { return Json::string(tn(p.label)); }))
          .add("targets", Json::array_of(fig9, [](const Fig9Point& p) { return Json::integer(long(p.targets)); }))
          .add("fit_object1", Json::array({Json::number(fa.intercept), Json::number(fa.slope)}))
          .add("fit_object2", Json::array({Json::number(fb.intercept), Json::number(fb.slope)}))
          .add("paper", Json::string("rising confidence for both objects; low at the second object's first meeting"))
          .add("robot_confidence", Json::array_of(robot9, [](const Fig9Point& p) { return Json::number(p.confidence); }))
          .add("robot_recalled", Json::array_of(robot9, [](const Fig9Point& p) { return Json::string(tn(p.recalled)); }))
          .add("robot_probed", Json::integer(robot_probed))
          .add("robot_from_memory", Json::integer(robot_memory))
          .add("robot_from_memory_right", Json::integer(robot_memory_right))
          .json(2));

  // ---------------- Table II
  progress.begin("Table II: data set 1 from a memory of data set 2 only, k = 5");
  const PaperMemory<> m2 = memory_of(set2, 5);
  std::printf("\nTable II. Data set 1 classified from data set 2 only, k = 5 (paper / ours)\n");
  std::printf("  object              traversable  confidence   classification\n");
  std::vector<Json> t2rows;
  int t2_correct = 0;
  for (std::size_t i = 0; i < 9; ++i) {
    const Recall r = m2.recall(set1[i].descriptor, 5);
    const bool ok = r.label == set1[i].truth();
    t2_correct += ok;
    std::printf("  (%c) %-16s %-11s  %.2f / %.2f  %s / %s\n", kLetters[i], to_string(set1[i].kind),
                yes_no(set1[i].traversable()), kPaperTable2Confidence[i], r.confidence,
                kPaperTable2Correct[i] ? "right" : "wrong", ok ? "right" : "wrong");
    t2rows.push_back(Json::Object()
                         .add("object", Json::string(std::string("(") + kLetters[i] + ") " + to_string(set1[i].kind)))
                         .add("traversable", Json::boolean(set1[i].traversable()))
                         .add("confidence", Json::number(r.confidence))
                         .add("classification", Json::string(to_string(r.label)))
                         .add("correct", Json::boolean(ok))
                         .add("paper_confidence", Json::number(kPaperTable2Confidence[i], 2))
                         .add("paper_correct", Json::boolean(kPaperTable2Correct[i]))
                         .json(4));
  }
  std::printf("  right: 6/9 / %d/9\n", t2_correct);
  results.add("table2", Json::Object()
                            .add("correct", Json::integer(t2_correct))
                            .add("paper_correct", Json::integer(6))
                            .add("rows", Json::array(t2rows))
                            .json(2));

  // ---------------- Fig. 10
  progress.begin("Fig. 10: haptic interactions vs samples of novel object 1 in memory, several alpha");
  const std::vector<float> alphas = {0.6f, 0.7f, 0.8f, 0.9f, 1.0f};
  std::vector<int> sizes;
  for (int n = 0; n <= novel_encounters; n += (opt.quick ? 2 : 2)) sizes.push_back(n);
  std::vector<Encounter> queries;
  for (int q = 0; q < (opt.quick ? 2 : 5); ++q)
    queries.push_back(encounter(agent, camera, ObjectKind::NovelTraversable, S + 30000 + std::uint64_t(q)));
  std::vector<std::vector<double>> fig10(alphas.size());
  std::vector<double> fig10_conf;
  for (int n : sizes) {
    PaperMemory<> m = memory_of(set1, 5);
    for (int i = 0; i < n; ++i) m.add(set2[std::size_t(i)].descriptor, set2[std::size_t(i)].truth(), 1, Source::Probe);
    double conf = 0;
    std::vector<double> sum(alphas.size(), 0.0);
    for (const Encounter& q : queries) {
      const Recall r = m.recall(q.descriptor);
      const float c = r.label == Label::Traversable ? r.confidence : 0.0f;  // a wrong recall earns no trust
      conf += c;
      for (std::size_t a = 0; a < alphas.size(); ++a) {
        const HapticPlanner<float> planner = sim::haptic_planner(alphas[a]);
        sum[a] += double(planner.plan(q.object, sim::T_antenna_camera(), c).targets.size());
      }
    }
    fig10_conf.push_back(conf / double(queries.size()));
    for (std::size_t a = 0; a < alphas.size(); ++a) fig10[a].push_back(sum[a] / double(queries.size()));
  }
  std::printf(
      "\nFig. 10. Haptic interactions (planned targets, mean of %zu new approaches) vs samples of object 1 "
      "in memory (paper: fewer with more samples and with higher alpha)\n  samples  conf ",
      queries.size());
  for (float a : alphas) std::printf(" a=%.1f ", a);
  std::printf("\n");
  for (std::size_t j = 0; j < sizes.size(); ++j) {
    std::printf("  %5d   %.2f ", sizes[j], fig10_conf[j]);
    for (std::size_t a = 0; a < alphas.size(); ++a) std::printf(" %5.1f ", fig10[a][j]);
    std::printf("\n");
  }
  {
    Json::Object o;
    o.add("samples", Json::array_of(sizes, [](int n) { return Json::integer(n); }));
    o.add("confidence", Json::array_of(fig10_conf, [](double c) { return Json::number(c); }));
    std::vector<Json> series;
    for (std::size_t a = 0; a < alphas.size(); ++a)
      series.push_back(Json::Object()
                           .add("alpha", Json::number(alphas[a], 2))
                           .add("interactions", Json::array_of(fig10[a], [](double v) { return Json::number(v, 2); }))
                           .json(4));
    o.add("series", Json::array(series));
    results.add("fig10", o.json(2));
  }

  // ---------------- Table III
  progress.begin("Table III: gist while traversing A-1, A-2, B, C (rho = 0.03)");
  const double step_m = 0.1;
  const int max_eval = 12;
  const int trials = opt.quick ? 2 : 5;  // the first is the table's row; all count for the rate
  struct Case {
    const char* name;
    ObjectKind kind;
    sim::Backdrop backdrop;
    std::uint64_t seed;
  };
  const Case cases[4] = {{"A-1", ObjectKind::ShrubPatch, sim::Backdrop::Open, S + 40001},
                         {"A-2", ObjectKind::ShrubPatch, sim::Backdrop::Wall, S + 40001},
                         {"B", ObjectKind::FlimsyCanes, sim::Backdrop::Open, S + 40002},
                         {"C", ObjectKind::Twigs, sim::Backdrop::Open, S + 40003}};
  const bool paper_detected[4] = {true, true, false, true};
  std::printf(
      "\nTable III. |gist - reference| per evaluation, rho = 0.03 (paper | ours, first trial; "
      "detected in how many of %d trials)\n",
      trials);
  std::vector<Json> t3rows;
  for (std::size_t i = 0; i < 4; ++i) {
    std::vector<Table3Row> runs;
    for (int t = 0; t < trials; ++t)
      runs.push_back(traverse(camera, cases[i].name, cases[i].kind, cases[i].backdrop,
                              cases[i].seed + 100 * std::uint64_t(t), step_m, max_eval));
    const auto& r = runs.front();
    int detected = 0, stuck = 0;
    for (const auto& x : runs) detected += x.detected, stuck += x.stuck;
    std::printf("  %-4s paper:", r.name.c_str());
    for (double v : kPaperTable3[i]) v >= 0 ? std::printf(" %.3f", v) : std::printf("   -  ");
    std::printf(" %-3s | ours:", yes_no(paper_detected[i]));
    for (double v : r.differences) std::printf(" %.3f", v);
    for (double v : r.stuck_differences) std::printf(" (%.3f)", v);
    std::printf(" -> %s; %d/%d trials detected, %d/%d stuck%s\n", r.detected ? "yes" : "no", detected, trials, stuck,
                trials, stuck ? " (relabelled not traversable)" : "");
    t3rows.push_back(
        Json::Object()
            .add("object", Json::string(r.name))
            .add("differences", Json::array_of(r.differences, [](double v) { return Json::number(v); }))
            .add("stuck_differences", Json::array_of(r.stuck_differences, [](double v) { return Json::number(v); }))
            .add("detected", Json::boolean(r.detected))
            .add("stuck", Json::boolean(r.stuck))
            .add("relabelled", Json::boolean(r.relabelled))
            .add("first_probe", Json::string(to_string(r.first_label)))
            .add("travelled_m", Json::number(r.travelled_m, 3))
            .add("trials", Json::integer(trials))
            .add("trials_detected", Json::integer(detected))
            .add("trials_stuck", Json::integer(stuck))
            .add("paper_differences", Json::array_of(std::vector<double>(kPaperTable3[i], kPaperTable3[i] + 4),
                                                     [](double v) { return Json::number(v, 3); }))
            .add("paper_detected", Json::boolean(paper_detected[i]))
            .json(4));
  }
  results.add("table3", Json::Object()
                            .add("rho", Json::number(0.03, 3))
                            .add("step_m", Json::number(step_m, 2))
                            .add("rows", Json::array(t3rows))
                            .json(2));

  // ---------------- Descriptors for real views
  progress.begin("Descriptors for real views: other sensors, degraded views, calibration");
  {
    const int replicates = opt.quick ? 1 : 3, instances = opt.quick ? 2 : 4;
    DescriptorStudy lh{"line_histogram", "paper", {}, {}}, lg{"local_geometry", "default", {}, {}},
        both{"line_histogram+local_geometry", "default", {}, {}};
    const Concatenation<LineHistogram<>, LocalGeometry> lh_lg{LineHistogram<>(), LocalGeometry()};
    for (int r = 0; r < replicates; ++r) {
      // Far from the seeds the recommended defaults were chosen on (instances 1-12, 501-512, 1001-1012).
      const StudyData data = make_study_data(1000000 + 10000 * opt.seed + 1000 * std::uint64_t(r), instances);
      study_descriptor<PaperMemory<>>(lh, LineHistogram<>(), data);
      study_descriptor<Memory<>>(lg, LocalGeometry(), data);
      study_descriptor<Memory<>>(both, lh_lg, data);
      progress.step("replicate", r + 1, replicates);
    }
    const PaperSetRow rows[3] = {paper_sets<PaperMemory<>>(LineHistogram<>(), set1, set1x5, set2),
                                 paper_sets<Memory<>>(LocalGeometry(), set1, set1x5, set2),
                                 paper_sets<Memory<>>(lh_lg, set1, set1x5, set2)};
    const DescriptorStudy* studies[3] = {&lh, &lg, &both};
    std::printf(
        "\nDescriptors for real views. Data sets 1 and 2 (accuracy; paper: k = 1 67%%, k = 3 78%%, Table II 6/9)\n"
        "  %-31s %-8s %6s %6s %10s %6s %8s\n",
        "descriptor", "memory", "DS1 k1", "DS1 k3", "DS1 x5 k5", "DS2 k5", "Table II");
    for (int d = 0; d < 3; ++d)
      std::printf("  %-31s %-8s %5.0f%% %5.0f%% %9.0f%% %5.0f%% %6d/9\n", studies[d]->name.c_str(), studies[d]->memory.c_str(),
                  100 * rows[d].ds1_k1, 100 * rows[d].ds1_k3, 100 * rows[d].ds1x5, 100 * rows[d].ds2, rows[d].table2_right);
    std::printf("  Balanced accuracy, k = 5, mean +- half-range over %d replicate%s of %d instances per kind (15 kinds, 2 views each):\n",
                replicates, replicates == 1 ? "" : "s", instances);
    std::printf("  %-27s", "");
    for (int d = 0; d < 3; ++d) std::printf(" %20s", studies[d]->name.substr(0, 20).c_str());
    std::printf("\n");
    for (const StudyExperiment& e : study_experiments()) {
      std::printf("  %-27s", e.title);
      for (int d = 0; d < 3; ++d) std::printf("        %5.2f +- %.2f", mean(studies[d]->balanced.at(e.key)), spread(studies[d]->balanced.at(e.key)));
      std::printf("\n");
    }
    std::printf("  Calibration: confidence band, predictions, share right (pooled over the first four rows)\n");
    Json::Object descriptors;
    for (int d = 0; d < 3; ++d) {
      const Reliability rel = reliability(studies[d]->calibration);
      std::printf("  %-31s ECE %.3f |", studies[d]->name.c_str(), rel.ece);
      std::vector<Json> bands;
      for (std::size_t b = 0; b < 10; ++b) {
        if (rel.n[b]) std::printf(" %.1f: %zu %.2f |", 0.1 * double(b), rel.n[b], rel.right[b]);
        bands.push_back(Json::Object()
                            .add("from", Json::number(0.1 * double(b), 1))
                            .add("predictions", Json::integer(long(rel.n[b])))
                            .add("share_right", Json::number(rel.right[b]))
                            .add("mean_confidence", Json::number(rel.confidence[b]))
                            .json(8));
      }
      std::printf("\n");
      Json::Object experiments;
      for (const StudyExperiment& e : study_experiments())
        experiments.add(e.key, Json::Object()
                                   .add("balanced_accuracy_mean", Json::number(mean(studies[d]->balanced.at(e.key))))
                                   .add("per_replicate", Json::array_of(studies[d]->balanced.at(e.key),
                                                                        [](double v) { return Json::number(v); }))
                                   .json(8));
      descriptors.add(studies[d]->name, Json::Object()
                                            .add("memory", Json::string(studies[d]->memory))
                                            .add("data_set_1_k1", Json::number(rows[d].ds1_k1))
                                            .add("data_set_1_k3", Json::number(rows[d].ds1_k3))
                                            .add("data_set_1_five_approaches_object_out", Json::number(rows[d].ds1x5))
                                            .add("data_set_2", Json::number(rows[d].ds2))
                                            .add("table2_right", Json::integer(rows[d].table2_right))
                                            .add("experiments", experiments.json(6))
                                            .add("ece", Json::number(rel.ece))
                                            .add("reliability", Json::array(bands))
                                            .json(4));
    }
    std::printf("  recommended: %s; target (issue): >= 0.85 where line_histogram falls short\n", kRecommendedDescriptorName);
    results.add("descriptors", Json::Object()
                                   .add("recommended", Json::string(kRecommendedDescriptorName))
                                   .add("replicates", Json::integer(replicates))
                                   .add("instances_per_kind", Json::integer(instances))
                                   .add("results", descriptors.json(4))
                                   .json(2));
  }

  // ---------------- files
  {
    std::ofstream f(opt.out + "/results.json");
    f << results.json().text() << "\n";
  }
  // Fig. 4: the points of one vegetated object coloured by score, targets ringed.
  {
    const Encounter& e = set1[3];  // shrub
    const Plan<float> plan = agent.planner.plan(e.object, agent.settings().T_antenna_camera, 0.0f);
    SvgPlot p("Fig. 4: probe scores on a shrub (front view, antenna frame)", "x (m)", "height above joint (m)");
    float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
    auto grow = [&](const Point3<float>& q) {
      x0 = std::min(x0, q.x()), x1 = std::max(x1, q.x()), y0 = std::min(y0, -q.y()), y1 = std::max(y1, -q.y());
    };
    for (const auto& c : plan.cut) grow(c.point_A);
    for (const auto& t : plan.targets) grow(t.surface_point_A);
    p.range(x0, x1, y0, y1);
    for (const auto& c : plan.cut) p.point(c.point_A.x(), -c.point_A.y(), score_colour(c.score), 1.5);
    for (const auto& t : plan.targets) p.point(t.surface_point_A.x(), -t.surface_point_A.y(), score_colour(t.score), 4);
    p.legend("red: high score, blue: low", "black");
    p.write(opt.out + "/fig4_scores.svg");
    // Fig. 5: the plan path (targets in execution order, shifted toward the centroid).
    SvgPlot q("Fig. 5: haptic plan path on a shrub (front view)", "x (m)", "height above joint (m)");
    q.range(x0, x1, y0, y1);
    std::vector<std::pair<double, double>> path;
    for (const auto& t : plan.targets) path.emplace_back(t.position_A.x(), -t.position_A.y());
    for (const auto& c : plan.cut) q.point(c.point_A.x(), -c.point_A.y(), "#cccccc", 1.2);
    q.line(path, "#d62728");
    for (std::size_t i = 0; i < path.size(); ++i) {
      q.point(path[i].first, path[i].second, "#d62728", 3);
      q.text(path[i].first, path[i].second, std::to_string(i + 1));
    }
    q.legend("grey: object voxels; red: targets in order", "black");
    q.write(opt.out + "/fig5_plan.svg");
  }
  {
    SvgPlot p("Fig. 9: confidence while learning two novel objects", "encounter", "confidence");
    p.range(0, total9 + 1, 0, 1);
    for (const auto& pt : fig9)
      p.point(pt.encounter, pt.confidence, pt.kind == ObjectKind::NovelTraversable ? "#1f77b4" : "#ff7f0e");
    p.line({{1, fa.intercept + fa.slope}, {novel_encounters, fa.intercept + fa.slope * novel_encounters}}, "#1f77b4",
           true);
    p.line({{novel_encounters + 1, fb.intercept + fb.slope * (novel_encounters + 1)},
            {total9, fb.intercept + fb.slope * total9}},
           "#ff7f0e", true);
    p.legend("object 1 (traversable)", "#1f77b4");
    p.legend("object 2 (not traversable)", "#ff7f0e");
    p.write(opt.out + "/fig9_confidence.svg");
  }
  {
    SvgPlot p("Fig. 10: haptic interactions vs samples in memory", "samples of object 1 in memory", "interactions");
    double top = 1;
    for (const auto& s : fig10)
      for (double v : s) top = std::max(top, v);
    p.range(0, sizes.back(), 0, top * 1.1);
    const char* colours[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
    for (std::size_t a = 0; a < alphas.size(); ++a) {
      std::vector<std::pair<double, double>> xy;
      for (std::size_t j = 0; j < sizes.size(); ++j) xy.emplace_back(sizes[j], fig10[a][j]);
      p.line(xy, colours[a]);
      char label[32];
      std::snprintf(label, sizeof label, "alpha = %.1f", alphas[a]);
      p.legend(label, colours[a]);
    }
    p.write(opt.out + "/fig10_alpha.svg");
  }
  std::printf(
      "\nwrote results.json, fig4_scores.svg, fig5_plan.svg, fig9_confidence.svg, fig10_alpha.svg to %s "
      "(%.1f s)\n",
      std::filesystem::absolute(opt.out).string().c_str(), progress.elapsed_s());
  return 0;
}
