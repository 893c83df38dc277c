// feeler_demo: the paper's field trial (section III) in simulation. Runs Table I, Fig. 7, Fig. 9,
// Table II, Fig. 10 and Table III, prints each beside the paper's numbers, and writes
// results.json and SVG figures. Usage: feeler_demo [--out DIR] [--seed N] [--quick]
#include <array>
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
  std::uint64_t seed = 1;
  bool quick = false;
};

// Paper values (section III).
constexpr int kPaperTable1[3][9] = {
    {3, 0, 0, 0, 0, 0, 0, 0, 0}, {5, 3, 2, 1, 3, 2, 2, 4, 2}, {11, 2, 14, 11, 4, 14, 10, 2, 2}};
/// Fig. 7: accuracy and confusion (rows actual T, N; columns predicted T, N) for one k.
struct PaperLoo {
  int accuracy_percent;
  int confusion[2][2];
};
constexpr PaperLoo kPaperFig7K1{67, {{2, 2}, {1, 4}}};
constexpr PaperLoo kPaperFig7K3{78, {{3, 1}, {1, 4}}};
constexpr double kPaperTable2Confidence[9] = {0.42, 0.37, 0.33, 0.65, 0.48, 0.49, 0.60, 0.44, 0.23};
constexpr bool kPaperTable2Correct[9] = {true, false, true, true, true, true, true, false, false};
constexpr double kPaperTable3[4][4] = {
    {0.019, 0.013, 0.014, 0.055}, {0.011, 0.009, 0.021, 0.031}, {0.020, 0.018, 0.008, -1}, {0.014, 0.059, -1, -1}};
constexpr float kAlpha = 0.8f;      // the paper agent's cutoff (the planner's default, 1, suits the calibrated memory)
constexpr float kSkip = 0.9f;       // the paper agent's skip level for 1 - d, reported in results.json
constexpr float kNeverSkip = 2.0f;  // experiments that must probe every time
/// Table III: the camera sits this far behind the bumper while traversing (paper Fig. 2: the Kinect
/// is on top of the 45 cm robot; the exact mount is not in the paper).
constexpr double kCameraSetback_m = 0.4;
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

// ---------------------------------------------------------------- what the experiments share
/// Data sets more than one experiment uses; each is filled by the experiment that first meets it.
struct DataSets {
  std::vector<Encounter> set1;    ///< data set 1, one approach per object
  std::vector<Encounter> set1x5;  ///< data set 1, several approaches per object (Fig. 7)
  std::vector<Encounter> set2;    ///< the two novel objects as Fig. 9 met them
};

/// What an experiment reads (options, camera, seeds, the agent that perceives) and writes (the data sets
/// it fills, its entry of results.json, progress).
struct Context {
  const Options& opt;
  const sim::DepthCamera& camera;
  std::uint64_t seed_base;  ///< the run's seed, spread out: each experiment adds its own offset
  int novel_encounters;     ///< Fig. 9: encounters with each novel object
  PaperAgent& agent;        ///< never skips; perceives the shared encounters, plans Table I and Fig. 4
  DataSets& data;
  Json::Object& results;
  Progress& progress;
};

void add_settings(Context& c) {
  c.results.add("seed", Json::integer(long(c.opt.seed)));
  c.results.add("settings", Json::Object()
                                .add("quick", Json::boolean(c.opt.quick))
                                .add("camera", Json::string("640x480, fx = fy = 525"))
                                .add("skip_confidence", Json::number(kSkip))
                                .add("alpha", Json::number(kAlpha))
                                .add("voxel_leaf_m", Json::number(0.01))
                                .add("descriptor", Json::string("line histogram 16 x 14, 56 floats"))
                                .add("metric", Json::string("weighted L1, equal weights"))
                                .add("rho", Json::number(GistGate::Settings{}.rho))
                                .add("novel_encounters_each", Json::integer(c.novel_encounters))
                                .json(2));
}

/// Data set 1: one approach to each of its nine objects.
std::vector<Encounter> data_set_1(Context& c) {
  std::vector<Encounter> set1;
  for (ObjectKind k : sim::kDataSet1)
    set1.push_back(encounter(c.agent, c.camera, k, c.seed_base + 1 + std::uint64_t(k)));
  return set1;
}

// ---------------------------------------------------------------- Table I
struct Table1Row {
  int bands[3] = {0, 0, 0};  // [0.9,1], [0.7,0.9), [0.5,0.7)
  int probed = 0;            // targets >= 0.7 sent to the antenna (until the first block)
  Label label = Label::Unknown;
  bool correct = false;
};

std::vector<Table1Row> table1_rows(PaperAgent& agent, const std::vector<Encounter>& set1) {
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

void print_table1(const std::vector<Table1Row>& t1) {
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
}

Json table1_json(const std::vector<Table1Row>& t1, const std::vector<Encounter>& set1) {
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
  return Json::array(rows);
}

void run_table1(Context& c) {
  c.progress.begin("Table I: probe points per score band, data set 1");
  const std::vector<Table1Row> rows = table1_rows(c.agent, c.data.set1);
  print_table1(rows);
  c.results.add("table1", table1_json(rows, c.data.set1));
}

// ---------------------------------------------------------------- Fig. 7 (memory_of: Table II and Fig. 10 too)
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

/// One leave-one-out row: ours beside the paper's accuracy and confusion counts.
void print_loo(const LeaveOneOut& l, const PaperLoo& paper) {
  std::printf("  k = %zu: accuracy %d%% / %.0f%%   confusion actual T: %d %d / %zu %zu   actual N: %d %d / %zu %zu\n",
              l.k, paper.accuracy_percent, 100 * l.accuracy, paper.confusion[0][0], paper.confusion[0][1],
              l.at(Label::Traversable, Label::Traversable), l.at(Label::Traversable, Label::NotTraversable),
              paper.confusion[1][0], paper.confusion[1][1], l.at(Label::NotTraversable, Label::Traversable),
              l.at(Label::NotTraversable, Label::NotTraversable));
}

/// Data set 1 again, several approaches per object: the paper's 9 samples make 1 sample = 11%.
std::vector<Encounter> data_set_1_approaches(Context& c) {
  std::vector<Encounter> out;
  for (int a = 0; a < (c.opt.quick ? 2 : 5); ++a)
    for (ObjectKind k : sim::kDataSet1)
      out.push_back(encounter(c.agent, c.camera, k, c.seed_base + 5000 + 100 * std::uint64_t(a) + std::uint64_t(k)));
  return out;
}

void run_fig7(Context& c) {
  c.progress.begin("Fig. 7: leave-one-out on data set 1, k = 1 and k = 3");
  const PaperMemory<> m1 = memory_of(c.data.set1, 5);
  const LeaveOneOut loo1 = leave_one_out(m1, 1), loo3 = leave_one_out(m1, 3);
  c.data.set1x5 = data_set_1_approaches(c);
  const PaperMemory<> m5 = memory_of(c.data.set1x5, 5);
  const LeaveOneOut loo1x = leave_one_out(m5, 1), loo3x = leave_one_out(m5, 3);
  std::printf("\nFig. 7. Leave-one-out on data set 1 (paper / ours)\n");
  print_loo(loo1, kPaperFig7K1);
  print_loo(loo3, kPaperFig7K3);
  std::printf("  with %zu samples (several approaches per object): k = 1 %.0f%%, k = 3 %.0f%%\n", c.data.set1x5.size(),
              100 * loo1x.accuracy, 100 * loo3x.accuracy);
  c.results.add("fig7_loo", Json::Object()
                                .add("paper_accuracy_k1", Json::number(0.67, 2))
                                .add("paper_accuracy_k3", Json::number(0.78, 2))
                                .add("k1", confusion_json(loo1))
                                .add("k3", confusion_json(loo3))
                                .add("samples_more_approaches", Json::integer(long(c.data.set1x5.size())))
                                .add("k1_more_approaches", confusion_json(loo1x))
                                .add("k3_more_approaches", confusion_json(loo3x))
                                .json(2));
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

Fig9Point fig9_point(int encounter, ObjectKind kind, const Decision<float>& d) {
  return {encounter, kind, d.recall.confidence, d.recall.label, d.label, d.plan ? d.plan->targets.size() : 0};
}

/// The paper's agent meets the two novel objects in turn, its memory starting with data set 1; the
/// encounters become data set 2.
std::vector<Fig9Point> learn_novel_objects(Context& c) {
  PaperAgent learner = make_agent(kNeverSkip, kAlpha);
  for (const Encounter& e : c.data.set1) learner.memory.add(e.descriptor, e.truth(), 0, Source::External);
  std::vector<Fig9Point> points;
  const int total = 2 * c.novel_encounters;
  for (int i = 0; i < total; ++i) {
    const ObjectKind kind = i < c.novel_encounters ? ObjectKind::NovelTraversable : ObjectKind::NovelNonTraversable;
    Encounter e = encounter(learner, c.camera, kind, c.seed_base + 20000 + std::uint64_t(i));
    sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
    points.push_back(fig9_point(i + 1, kind, learner.assess(e.frame, antenna, double(i + 1))));
    c.data.set2.push_back(std::move(e));
    c.progress.step("encounter", i + 1, total);
  }
  return points;
}

/// The robot's own agent on the same encounters.
struct RobotRun {
  std::vector<Fig9Point> points;
  int probed = 0, from_memory = 0, from_memory_right = 0;
};

/// The recommended descriptor, the calibrated memory and the thresholds derived for it (skip at 0.8, novel
/// beyond 3 spreads), its memory starting with data set 1 too.
RobotRun robot_on_novel_objects(const Context& c) {
  RobotRun run;
  Agent<> robot = make_robot_agent();
  for (const Encounter& e : c.data.set1) robot.memory.add(robot.describe(e.object), e.truth(), 0, Source::External);
  for (std::size_t i = 0; i < c.data.set2.size(); ++i) {
    const Encounter& e = c.data.set2[i];
    sim::SimAntenna antenna(e.scene.world, e.scene.T_world_camera);
    const auto d = robot.assess(e.frame, antenna, double(i + 1));
    run.points.push_back(fig9_point(int(i) + 1, e.kind, d));
    run.probed += d.action == Action::Probed;
    if (d.action == Action::FromMemory) ++run.from_memory, run.from_memory_right += d.label == e.truth();
  }
  return run;
}

/// The paper's agent's confidences and a line through each object's (the paper: both rise as it learns).
struct Fig9Result {
  std::vector<Fig9Point> points;
  LineFit object1, object2;
};

Fig9Result fit_per_object(std::vector<Fig9Point> points, int novel_encounters) {
  std::vector<double> xa, ya, xb, yb;
  for (const auto& p : points) {
    const bool first = p.encounter <= novel_encounters;
    (first ? xa : xb).push_back(p.encounter);
    (first ? ya : yb).push_back(p.confidence);
  }
  return {std::move(points), fit_line(xa, ya), fit_line(xb, yb)};
}

void print_confidences(const std::vector<Fig9Point>& points) {
  for (const auto& p : points) std::printf("%.2f%s%s", p.confidence, tn(p.recalled), p.encounter % 10 ? " " : "\n  ");
}

Json fig9_json(const Fig9Result& f, const RobotRun& robot) {
  const auto& p9 = f.points;
  const auto& r9 = robot.points;
  return Json::Object()
      .add("confidence", Json::array_of(p9, [](const Fig9Point& p) { return Json::number(p.confidence); }))
      .add("recalled", Json::array_of(p9, [](const Fig9Point& p) { return Json::string(tn(p.recalled)); }))
      .add("probe_label", Json::array_of(p9, [](const Fig9Point& p) { return Json::string(tn(p.label)); }))
      .add("targets", Json::array_of(p9, [](const Fig9Point& p) { return Json::integer(long(p.targets)); }))
      .add("fit_object1", Json::array({Json::number(f.object1.intercept), Json::number(f.object1.slope)}))
      .add("fit_object2", Json::array({Json::number(f.object2.intercept), Json::number(f.object2.slope)}))
      .add("paper", Json::string("rising confidence for both objects; low at the second object's first meeting"))
      .add("robot_confidence", Json::array_of(r9, [](const Fig9Point& p) { return Json::number(p.confidence); }))
      .add("robot_recalled", Json::array_of(r9, [](const Fig9Point& p) { return Json::string(tn(p.recalled)); }))
      .add("robot_probed", Json::integer(robot.probed))
      .add("robot_from_memory", Json::integer(robot.from_memory))
      .add("robot_from_memory_right", Json::integer(robot.from_memory_right))
      .json(2);
}

Fig9Result run_fig9(Context& c) {
  c.progress.begin("Fig. 9: learning the two novel objects (memory starts with data set 1)");
  const Fig9Result fig9 = fit_per_object(learn_novel_objects(c), c.novel_encounters);
  const std::size_t second_first = std::size_t(c.novel_encounters);  // the second object's first meeting
  std::printf(
      "\nFig. 9. Recall confidence per encounter (paper: rising trend for each object, low at the first "
      "meeting of the second)\n  ");
  print_confidences(fig9.points);
  std::printf("\n  linear fit object 1: %.3f + %.4f x   object 2: %.3f + %.4f x   first meeting of object 2: %.2f\n",
              fig9.object1.intercept, fig9.object1.slope, fig9.object2.intercept, fig9.object2.slope,
              fig9.points[second_first].confidence);
  const RobotRun robot = robot_on_novel_objects(c);
  std::printf("  the robot's agent (recommended descriptor, calibrated memory, skip at 0.8):\n  ");
  print_confidences(robot.points);
  std::printf("\n  probed %d of %d encounters, acted on memory %d times (%d right), first meeting of object 2: %.2f\n",
              robot.probed, 2 * c.novel_encounters, robot.from_memory, robot.from_memory_right,
              robot.points[second_first].confidence);
  c.results.add("fig9", fig9_json(fig9, robot));
  return fig9;
}

// ---------------------------------------------------------------- Table II
Json table2_row_json(std::size_t i, const Encounter& e, const Recall& r, bool ok) {
  return Json::Object()
      .add("object", Json::string(std::string("(") + kLetters[i] + ") " + to_string(e.kind)))
      .add("traversable", Json::boolean(e.traversable()))
      .add("confidence", Json::number(r.confidence))
      .add("classification", Json::string(to_string(r.label)))
      .add("correct", Json::boolean(ok))
      .add("paper_confidence", Json::number(kPaperTable2Confidence[i], 2))
      .add("paper_correct", Json::boolean(kPaperTable2Correct[i]))
      .json(4);
}

void run_table2(Context& c) {
  c.progress.begin("Table II: data set 1 from a memory of data set 2 only, k = 5");
  const PaperMemory<> m2 = memory_of(c.data.set2, 5);
  std::printf("\nTable II. Data set 1 classified from data set 2 only, k = 5 (paper / ours)\n");
  std::printf("  object              traversable  confidence   classification\n");
  std::vector<Json> rows;
  int right = 0;
  for (std::size_t i = 0; i < 9; ++i) {
    const Encounter& e = c.data.set1[i];
    const Recall r = m2.recall(e.descriptor, 5);
    const bool ok = r.label == e.truth();
    right += ok;
    std::printf("  (%c) %-16s %-11s  %.2f / %.2f  %s / %s\n", kLetters[i], to_string(e.kind), yes_no(e.traversable()),
                kPaperTable2Confidence[i], r.confidence, kPaperTable2Correct[i] ? "right" : "wrong",
                ok ? "right" : "wrong");
    rows.push_back(table2_row_json(i, e, r, ok));
  }
  std::printf("  right: 6/9 / %d/9\n", right);
  c.results.add("table2", Json::Object()
                              .add("correct", Json::integer(right))
                              .add("paper_correct", Json::integer(6))
                              .add("rows", Json::array(rows))
                              .json(2));
}

// ---------------------------------------------------------------- Fig. 10
/// Planned targets (haptic interactions) for new approaches to novel object 1, per alpha and per number of
/// its samples in memory.
struct Fig10Result {
  std::vector<float> alphas;
  std::vector<int> sizes;                         ///< samples of object 1 in memory
  std::vector<double> confidence;                 ///< mean recall confidence, per size
  std::vector<std::vector<double>> interactions;  ///< mean planned targets, [alpha][size]
  std::size_t queries = 0;                        ///< new approaches averaged over
};

std::vector<Encounter> fig10_queries(Context& c) {
  std::vector<Encounter> queries;
  for (int q = 0; q < (c.opt.quick ? 2 : 5); ++q)
    queries.push_back(
        encounter(c.agent, c.camera, ObjectKind::NovelTraversable, c.seed_base + 30000 + std::uint64_t(q)));
  return queries;
}

Fig10Result fig10_curves(Context& c) {
  Fig10Result f;
  f.alphas = {0.6f, 0.7f, 0.8f, 0.9f, 1.0f};
  for (int n = 0; n <= c.novel_encounters; n += (c.opt.quick ? 2 : 2)) f.sizes.push_back(n);
  const std::vector<Encounter> queries = fig10_queries(c);
  f.queries = queries.size();
  f.interactions.resize(f.alphas.size());
  for (int n : f.sizes) {
    PaperMemory<> m = memory_of(c.data.set1, 5);
    for (int i = 0; i < n; ++i)
      m.add(c.data.set2[std::size_t(i)].descriptor, c.data.set2[std::size_t(i)].truth(), 1, Source::Probe);
    double conf = 0;
    std::vector<double> sum(f.alphas.size(), 0.0);
    for (const Encounter& q : queries) {
      const Recall r = m.recall(q.descriptor);
      const float conf_q = r.label == Label::Traversable ? r.confidence : 0.0f;  // a wrong recall earns no trust
      conf += conf_q;
      for (std::size_t a = 0; a < f.alphas.size(); ++a) {
        const HapticPlanner<float> planner = sim::haptic_planner(f.alphas[a]);
        sum[a] += double(planner.plan(q.object, sim::T_antenna_camera(), conf_q).targets.size());
      }
    }
    f.confidence.push_back(conf / double(queries.size()));
    for (std::size_t a = 0; a < f.alphas.size(); ++a) f.interactions[a].push_back(sum[a] / double(queries.size()));
  }
  return f;
}

void print_fig10(const Fig10Result& f) {
  std::printf(
      "\nFig. 10. Haptic interactions (planned targets, mean of %zu new approaches) vs samples of object 1 "
      "in memory (paper: fewer with more samples and with higher alpha)\n  samples  conf ",
      f.queries);
  for (float a : f.alphas) std::printf(" a=%.1f ", a);
  std::printf("\n");
  for (std::size_t j = 0; j < f.sizes.size(); ++j) {
    std::printf("  %5d   %.2f ", f.sizes[j], f.confidence[j]);
    for (std::size_t a = 0; a < f.alphas.size(); ++a) std::printf(" %5.1f ", f.interactions[a][j]);
    std::printf("\n");
  }
}

Json fig10_json(const Fig10Result& f) {
  Json::Object o;
  o.add("samples", Json::array_of(f.sizes, [](int n) { return Json::integer(n); }));
  o.add("confidence", Json::array_of(f.confidence, [](double c) { return Json::number(c); }));
  std::vector<Json> series;
  for (std::size_t a = 0; a < f.alphas.size(); ++a)
    series.push_back(
        Json::Object()
            .add("alpha", Json::number(f.alphas[a], 2))
            .add("interactions", Json::array_of(f.interactions[a], [](double v) { return Json::number(v, 2); }))
            .json(4));
  o.add("series", Json::array(series));
  return o.json(2);
}

Fig10Result run_fig10(Context& c) {
  c.progress.begin("Fig. 10: haptic interactions vs samples of novel object 1 in memory, several alpha");
  const Fig10Result f = fig10_curves(c);
  print_fig10(f);
  c.results.add("fig10", fig10_json(f));
  return f;
}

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
    row.stuck_differences.push_back(std::abs(agent.gist(frame).value - agent.gate.reference()));
    if (++attempts_stuck == 3) break;
  }
  if (row.stuck) row.relabelled = agent.stuck(double(max_evaluations)).changed();
  row.travelled_m = robot.travelled_m() - entered_m;
  return row;
}

/// One of Table III's objects; are the same shrub patch, with open space or a wall behind.
struct Table3Case {
  const char* name;
  ObjectKind kind;
  sim::Backdrop backdrop;
  std::uint64_t seed;
  bool paper_detected;
};

std::array<Table3Case, 4> table3_cases(std::uint64_t seed_base) {
  return {{{"A-1", ObjectKind::ShrubPatch, sim::Backdrop::Open, seed_base + 40001, true},
           {"A-2", ObjectKind::ShrubPatch, sim::Backdrop::Wall, seed_base + 40001, true},
           {"B", ObjectKind::FlimsyCanes, sim::Backdrop::Open, seed_base + 40002, false},
           {"C", ObjectKind::Twigs, sim::Backdrop::Open, seed_base + 40003, true}}};
}

constexpr double kTable3Step_m = 0.1;      // the robot's progression between evaluations
constexpr int kTable3MaxEvaluations = 12;  // per traversal

/// Several traversals of one case, each from another seed; the first is the table's row.
struct Table3Trials {
  std::vector<Table3Row> runs;
  int detected = 0, stuck = 0;
};

Table3Trials traverse_trials(const Context& c, const Table3Case& tc, int trials) {
  Table3Trials out;
  for (int t = 0; t < trials; ++t)
    out.runs.push_back(traverse(c.camera, tc.name, tc.kind, tc.backdrop, tc.seed + 100 * std::uint64_t(t),
                                kTable3Step_m, kTable3MaxEvaluations));
  for (const auto& x : out.runs) out.detected += x.detected, out.stuck += x.stuck;
  return out;
}

void print_table3_row(std::size_t i, const Table3Case& tc, const Table3Trials& t, int trials) {
  const Table3Row& r = t.runs.front();
  std::printf("  %-4s paper:", r.name.c_str());
  for (double v : kPaperTable3[i]) v >= 0 ? std::printf(" %.3f", v) : std::printf("   -  ");
  std::printf(" %-3s | ours:", yes_no(tc.paper_detected));
  for (double v : r.differences) std::printf(" %.3f", v);
  for (double v : r.stuck_differences) std::printf(" (%.3f)", v);
  std::printf(" -> %s; %d/%d trials detected, %d/%d stuck%s\n", r.detected ? "yes" : "no", t.detected, trials, t.stuck,
              trials, t.stuck ? " (relabelled not traversable)" : "");
}

Json table3_row_json(std::size_t i, const Table3Case& tc, const Table3Trials& t, int trials) {
  const Table3Row& r = t.runs.front();
  return Json::Object()
      .add("object", Json::string(r.name))
      .add("differences", Json::array_of(r.differences, [](double v) { return Json::number(v); }))
      .add("stuck_differences", Json::array_of(r.stuck_differences, [](double v) { return Json::number(v); }))
      .add("detected", Json::boolean(r.detected))
      .add("stuck", Json::boolean(r.stuck))
      .add("relabelled", Json::boolean(r.relabelled))
      .add("first_probe", Json::string(to_string(r.first_label)))
      .add("travelled_m", Json::number(r.travelled_m, 3))
      .add("trials", Json::integer(trials))
      .add("trials_detected", Json::integer(t.detected))
      .add("trials_stuck", Json::integer(t.stuck))
      .add("paper_differences", Json::array_of(std::vector<double>(kPaperTable3[i], kPaperTable3[i] + 4),
                                               [](double v) { return Json::number(v, 3); }))
      .add("paper_detected", Json::boolean(tc.paper_detected))
      .json(4);
}

void run_table3(Context& c) {
  c.progress.begin("Table III: gist while traversing A-1, A-2, B, C (rho = 0.03)");
  const int trials = c.opt.quick ? 2 : 5;  // the first is the table's row; all count for the rate
  std::printf(
      "\nTable III. |gist - reference| per evaluation, rho = 0.03 (paper | ours, first trial; "
      "detected in how many of %d trials)\n",
      trials);
  const std::array<Table3Case, 4> cases = table3_cases(c.seed_base);
  std::vector<Json> rows;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Table3Trials t = traverse_trials(c, cases[i], trials);
    print_table3_row(i, cases[i], t, trials);
    rows.push_back(table3_row_json(i, cases[i], t, trials));
  }
  c.results.add("table3", Json::Object()
                              .add("rho", Json::number(0.03, 3))
                              .add("step_m", Json::number(kTable3Step_m, 2))
                              .add("rows", Json::array(rows))
                              .json(2));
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

/// The line histogram and local geometry side by side.
using BothDescriptors = Concatenation<LineHistogram<>, LocalGeometry>;
BothDescriptors both_descriptors() { return BothDescriptors(LineHistogram<>(), LocalGeometry()); }

/// The study's three descriptors, each with its memory, over `replicates` draws of the study data.
std::array<DescriptorStudy, 3> study_descriptors(Context& c, int replicates, int instances) {
  std::array<DescriptorStudy, 3> s = {DescriptorStudy{"line_histogram", "paper", {}, {}},
                                      DescriptorStudy{"local_geometry", "default", {}, {}},
                                      DescriptorStudy{"line_histogram+local_geometry", "default", {}, {}}};
  const BothDescriptors both = both_descriptors();
  for (int r = 0; r < replicates; ++r) {
    // Far from the seeds the recommended defaults were chosen on (instances 1-12, 501-512, 1001-1012).
    const StudyData data = make_study_data(1000000 + 10000 * c.opt.seed + 1000 * std::uint64_t(r), instances);
    study_descriptor<PaperMemory<>>(s[0], LineHistogram<>(), data);
    study_descriptor<Memory<>>(s[1], LocalGeometry(), data);
    study_descriptor<Memory<>>(s[2], both, data);
    c.progress.step("replicate", r + 1, replicates);
  }
  return s;
}

/// The same three descriptors on the paper's data sets, in the study's order.
std::array<PaperSetRow, 3> paper_set_rows(const DataSets& d) {
  return {paper_sets<PaperMemory<>>(LineHistogram<>(), d.set1, d.set1x5, d.set2),
          paper_sets<Memory<>>(LocalGeometry(), d.set1, d.set1x5, d.set2),
          paper_sets<Memory<>>(both_descriptors(), d.set1, d.set1x5, d.set2)};
}

void print_paper_sets(const std::array<DescriptorStudy, 3>& studies, const std::array<PaperSetRow, 3>& rows) {
  std::printf(
      "\nDescriptors for real views. Data sets 1 and 2 (accuracy; paper: k = 1 67%%, k = 3 78%%, Table II 6/9)\n"
      "  %-31s %-8s %6s %6s %10s %6s %8s\n",
      "descriptor", "memory", "DS1 k1", "DS1 k3", "DS1 x5 k5", "DS2 k5", "Table II");
  for (std::size_t d = 0; d < 3; ++d)
    std::printf("  %-31s %-8s %5.0f%% %5.0f%% %9.0f%% %5.0f%% %6d/9\n", studies[d].name.c_str(),
                studies[d].memory.c_str(), 100 * rows[d].ds1_k1, 100 * rows[d].ds1_k3, 100 * rows[d].ds1x5,
                100 * rows[d].ds2, rows[d].table2_right);
}

void print_balanced(const std::array<DescriptorStudy, 3>& studies, int replicates, int instances) {
  std::printf(
      "  Balanced accuracy, k = 5, mean +- half-range over %d replicate%s of %d instances per kind (15 kinds, 2 "
      "views each):\n",
      replicates, replicates == 1 ? "" : "s", instances);
  std::printf("  %-27s", "");
  for (const DescriptorStudy& s : studies) std::printf(" %20s", s.name.substr(0, 20).c_str());
  std::printf("\n");
  for (const StudyExperiment& e : study_experiments()) {
    std::printf("  %-27s", e.title);
    for (const DescriptorStudy& s : studies)
      std::printf("        %5.2f +- %.2f", mean(s.balanced.at(e.key)), spread(s.balanced.at(e.key)));
    std::printf("\n");
  }
}

void print_calibration(const std::array<DescriptorStudy, 3>& studies, const std::array<Reliability, 3>& rel) {
  std::printf("  Calibration: confidence band, predictions, share right (pooled over the first four rows)\n");
  for (std::size_t d = 0; d < 3; ++d) {
    std::printf("  %-31s ECE %.3f |", studies[d].name.c_str(), rel[d].ece);
    for (std::size_t b = 0; b < 10; ++b)
      if (rel[d].n[b]) std::printf(" %.1f: %zu %.2f |", 0.1 * double(b), rel[d].n[b], rel[d].right[b]);
    std::printf("\n");
  }
}

Json descriptor_json(const DescriptorStudy& s, const PaperSetRow& row, const Reliability& rel) {
  std::vector<Json> bands;
  for (std::size_t b = 0; b < 10; ++b)
    bands.push_back(Json::Object()
                        .add("from", Json::number(0.1 * double(b), 1))
                        .add("predictions", Json::integer(long(rel.n[b])))
                        .add("share_right", Json::number(rel.right[b]))
                        .add("mean_confidence", Json::number(rel.confidence[b]))
                        .json(8));
  Json::Object experiments;
  for (const StudyExperiment& e : study_experiments())
    experiments.add(
        e.key, Json::Object()
                   .add("balanced_accuracy_mean", Json::number(mean(s.balanced.at(e.key))))
                   .add("per_replicate", Json::array_of(s.balanced.at(e.key), [](double v) { return Json::number(v); }))
                   .json(8));
  return Json::Object()
      .add("memory", Json::string(s.memory))
      .add("data_set_1_k1", Json::number(row.ds1_k1))
      .add("data_set_1_k3", Json::number(row.ds1_k3))
      .add("data_set_1_five_approaches_object_out", Json::number(row.ds1x5))
      .add("data_set_2", Json::number(row.ds2))
      .add("table2_right", Json::integer(row.table2_right))
      .add("experiments", experiments.json(6))
      .add("ece", Json::number(rel.ece))
      .add("reliability", Json::array(bands))
      .json(4);
}

void run_descriptors_for_real_views(Context& c) {
  c.progress.begin("Descriptors for real views: other sensors, degraded views, calibration");
  const int replicates = c.opt.quick ? 1 : 3, instances = c.opt.quick ? 2 : 4;
  const std::array<DescriptorStudy, 3> studies = study_descriptors(c, replicates, instances);
  const std::array<PaperSetRow, 3> rows = paper_set_rows(c.data);
  const std::array<Reliability, 3> rel = {reliability(studies[0].calibration), reliability(studies[1].calibration),
                                          reliability(studies[2].calibration)};
  print_paper_sets(studies, rows);
  print_balanced(studies, replicates, instances);
  print_calibration(studies, rel);
  std::printf("  recommended: %s; target (issue): >= 0.85 where line_histogram falls short\n",
              kRecommendedDescriptorName);
  Json::Object descriptors;
  for (std::size_t d = 0; d < 3; ++d) descriptors.add(studies[d].name, descriptor_json(studies[d], rows[d], rel[d]));
  c.results.add("descriptors", Json::Object()
                                   .add("recommended", Json::string(kRecommendedDescriptorName))
                                   .add("replicates", Json::integer(replicates))
                                   .add("instances_per_kind", Json::integer(instances))
                                   .add("results", descriptors.json(4))
                                   .json(2));
}

// ---------------------------------------------------------------- files
void write_results_json(const Context& c) {
  std::ofstream f(c.opt.out + "/results.json");
  f << c.results.json().text() << "\n";
}

/// The front view (antenna frame, height upward) that holds a plan's object points and targets.
struct FrontViewRange {
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
};

FrontViewRange front_view_range(const Plan<float>& plan) {
  FrontViewRange r;
  auto grow = [&](const Point3<float>& q) {
    r.x0 = std::min(r.x0, q.x()), r.x1 = std::max(r.x1, q.x()), r.y0 = std::min(r.y0, -q.y()),
    r.y1 = std::max(r.y1, -q.y());
  };
  for (const auto& c : plan.cut) grow(c.point_A);
  for (const auto& t : plan.targets) grow(t.surface_point_A);
  return r;
}

/// Fig. 4: the points of one vegetated object coloured by score, targets ringed.
void write_fig4_scores(const std::string& path, const Plan<float>& plan, const FrontViewRange& r) {
  SvgPlot p("Fig. 4: probe scores on a shrub (front view, antenna frame)", "x (m)", "height above joint (m)");
  p.range(r.x0, r.x1, r.y0, r.y1);
  for (const auto& c : plan.cut) p.point(c.point_A.x(), -c.point_A.y(), score_colour(c.score), 1.5);
  for (const auto& t : plan.targets) p.point(t.surface_point_A.x(), -t.surface_point_A.y(), score_colour(t.score), 4);
  p.legend("red: high score, blue: low", "black");
  p.write(path);
}

/// Fig. 5: the plan path (targets in execution order, shifted toward the centroid).
void write_fig5_plan(const std::string& path, const Plan<float>& plan, const FrontViewRange& r) {
  SvgPlot q("Fig. 5: haptic plan path on a shrub (front view)", "x (m)", "height above joint (m)");
  q.range(r.x0, r.x1, r.y0, r.y1);
  std::vector<std::pair<double, double>> path_xy;
  for (const auto& t : plan.targets) path_xy.emplace_back(t.position_A.x(), -t.position_A.y());
  for (const auto& c : plan.cut) q.point(c.point_A.x(), -c.point_A.y(), "#cccccc", 1.2);
  q.line(path_xy, "#d62728");
  for (std::size_t i = 0; i < path_xy.size(); ++i) {
    q.point(path_xy[i].first, path_xy[i].second, "#d62728", 3);
    q.text(path_xy[i].first, path_xy[i].second, std::to_string(i + 1));
  }
  q.legend("grey: object voxels; red: targets in order", "black");
  q.write(path);
}

void write_fig9_svg(const Context& c, const Fig9Result& fig9) {
  const int n = c.novel_encounters, total = 2 * c.novel_encounters;
  const LineFit& fa = fig9.object1;
  const LineFit& fb = fig9.object2;
  SvgPlot p("Fig. 9: confidence while learning two novel objects", "encounter", "confidence");
  p.range(0, total + 1, 0, 1);
  for (const auto& pt : fig9.points)
    p.point(pt.encounter, pt.confidence, pt.kind == ObjectKind::NovelTraversable ? "#1f77b4" : "#ff7f0e");
  p.line({{1, fa.intercept + fa.slope}, {n, fa.intercept + fa.slope * n}}, "#1f77b4", true);
  p.line({{n + 1, fb.intercept + fb.slope * (n + 1)}, {total, fb.intercept + fb.slope * total}}, "#ff7f0e", true);
  p.legend("object 1 (traversable)", "#1f77b4");
  p.legend("object 2 (not traversable)", "#ff7f0e");
  p.write(c.opt.out + "/fig9_confidence.svg");
}

void write_fig10_svg(const Context& c, const Fig10Result& f) {
  SvgPlot p("Fig. 10: haptic interactions vs samples in memory", "samples of object 1 in memory", "interactions");
  double top = 1;
  for (const auto& s : f.interactions)
    for (double v : s) top = std::max(top, v);
  p.range(0, f.sizes.back(), 0, top * 1.1);
  const char* colours[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
  for (std::size_t a = 0; a < f.alphas.size(); ++a) {
    std::vector<std::pair<double, double>> xy;
    for (std::size_t j = 0; j < f.sizes.size(); ++j) xy.emplace_back(f.sizes[j], f.interactions[a][j]);
    p.line(xy, colours[a]);
    char label[32];
    std::snprintf(label, sizeof label, "alpha = %.1f", f.alphas[a]);
    p.legend(label, colours[a]);
  }
  p.write(c.opt.out + "/fig10_alpha.svg");
}

void write_files(const Context& c, const Fig9Result& fig9, const Fig10Result& fig10) {
  write_results_json(c);
  const Plan<float> plan = c.agent.planner.plan(c.data.set1[3].object, c.agent.settings().T_antenna_camera, 0.0f);
  const FrontViewRange range = front_view_range(plan);  // set1[3] is the shrub
  write_fig4_scores(c.opt.out + "/fig4_scores.svg", plan, range);
  write_fig5_plan(c.opt.out + "/fig5_plan.svg", plan, range);
  write_fig9_svg(c, fig9);
  write_fig10_svg(c, fig10);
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
  Progress progress(7);
  Json::Object results;
  PaperAgent agent = make_agent(kNeverSkip, kAlpha);
  DataSets data;
  Context c{opt, camera, opt.seed * 1000003, opt.quick ? 6 : 20, agent, data, results, progress};

  add_settings(c);
  data.set1 = data_set_1(c);
  run_table1(c);
  run_fig7(c);                          // fills data.set1x5
  const Fig9Result fig9 = run_fig9(c);  // fills data.set2
  run_table2(c);
  const Fig10Result fig10 = run_fig10(c);
  run_table3(c);
  run_descriptors_for_real_views(c);
  write_files(c, fig9, fig10);
  std::printf(
      "\nwrote results.json, fig4_scores.svg, fig5_plan.svg, fig9_confidence.svg, fig10_alpha.svg to %s "
      "(%.1f s)\n",
      std::filesystem::absolute(opt.out).string().c_str(), progress.elapsed_s());
  return 0;
}
