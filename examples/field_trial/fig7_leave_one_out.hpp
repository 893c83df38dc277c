// Fig. 7 (paper III.B): leave-one-out accuracy on data set 1 at k = 1 and k = 3, with the paper's protocol
// (one view per object) and with several views per object (the held-out object's views all left out).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

inline constexpr double kPaperFig7[2] = {0.67, 0.78};  // k = 1, k = 3
inline constexpr int kPaperFig7Confusion[2][2][2] = {{{2, 2}, {1, 4}},
                                                     {{3, 1}, {1, 4}}};  // [k][actual T, N][pred T, N]

enum Protocol {
  kOneView,    ///< data set 1 as the paper has it (one view per object)
  kObjectOut,  ///< several views per object, every view of the held-out object left out
  kViewOut,    ///< the same views, only the held-out view left out (its siblings stay): not the paper's protocol
};
struct Fig7Seed {
  std::array<std::array<LeaveOneOut, 2>, 3> loo;  ///< [protocol][k = 1, 3]
};

inline Fig7Seed fig7_seed(const SeedContext& c) {
  Fig7Seed f;
  const PaperMemory<> m1 = hand_labelled_memory_of(c.data.set1, 5), mv = hand_labelled_memory_of(c.data.set1_views, 5);
  std::map<RecordId, std::uint64_t> group_of;  // the memory adds in order: ids follow the views
  for (std::size_t s = 0; s < mv.store().slots(); ++s) group_of[mv.store().id(s)] = c.data.view_group[s];
  const std::size_t ks[2] = {1, 3};
  for (int i = 0; i < 2; ++i) {
    f.loo[kOneView][i] = leave_one_out(m1, ks[i]);
    f.loo[kObjectOut][i] = leave_one_out(mv, ks[i], [&](RecordId id) { return group_of.at(id); });
    f.loo[kViewOut][i] = leave_one_out(mv, ks[i]);
  }
  return f;
}

inline Json loo_json(const std::vector<Fig7Seed>& runs, Protocol protocol, int ki) {
  const auto acc = per_seed(runs, [&](const Fig7Seed& r) { return r.loo[protocol][ki].accuracy; });
  std::vector<Json> rows;  // the confusion summed over the seeds; rows actual T, N; columns predicted T, N
  for (Label t : {Label::Traversable, Label::NotTraversable}) {
    std::vector<Json> row;
    for (Label p : {Label::Traversable, Label::NotTraversable}) {
      std::size_t sum = 0;
      for (const Fig7Seed& r : runs) sum += r.loo[protocol][ki].at(t, p);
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
inline std::vector<int> fig7_right_per_object(const std::vector<Fig7Seed>& runs) {
  std::vector<int> right(9, 0);
  for (const Fig7Seed& r : runs)
    for (std::size_t i = 0; i < 9; ++i)  // predictions in record id order: data set 1's order
      right[i] += r.loo[kOneView][1].predictions[i].predicted == r.loo[kOneView][1].predictions[i].truth;
  return right;
}

inline void write_fig7_svg(Report& rep, const Stats acc[3][2]) {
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

inline void report_fig7(Report& rep, const std::vector<Fig7Seed>& runs) {
  Stats acc[3][2];
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < 2; ++k) acc[s][k] = over_seeds(runs, [&](const Fig7Seed& r) { return r.loo[s][k].accuracy; });
  const std::size_t n = runs.size();
  std::printf("\nFig. 7. Leave-one-out on data set 1, accuracy (paper / ours, mean +- sd over %zu seeds)\n", n);
  for (int k = 0; k < 2; ++k) {
    const auto sum = [&](Label t, Label p) {
      std::size_t s = 0;
      for (const Fig7Seed& r : runs) s += r.loo[kOneView][k].at(t, p);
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
  const std::vector<int> right = fig7_right_per_object(runs);
  std::printf("  k = 3, one view: seeds right per object:");
  for (std::size_t i = 0; i < 9; ++i) std::printf(" (%c) %d", kLetters[i], right[i]);
  std::printf(" of %zu\n", n);
  std::vector<Json> per_object;
  for (std::size_t i = 0; i < 9; ++i) per_object.push_back(Json::integer(right[i]));
  rep.results.add("fig7_loo", Json::Object()
                                  .add("paper_accuracy_k1", Json::number(kPaperFig7[0], 2))
                                  .add("paper_accuracy_k3", Json::number(kPaperFig7[1], 2))
                                  .add("one_view_k1", loo_json(runs, kOneView, 0))
                                  .add("one_view_k3", loo_json(runs, kOneView, 1))
                                  .add("views_per_object", Json::integer(rep.sizes.views_per_object))
                                  .add("object_out_k1", loo_json(runs, kObjectOut, 0))
                                  .add("object_out_k3", loo_json(runs, kObjectOut, 1))
                                  .add("view_out_k1", loo_json(runs, kViewOut, 0))
                                  .add("view_out_k3", loo_json(runs, kViewOut, 1))
                                  .add("one_view_k3_seeds_right_per_object", Json::array(per_object))
                                  .json(2));
  write_fig7_svg(rep, acc);
}

}  // namespace field_trial
