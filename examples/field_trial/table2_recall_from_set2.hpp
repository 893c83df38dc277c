// Table II (paper III.B): data set 1 classified, k = 5, by a memory that holds only data set 2 (the two novel
// objects), with the recall confidence of each object.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

inline constexpr double kPaperTable2Confidence[9] = {0.42, 0.37, 0.33, 0.65, 0.48, 0.49, 0.60, 0.44, 0.23};
inline constexpr bool kPaperTable2Correct[9] = {true, false, true, true, true, true, true, false, false};

struct Table2Row {
  Recall recall;
  Label truth = Label::Unknown;
  bool right() const { return recall.label == truth; }
};
using Table2Seed = std::vector<Table2Row>;  ///< data set 1's objects, (a)-(i)

inline Table2Seed table2_seed(const SeedContext& c) {
  const PaperMemory<> m2 = probed_memory_of(c.data.set2, set2_labels(c), 5);
  Table2Seed out;
  for (const Encounter& e : c.data.set1) out.push_back({m2.recall(e.descriptor, 5), e.truth()});
  return out;
}

inline void write_table2_svg(Report& rep, const std::vector<Stats>& conf) {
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

inline void report_table2(Report& rep, const std::vector<Table2Seed>& runs) {
  const std::size_t n = runs.size();
  std::printf(
      "\nTable II. Data set 1 classified from data set 2 only, k = 5 (paper / ours, mean +- sd over %zu seeds)\n"
      "  object               traversable  confidence          classified right\n",
      n);
  std::vector<Json> rows;
  std::vector<Stats> conf;
  for (std::size_t i = 0; i < 9; ++i) {
    const Label truth = runs.front()[i].truth;
    const bool truth_t = truth == Label::Traversable;
    conf.push_back(over_seeds(runs, [&](const Table2Seed& r) { return r[i].recall.confidence; }));
    const Stats right = over_seeds(runs, [&](const Table2Seed& r) { return r[i].recall.label == truth; });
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
  const Stats right = over_seeds(runs, [](const Table2Seed& r) {
    int c = 0;
    for (std::size_t i = 0; i < 9; ++i) c += r[i].right();
    return c;
  });
  // Do errors come with low confidence (the paper's observation)? Mean confidence of right and of wrong recalls.
  std::vector<double> c_right, c_wrong;
  for (const Table2Seed& r : runs)
    for (std::size_t i = 0; i < 9; ++i) (r[i].right() ? c_right : c_wrong).push_back(r[i].recall.confidence);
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

}  // namespace field_trial
