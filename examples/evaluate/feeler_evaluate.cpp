// feeler_evaluate: how well every built-in descriptor tells traversable from not traversable on your own
// labelled segments, by leave-one-out and (with groups) leave-one-group-out, k nearest neighbours.
//
//   feeler_evaluate --segments LIST.csv [--k K] [--json OUT] [--descriptor NAME]... [--ground-y M]
//                   [--choose-by-site] [--online]
//
// LIST.csv: header path,label[,group]; a row per segment; path absolute or relative to the CSV's folder; label
// traversable or not_traversable. A segment is the object's points only (ground removed), .xyz or .pcd, in the
// camera frame (x right, y down, z forward) with the ground at y = --ground-y (default 0.3 m, the agent's
// default geometry). Everything the memory learns from its records (scales, spread) is refitted inside each
// training fold. --online adds the prequential protocol of the library's default acting rule beside the fixed
// threshold (online.hpp). See examples/evaluate/README.md.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/descriptor_evaluation.hpp"
#include "../common/json.hpp"
#include "choose_by_site.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/io/points.hpp"
#include "feeler/memory.hpp"
#include "feeler/reliability/fixed_threshold.hpp"
#include "feeler/reliability/measured_reliability.hpp"
#include "online.hpp"
#include "segments.hpp"

using namespace feeler;
using feeler_examples::Json;
using feeler_examples::SegmentData;

namespace {

struct Options {
  std::string segments, json;
  std::size_t k = 5;
  float ground_y_m = 0.3f;
  std::vector<std::string> descriptors;
  bool choose_by_site = false;
  bool online = false;
};

const char* kUsage =
    "usage: feeler_evaluate --segments LIST.csv [--k K] [--json OUT] [--descriptor NAME]... [--ground-y M]\n"
    "                       [--choose-by-site] [--online]\n"
    "  descriptors: line_histogram, local_geometry, line_histogram+local_geometry (default: all)\n"
    "  --choose-by-site: choose among the local-geometry variants by leaving one site (environment) out\n"
    "  --online: the prequential protocol, each place's segments in ten seeded orders\n";

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--segments" && has_value) {
      o.segments = argv[++i];
    } else if (a == "--choose-by-site") {
      o.choose_by_site = true;
    } else if (a == "--json" && has_value) {
      o.json = argv[++i];
    } else if (a == "--online") {
      o.online = true;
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
      if (*end != '\0' || !std::isfinite(o.ground_y_m))
        return std::fprintf(stderr, "--ground-y must be a number\n"), false;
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

const std::vector<std::uint64_t> kOnlineSeeds{1000, 1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009};

Json::Object counts_object(const feeler_examples::OnlineCounts& c) {
  const auto share = [](std::size_t n, std::size_t of) { return Json::number(of ? double(n) / double(of) : 0.0); };
  Json::Object o;
  o.add("encounters", Json::integer(static_cast<long long>(c.encounters)))
      .add("probed", Json::integer(static_cast<long long>(c.probed)))
      .add("from_memory", Json::integer(static_cast<long long>(c.from_memory)))
      .add("wrong", Json::integer(static_cast<long long>(c.wrong)))
      .add("obstacle_as_traversable", Json::integer(static_cast<long long>(c.obstacle_as_traversable)))
      .add("explored", Json::integer(static_cast<long long>(c.explored)))
      .add("novel", Json::integer(static_cast<long long>(c.novel)))
      .add("probed_share", share(c.probed, c.encounters))
      .add("wrong_share", share(c.wrong, c.from_memory))
      .add("obstacle_as_traversable_share", share(c.obstacle_as_traversable, c.from_memory));
  return o;
}

/// Prints a row per place and the total, and returns the result's JSON object.
Json online_json(const std::string& rule, const feeler_examples::OnlineResult& r, int indent) {
  const auto row = [&](const std::string& name, const feeler_examples::OnlineCounts& c) {
    const auto pct = [](std::size_t n, std::size_t of) { return of ? 100.0 * double(n) / double(of) : 0.0; };
    std::printf(
        "  %-24s %-22s %5zu encounters  probed %5.1f%%  from memory %4zu  wrong %5.1f%%  obstacle as "
        "traversable %5.1f%%\n",
        rule.c_str(), name.c_str(), c.encounters, pct(c.probed, c.encounters), c.from_memory,
        pct(c.wrong, c.from_memory), pct(c.obstacle_as_traversable, c.from_memory));
  };
  Json::Object per;
  for (const auto& [env, c] : r.per_place) {
    row(env, c);
    per.add(env, counts_object(c).json(indent + 4));
  }
  row("all", r.total);
  return counts_object(r.total).add("per_environment", per.json(indent + 2)).json(indent);
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  try {
    const feeler_examples::SegmentList list = feeler_examples::read_segment_list(opt.segments);
    SegmentData data;
    data.has_groups = list.has_groups;
    std::map<std::string, std::uint64_t> group_index, site_index;
    std::vector<std::uint64_t> sites;
    std::vector<std::string> site_names;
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
      const auto [at, added] = site_index.try_emplace(s.environment, site_names.size());
      if (added) site_names.push_back(s.environment);
      sites.push_back(at->second);
    }
    std::size_t traversable = 0;
    for (Label l : data.labels) traversable += l == Label::Traversable;
    std::printf("%zu segments (%zu traversable, %zu not), %zu groups, k = %zu%s\n", data.clouds.size(), traversable,
                data.clouds.size() - traversable, data.group_names.size(), opt.k,
                data.has_groups ? "" : " (no group column: leave-one-group-out skipped)");
    if (empty)
      std::fprintf(stderr, "warning: %zu segments have no finite point (their descriptors are zeros)\n", empty);
    std::printf("%-32s %4s  %-20s\n", "descriptor", "dim", "memory");
    Json::Object descriptors;
    for (const std::string& name : opt.descriptors) {
      if (name == "line_histogram")
        descriptors.add(name, feeler_examples::evaluate_descriptor<PaperMemory<>>(
                                  name, LineHistogram<>(), "paper (weighted L1, 1 - d)", data, opt.k));
      else if (name == "local_geometry")
        descriptors.add(name, feeler_examples::evaluate_descriptor<Memory<>>(name, LocalGeometry(),
                                                                             "default (scaled L1, exp)", data, opt.k));
      else
        descriptors.add(name,
                        feeler_examples::evaluate_descriptor<Memory<>>(
                            name, Concatenation<LineHistogram<>, LocalGeometry>(LineHistogram<>(), LocalGeometry()),
                            "default (scaled L1, exp)", data, opt.k));
    }
    std::printf("recommended: %s (the library's default descriptor, fixed in code)\n", kRecommendedDescriptorName);
    if (opt.choose_by_site && site_names.size() < 2)
      throw std::runtime_error("--choose-by-site needs at least two sites (an environment or group column)");
    Json::Object online;
    if (opt.online) {
      feeler_examples::OnlineData od;
      std::map<std::string, std::size_t> place_index;
      const RecommendedDescriptor descriptor;
      for (std::size_t i = 0; i < data.clouds.size(); ++i) {
        od.descriptors.push_back(describe(descriptor, data.clouds[i]));
        od.labels.push_back(data.labels[i]);
        const std::string& env =
            list.segments[i].environment.empty() ? std::string("all") : list.segments[i].environment;
        const auto [it, inserted] = place_index.try_emplace(env, od.place_names.size());
        if (inserted) od.place_names.push_back(env);
        od.places.push_back(it->second);
      }
      const Memory<>::Settings ms{.layout = descriptor.layout(), .k = opt.k};
      const auto measured = [&](std::uint64_t seed) {
        return feeler_examples::OnlineRobot<Memory<>, MeasuredReliability>(Memory<>(ms), MeasuredReliability(), seed);
      };
      const auto fixed = [&](std::uint64_t seed) {
        return feeler_examples::OnlineRobot<Memory<>, FixedThreshold>(Memory<>(ms), FixedThreshold(), seed);
      };
      std::printf("online: %s, %zu places, orders %llu-%llu\n", kRecommendedDescriptorName, od.place_names.size(),
                  static_cast<unsigned long long>(kOnlineSeeds.front()),
                  static_cast<unsigned long long>(kOnlineSeeds.back()));
      using feeler_examples::run_online;
      online.add("descriptor", Json::string(kRecommendedDescriptorName))
          .add("orders",
               Json::array_of(kOnlineSeeds, [](std::uint64_t s) { return Json::integer(static_cast<long long>(s)); }))
          .add("from_empty", online_json("from_empty", run_online(od, kOnlineSeeds, false, true, measured), 4))
          .add("with_prior", online_json("with_prior", run_online(od, kOnlineSeeds, true, true, measured), 4))
          .add("with_prior_undeclared",
               online_json("with_prior_undeclared", run_online(od, kOnlineSeeds, true, false, measured), 4))
          .add("fixed_rule", Json::Object()
                                 .add("from_empty", online_json("fixed from_empty",
                                                                run_online(od, kOnlineSeeds, false, true, fixed), 6))
                                 .add("with_prior", online_json("fixed with_prior",
                                                                run_online(od, kOnlineSeeds, true, true, fixed), 6))
                                 .json(4));
    }
    Json::Object out;
    out.add("segments", Json::integer(static_cast<long long>(data.clouds.size())))
        .add("k", Json::integer(static_cast<long long>(opt.k)))
        .add("recommended", Json::string(kRecommendedDescriptorName))
        .add("ground_y_m", Json::number(opt.ground_y_m, 3))
        .add("confusion_order", Json::string("rows truth, columns predicted: not_traversable, traversable"))
        .add("descriptors", descriptors.json(2));
    if (opt.choose_by_site) out.add("choose_by_site", feeler_examples::choose_by_site(data, sites, site_names, opt.k));
    if (opt.online) out.add("online", online.json(2));
    if (!opt.json.empty()) {
      std::ofstream f(opt.json);
      f << out.json().text() << "\n";
      if (!f) throw std::runtime_error("'" + opt.json + "': cannot write");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "feeler_evaluate: %s\n", e.what());
    return 1;
  }
  return 0;
}
