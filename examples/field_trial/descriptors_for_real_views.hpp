// Descriptors for real views (not a section III experiment): the line histogram, local geometry and both
// side by side, on the paper's data sets 1 and 2 and in the descriptor study (descriptor_study.hpp), which
// trains on one sensor and tests on another; with how well each one's recall confidence is calibrated.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "descriptor_study.hpp"
#include "report.hpp"
#include "seed_context.hpp"

namespace field_trial {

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
inline BothDescriptors both_descriptors() { return BothDescriptors(LineHistogram<>(), LocalGeometry()); }

struct DescriptorSeed {
  std::array<PaperSetRow, 3> paper_sets;
  std::array<DescriptorStudy, 3> study;  ///< the study's replicate this seed's task ran, if any
};

/// `replicate` < 0: only the paper's data sets; otherwise that replicate of the descriptor study too.
inline DescriptorSeed descriptors_seed(const SeedContext& c, std::uint64_t first_seed, int replicate) {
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

/// One study experiment's balanced accuracy per replicate (the first seeds' tasks ran them).
inline std::vector<double> replicates(const Report& rep, const std::vector<DescriptorSeed>& runs, std::size_t d,
                                      const std::string& key) {
  std::vector<double> v;
  for (int i = 0; i < rep.sizes.study_replicates; ++i)
    v.push_back(runs[std::size_t(i)].study[d].balanced.at(key).front());
  return v;
}

inline void report_descriptors(Report& rep, const std::vector<DescriptorSeed>& runs) {
  const std::size_t n = runs.size();
  const auto& names = runs.front().study;
  std::printf(
      "\nDescriptors for real views. Data sets 1 and 2, accuracy, mean +- sd over %zu seeds (paper: k = 1 "
      "67%%, k = 3 78%%, Table II 6/9)\n  %-31s %-8s %-11s %-11s %-15s %-11s %s\n",
      n, "descriptor", "memory", "DS1 k1", "DS1 k3", "DS1 views k5", "DS2 k5", "Table II");
  Json::Object descriptors;
  std::array<std::vector<feeler::Prediction>, 3> pooled;
  for (std::size_t d = 0; d < 3; ++d) {
    const auto get = [&](double PaperSetRow::*f) {
      return over_seeds(runs, [&](const DescriptorSeed& r) { return r.paper_sets[d].*f; });
    };
    const Stats k1 = get(&PaperSetRow::ds1_k1), k3 = get(&PaperSetRow::ds1_k3), vw = get(&PaperSetRow::ds1_views),
                ds2 = get(&PaperSetRow::ds2), t2 = get(&PaperSetRow::table2_right);
    std::printf("  %-31s %-8s %-11s %-11s %-15s %-11s %.1f/9\n", names[d].name.c_str(), names[d].memory.c_str(),
                pm(k1, true).c_str(), pm(k3, true).c_str(), pm(vw, true).c_str(), pm(ds2, true).c_str(), t2.mean);
    Json::Object experiments;
    for (const StudyExperiment& e : study_experiments()) {
      const auto v = replicates(rep, runs, d, e.key);
      experiments.add(
          e.key,
          Json::Object().add("balanced_accuracy", stats_json(stats_of(v))).add("per_replicate", numbers(v)).json(8));
    }
    for (int i = 0; i < rep.sizes.study_replicates; ++i) {
      const auto& c = runs[std::size_t(i)].study[d].calibration;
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
    for (std::size_t d = 0; d < 3; ++d)
      std::printf("         %s", pm(stats_of(replicates(rep, runs, d, e.key))).c_str());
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

}  // namespace field_trial
