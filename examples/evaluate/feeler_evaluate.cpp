// feeler_evaluate: how well every built-in descriptor tells traversable from not traversable on your own
// labelled segments, by leave-one-out and (with groups) leave-one-group-out, k nearest neighbours.
//
//   feeler_evaluate --segments LIST.csv [--k K] [--json OUT] [--descriptor NAME]... [--ground-y M]
//
// LIST.csv: header path,label[,group]; a row per segment; path absolute or relative to the CSV's folder; label
// traversable or not_traversable. A segment is the object's points only (ground removed), .xyz or .pcd, in the
// camera frame (x right, y down, z forward) with the ground at y = --ground-y (default 0.3 m, the agent's
// default geometry). Everything the memory learns from its records (scales, spread) is refitted inside each
// training fold. See examples/evaluate/README.md.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/json.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/io/points.hpp"
#include "feeler/memory.hpp"
#include "segments.hpp"

using namespace feeler;
using feeler_examples::Json;

namespace {

struct Options {
  std::string segments, json;
  std::size_t k = 5;
  float ground_y_m = 0.3f;
  std::vector<std::string> descriptors;
};

const char* kUsage =
    "usage: feeler_evaluate --segments LIST.csv [--k K] [--json OUT] [--descriptor NAME]... [--ground-y M]\n"
    "  descriptors: line_histogram, local_geometry, line_histogram+local_geometry (default: all)\n";

struct Data {
  std::vector<Cloud<float>> clouds;  // levelled ground frame
  std::vector<Label> labels;
  std::vector<std::uint64_t> groups;  // index into group_names (each segment its own when there are none)
  std::vector<std::string> group_names;
  bool has_groups = false;
};

Json confusion_json(const ClassificationScore& s) {
  // rows: truth not_traversable, traversable; columns: predicted not_traversable, traversable
  std::vector<Json> rows;
  for (Label t : {Label::NotTraversable, Label::Traversable})
    rows.push_back(Json::array({Json::integer(static_cast<long long>(s.at(t, Label::NotTraversable))),
                                Json::integer(static_cast<long long>(s.at(t, Label::Traversable)))}));
  return Json::array(rows);
}

std::size_t unknown(const ClassificationScore& s) {
  return s.at(Label::NotTraversable, Label::Unknown) + s.at(Label::Traversable, Label::Unknown);
}

/// One descriptor with the memory the library pairs it with.
template <class MemoryT, class D>
Json evaluate(const std::string& name, const D& descriptor, const char* memory_name, const Data& data, std::size_t k) {
  MemoryT memory({.layout = descriptor.layout(), .k = k});
  std::map<RecordId, std::uint64_t> group_of;
  for (std::size_t i = 0; i < data.clouds.size(); ++i)
    group_of[memory.add(describe(descriptor, data.clouds[i]), data.labels[i], static_cast<double>(i), Source::External).id] =
        data.groups[i];
  const LeaveOneOut loo = leave_one_out(memory, k);
  const Interval loo_ci = bootstrap_balanced_accuracy(loo.predictions);
  std::printf("%-32s %4zu  %-20s LOO acc %.3f  bal %.3f [%.3f, %.3f]", name.c_str(), descriptor.layout().dimension,
              memory_name, loo.accuracy, loo.balanced_accuracy, loo_ci.low, loo_ci.high);
  Json::Object o;
  o.add("dimension", Json::integer(static_cast<long long>(descriptor.layout().dimension)));
  o.add("layout", Json::string(descriptor.layout().id()));
  o.add("memory", Json::string(memory_name));
  o.add("leave_one_out", Json::Object()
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
    o.add("leave_one_group_out", Json::Object()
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

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--segments" && has_value) {
      o.segments = argv[++i];
    } else if (a == "--json" && has_value) {
      o.json = argv[++i];
    } else if (a == "--descriptor" && has_value) {
      o.descriptors.push_back(argv[++i]);
    } else if (a == "--k" && has_value) {
      char* end = nullptr;
      const unsigned long long k = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0' || k < 1 || k > kMaxNeighbors) return std::fprintf(stderr, "--k must be 1 to 4096\n"), false;
      o.k = static_cast<std::size_t>(k);
    } else if (a == "--ground-y" && has_value) {
      char* end = nullptr;
      o.ground_y_m = std::strtof(argv[++i], &end);
      if (*end != '\0' || !std::isfinite(o.ground_y_m)) return std::fprintf(stderr, "--ground-y must be a number\n"), false;
    } else {
      return std::fprintf(stderr, "%s", kUsage), false;
    }
  }
  if (o.segments.empty()) return std::fprintf(stderr, "%s", kUsage), false;
  if (o.descriptors.empty()) o.descriptors = {"line_histogram", "local_geometry", "line_histogram+local_geometry"};
  for (const std::string& d : o.descriptors)
    if (d != "line_histogram" && d != "local_geometry" && d != "line_histogram+local_geometry")
      return std::fprintf(stderr, "unknown descriptor '%s'\n%s", d.c_str(), kUsage), false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  try {
    const feeler_examples::SegmentList list = feeler_examples::read_segment_list(opt.segments);
    Data data;
    data.has_groups = list.has_groups;
    std::map<std::string, std::uint64_t> group_index;
    std::size_t empty = 0;
    for (const auto& s : list.segments) {
      Cloud<float> c = io::read_points(s.path);
      for (auto& p : c) p.y() -= opt.ground_y_m;  // the levelled ground frame the descriptors expect
      std::size_t finite = 0;
      for (const auto& p : c) finite += p.allFinite();
      empty += finite == 0;
      data.clouds.push_back(std::move(c));
      data.labels.push_back(s.label);
      const std::string g = list.has_groups ? s.group : std::to_string(data.clouds.size());
      const auto [it, inserted] = group_index.try_emplace(g, data.group_names.size());
      if (inserted) data.group_names.push_back(g);
      data.groups.push_back(it->second);
    }
    std::size_t traversable = 0;
    for (Label l : data.labels) traversable += l == Label::Traversable;
    std::printf("%zu segments (%zu traversable, %zu not), %zu groups, k = %zu%s\n", data.clouds.size(), traversable,
                data.clouds.size() - traversable, data.group_names.size(), opt.k,
                data.has_groups ? "" : " (no group column: leave-one-group-out skipped)");
    if (empty) std::fprintf(stderr, "warning: %zu segments have no finite point (their descriptors are zeros)\n", empty);
    std::printf("%-32s %4s  %-20s\n", "descriptor", "dim", "memory");
    Json::Object descriptors;
    for (const std::string& name : opt.descriptors) {
      if (name == "line_histogram")
        descriptors.add(name, evaluate<PaperMemory<>>(name, LineHistogram<>(), "paper (weighted L1, 1 - d)", data, opt.k));
      else if (name == "local_geometry")
        descriptors.add(name, evaluate<Memory<>>(name, LocalGeometry(), "default (scaled L1, exp)", data, opt.k));
      else
        descriptors.add(name, evaluate<Memory<>>(name, Concatenation<LineHistogram<>, LocalGeometry>(LineHistogram<>(), LocalGeometry()),
                                                 "default (scaled L1, exp)", data, opt.k));
    }
    std::printf("recommended: %s (the library's default descriptor, fixed in code)\n", kRecommendedDescriptorName);
    if (!opt.json.empty()) {
      const Json out = Json::Object()
                           .add("segments", Json::integer(static_cast<long long>(data.clouds.size())))
                           .add("k", Json::integer(static_cast<long long>(opt.k)))
                           .add("recommended", Json::string(kRecommendedDescriptorName))
                           .add("ground_y_m", Json::number(opt.ground_y_m, 3))
                           .add("confusion_order", Json::string("rows truth, columns predicted: not_traversable, traversable"))
                           .add("descriptors", descriptors.json(2))
                           .json();
      std::ofstream f(opt.json);
      f << out.text() << "\n";
      if (!f) throw std::runtime_error("'" + opt.json + "': cannot write");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "feeler_evaluate: %s\n", e.what());
    return 1;
  }
  return 0;
}
