// The evaluation at the heart of feeler_evaluate, for any descriptor: leave-one-out and leave-one-group-out
// with every fold refitted, balanced accuracy with a bootstrap interval, confusion and per-group results.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "feeler/descriptor/descriptor.hpp"
#include "feeler/memory.hpp"
#include "json.hpp"

namespace feeler_examples {

/// Labelled segments: points in the levelled ground frame, a label and a group each.
struct SegmentData {
  std::vector<feeler::Cloud<float>> clouds;  // levelled ground frame
  std::vector<feeler::Label> labels;
  std::vector<std::uint64_t> groups;  // index into group_names (each segment its own when there are none)
  std::vector<std::string> group_names;
  bool has_groups = false;
};

inline Json confusion_json(const feeler::ClassificationScore& s) {
  using namespace feeler;
  // rows: truth not_traversable, traversable; columns: predicted not_traversable, traversable
  std::vector<Json> rows;
  for (Label t : {Label::NotTraversable, Label::Traversable})
    rows.push_back(Json::array({Json::integer(static_cast<long long>(s.at(t, Label::NotTraversable))),
                                Json::integer(static_cast<long long>(s.at(t, Label::Traversable)))}));
  return Json::array(rows);
}

inline std::size_t unknown(const feeler::ClassificationScore& s) {
  using feeler::Label;
  return s.at(Label::NotTraversable, Label::Unknown) + s.at(Label::Traversable, Label::Unknown);
}

/// Leave-one-out and (with groups) leave-one-group-out of one descriptor with memory type MemoryT, k neighbours;
/// prints a row and returns the descriptor's JSON object (feeler_evaluate's output).
template <class MemoryT, feeler::Descriptor D>
Json evaluate_descriptor(const std::string& name, const D& descriptor, const char* memory_name, const SegmentData& data,
                         std::size_t k) {
  using namespace feeler;
  MemoryT memory({.layout = descriptor.layout(), .k = k});
  std::map<RecordId, std::uint64_t> group_of;
  for (std::size_t i = 0; i < data.clouds.size(); ++i)
    group_of[memory.add(describe(descriptor, data.clouds[i]), data.labels[i], static_cast<double>(i), Source::External)
                 .id] = data.groups[i];
  const LeaveOneOut loo = leave_one_out(memory, k);
  const Interval loo_ci = bootstrap_balanced_accuracy(loo.predictions);
  std::printf("%-32s %4zu  %-20s LOO acc %.3f  bal %.3f [%.3f, %.3f]", name.c_str(), descriptor.layout().dimension,
              memory_name, loo.accuracy, loo.balanced_accuracy, loo_ci.low, loo_ci.high);
  Json::Object o;
  o.add("dimension", Json::integer(static_cast<long long>(descriptor.layout().dimension)));
  o.add("layout", Json::string(descriptor.layout().id()));
  o.add("memory", Json::string(memory_name));
  o.add("leave_one_out",
        Json::Object()
            .add("accuracy", Json::number(loo.accuracy))
            .add("balanced_accuracy", Json::number(loo.balanced_accuracy))
            .add("balanced_accuracy_interval", Json::array({Json::number(loo_ci.low), Json::number(loo_ci.high)}))
            .add("confusion", confusion_json(loo))
            .add("unknown", Json::integer(static_cast<long long>(unknown(loo))))
            .json(6));
  if (data.has_groups) {
    const LeaveOneOut logo = leave_one_out(memory, k, [&](RecordId id) { return group_of.at(id); });
    const Interval ci = bootstrap_balanced_accuracy(logo.predictions);
    std::printf("  LOGO acc %.3f  bal %.3f [%.3f, %.3f]", logo.accuracy, logo.balanced_accuracy, ci.low, ci.high);
    std::map<std::uint64_t, std::vector<Prediction>> per;
    for (const Prediction& p : logo.predictions) per[p.group].push_back(p);
    Json::Object groups;
    for (const auto& [g, preds] : per) {
      const ClassificationScore s = score(preds);
      groups.add(data.group_names[g], Json::Object()
                                          .add("segments", Json::integer(static_cast<long long>(s.evaluated)))
                                          .add("correct", Json::integer(static_cast<long long>(s.correct)))
                                          .add("accuracy", Json::number(s.accuracy))
                                          .json(10));
    }
    o.add("leave_one_group_out",
          Json::Object()
              .add("accuracy", Json::number(logo.accuracy))
              .add("balanced_accuracy", Json::number(logo.balanced_accuracy))
              .add("balanced_accuracy_interval", Json::array({Json::number(ci.low), Json::number(ci.high)}))
              .add("confusion", confusion_json(logo))
              .add("groups", Json::integer(static_cast<long long>(per.size())))
              .add("per_group", groups.json(8))
              .json(6));
  }
  std::printf("\n");
  return o.json(4);
}

}  // namespace feeler_examples
