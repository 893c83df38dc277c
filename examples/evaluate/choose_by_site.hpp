// feeler_evaluate --choose-by-site: how the recommended descriptor's defaults are chosen on real data, and the
// figure that choice earns. The candidates are a fixed list of local-geometry settings (below). For each site
// (the CSV's environment column) in turn, the candidate is chosen on the other sites alone, by the mean of
// two balanced accuracies there: leave one segment out, and leave one of those sites out (a robot meets new
// objects and new places). The held-out site's segments are then scored with it: by leave-one-out over every
// other segment, and with a memory of the other sites only. No site's labels shape the choice it is scored
// with. The library's default is the candidate the same criterion picks on every site. docs/descriptors.md
// has the figures.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "../common/descriptor_evaluation.hpp"
#include "../common/json.hpp"
#include "feeler/descriptor/local_geometry.hpp"
#include "feeler/memory.hpp"

namespace feeler_examples {

struct GeometryVariant {
  std::string name;
  feeler::LocalGeometry::Settings settings;
};

/// The candidates, fixed before the choice: today's weights (porosity and facing unweighted), and for porosity
/// radii of 0.15, 0.2 and 0.3 m: porosity and facing alone, beside today's blocks at two strengths, and beside
/// today's blocks without the 0.1 m radius and the extent (which real LiDAR views at 10-25 m resolve worst).
inline std::vector<GeometryVariant> geometry_variants() {
  using Settings = feeler::LocalGeometry::Settings;
  std::vector<GeometryVariant> out;
  Settings v1;  // the weights the simulated development data gave (docs/decisions.md), porosity and facing unweighted
  v1.weights = {.radii = {1.0f, 0.25f},
                .sparse = 0.5f,
                .extent = 3.0f,
                .shape_ratios = 0.25f,
                .height_profile = 1.0f,
                .depth_spread = 0.5f,
                .porosity = 0,
                .orientation = 0};
  out.push_back({"v1-weights", v1});
  for (float radius : {0.15f, 0.2f, 0.3f}) {
    char at[16];
    std::snprintf(at, sizeof at, "@%.2f", static_cast<double>(radius));
    Settings s = v1;
    s.porosity_radius_m = radius;
    Settings alone = s;
    alone.weights = {.radii = {0.0f, 0.0f},
                     .sparse = 0,
                     .extent = 0,
                     .shape_ratios = 0,
                     .height_profile = 0,
                     .depth_spread = 0,
                     .porosity = 1,
                     .orientation = 1};
    Settings joint = s, strong = s, trimmed = s;
    joint.weights.porosity = 2, joint.weights.orientation = 2;
    strong.weights.porosity = 4, strong.weights.orientation = 3;
    trimmed.weights.porosity = 2, trimmed.weights.orientation = 2;
    trimmed.weights.radii = {0.0f, 0.25f}, trimmed.weights.extent = 0;
    out.push_back({std::string("porosity+facing").append(at), alone});
    out.push_back({std::string("joint").append(at), joint});
    out.push_back({std::string("joint-strong").append(at), strong});
    out.push_back({std::string("joint-trimmed").append(at), trimmed});
  }
  return out;
}

/// The same values and the same block weights: a memory built for one recalls exactly like one built for the other.
inline bool same_layout(const feeler::DescriptorLayout& a, const feeler::DescriptorLayout& b) {
  if (a.id() != b.id() || a.blocks.size() != b.blocks.size()) return false;
  for (std::size_t i = 0; i < a.blocks.size(); ++i)
    if (a.blocks[i].weight != b.blocks[i].weight || a.blocks[i].nominal_scale != b.blocks[i].nominal_scale)
      return false;
  return true;
}

namespace detail {

struct VariantScores {
  std::vector<feeler::Label> loo, by_site;  ///< per segment: leave one out, and with its site held out
  /// Per site, on the other sites only: the criterion, the mean of their leave-one-out and their
  /// leave-one-site-out balanced accuracies.
  std::vector<double> without_site;
  double loo_balanced = 0, by_site_balanced = 0;
  double criterion() const { return 0.5 * (loo_balanced + by_site_balanced); }
};

inline double balanced(const std::vector<feeler::Label>& truth, const std::vector<feeler::Label>& predicted,
                       const std::vector<bool>& keep) {
  std::vector<feeler::Prediction> p;
  for (std::size_t i = 0; i < truth.size(); ++i)
    if (keep[i]) p.push_back({i, 0, truth[i], predicted[i], 0, 0});
  return feeler::score(p).balanced_accuracy;
}

inline VariantScores score_variant(const feeler::LocalGeometry& d, const SegmentData& data,
                                   const std::vector<std::uint64_t>& site, std::size_t sites, std::size_t k) {
  using namespace feeler;
  std::vector<std::vector<float>> desc;
  for (const auto& c : data.clouds) desc.push_back(describe(d, c));
  const auto memory_of = [&](const std::vector<bool>& keep, std::map<RecordId, std::size_t>& index) {
    Memory<> m({.layout = d.layout(), .k = k});
    for (std::size_t i = 0; i < desc.size(); ++i)
      if (keep[i]) index[m.add(desc[i], data.labels[i], static_cast<double>(i), Source::External).id] = i;
    return m;
  };
  const std::size_t n = desc.size();
  VariantScores v;
  v.loo.assign(n, Label::Unknown);
  v.by_site.assign(n, Label::Unknown);
  std::map<RecordId, std::size_t> index;
  const Memory<> all = memory_of(std::vector<bool>(n, true), index);
  for (const Prediction& p : leave_one_out(all, k).predictions) v.loo[index.at(p.id)] = p.predicted;
  for (const Prediction& p : leave_one_out(all, k, [&](RecordId id) { return site[index.at(id)]; }).predictions)
    v.by_site[index.at(p.id)] = p.predicted;
  const std::vector<bool> every(n, true);
  v.loo_balanced = balanced(data.labels, v.loo, every);
  v.by_site_balanced = balanced(data.labels, v.by_site, every);
  for (std::size_t s = 0; s < sites; ++s) {
    std::vector<bool> keep(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = site[i] != s;
    std::map<RecordId, std::size_t> inner_index;
    const Memory<> others = memory_of(keep, inner_index);
    const double loo = leave_one_out(others, k).balanced_accuracy;
    const double held =
        leave_one_out(others, k, [&](RecordId id) { return site[inner_index.at(id)]; }).balanced_accuracy;
    v.without_site.push_back(0.5 * (loo + held));
  }
  return v;
}

}  // namespace detail

/// Runs the choice on `data` with sites `site` (indices into `site_names`), prints it and returns its JSON.
inline Json choose_by_site(const SegmentData& data, const std::vector<std::uint64_t>& site,
                           const std::vector<std::string>& site_names, std::size_t k) {
  using namespace feeler;
  const std::vector<GeometryVariant> variants = geometry_variants();
  const std::size_t sites = site_names.size(), n = data.labels.size();
  std::vector<detail::VariantScores> scores;
  std::printf("\nchoose by site: %zu local_geometry variants, k = %zu, %zu sites\n%-24s %6s %6s   criterion without:",
              variants.size(), k, sites, "variant", "LOO", "site");
  for (const auto& s : site_names) std::printf(" %12.12s", s.c_str());
  std::printf("\n");
  Json::Object table;
  for (const GeometryVariant& v : variants) {
    scores.push_back(detail::score_variant(LocalGeometry(v.settings), data, site, sites, k));
    const auto& s = scores.back();
    std::printf("%-24s %6.3f %6.3f                     ", v.name.c_str(), s.loo_balanced, s.by_site_balanced);
    for (double b : s.without_site) std::printf(" %12.3f", b);
    std::printf("\n");
    table.add(v.name, Json::Object()
                          .add("leave_one_out_balanced", Json::number(s.loo_balanced))
                          .add("leave_one_site_out_balanced", Json::number(s.by_site_balanced))
                          .add("criterion_without_site",
                               Json::array_of(s.without_site, [](double b) { return Json::number(b); }))
                          .json(6));
  }
  // The choice: the best criterion, the earlier candidate on a tie.
  const auto best = [&](auto&& criterion) {
    std::size_t b = 0;
    for (std::size_t i = 1; i < variants.size(); ++i)
      if (criterion(scores[i]) > criterion(scores[b])) b = i;
    return b;
  };
  std::vector<Label> nested_loo(n, Label::Unknown), nested_site(n, Label::Unknown);
  Json::Object per_site;
  std::vector<std::size_t> chosen(sites);
  for (std::size_t s = 0; s < sites; ++s) {
    chosen[s] = best([&](const detail::VariantScores& v) { return v.without_site[s]; });
    for (std::size_t i = 0; i < n; ++i)
      if (site[i] == s) nested_loo[i] = scores[chosen[s]].loo[i], nested_site[i] = scores[chosen[s]].by_site[i];
  }
  std::printf("%-20s %-24s %5s %5s %5s %8s %9s\n", "held-out site", "chosen on the others", "segs", "trav", "not",
              "LOO bal", "site bal");
  for (std::size_t s = 0; s < sites; ++s) {
    std::vector<bool> keep(n);
    std::size_t count = 0, trav = 0;
    for (std::size_t i = 0; i < n; ++i) {
      keep[i] = site[i] == s;
      count += keep[i], trav += keep[i] && data.labels[i] == Label::Traversable;
    }
    const double loo = detail::balanced(data.labels, nested_loo, keep),
                 held = detail::balanced(data.labels, nested_site, keep);
    std::printf("%-20.20s %-24s %5zu %5zu %5zu %8.3f %9.3f\n", site_names[s].c_str(), variants[chosen[s]].name.c_str(),
                count, trav, count - trav, loo, held);
    per_site.add(site_names[s], Json::Object()
                                    .add("chosen", Json::string(variants[chosen[s]].name))
                                    .add("segments", Json::integer(static_cast<long long>(count)))
                                    .add("traversable", Json::integer(static_cast<long long>(trav)))
                                    .add("leave_one_out_balanced", Json::number(loo))
                                    .add("leave_one_site_out_balanced", Json::number(held))
                                    .json(6));
  }
  const std::vector<bool> every(n, true);
  const double loo = detail::balanced(data.labels, nested_loo, every),
               held = detail::balanced(data.labels, nested_site, every);
  const std::size_t overall = best([](const detail::VariantScores& v) { return v.criterion(); });
  const bool is_default = same_layout(LocalGeometry(variants[overall].settings).layout(), LocalGeometry().layout());
  std::printf(
      "nested (each site scored with the variant chosen without it): LOO bal %.3f, site held out bal %.3f\n"
      "chosen on every site: %s (LOO bal %.3f, site held out %.3f), %s\n",
      loo, held, variants[overall].name.c_str(), scores[overall].loo_balanced, scores[overall].by_site_balanced,
      is_default ? "the library's default" : "NOT the library's default on this data");
  // The figures by site of the variant chosen on every site (the default, when the line above says so).
  std::printf("%-20s %-24s %8s %9s\n", "site", "with that choice", "LOO bal", "site bal");
  Json::Object by_site;
  for (std::size_t s = 0; s < sites; ++s) {
    std::vector<bool> keep(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = site[i] == s;
    const double site_loo = detail::balanced(data.labels, scores[overall].loo, keep),
                 site_held = detail::balanced(data.labels, scores[overall].by_site, keep);
    std::printf("%-20.20s %-24s %8.3f %9.3f\n", site_names[s].c_str(), variants[overall].name.c_str(), site_loo,
                site_held);
    by_site.add(site_names[s], Json::Object()
                                   .add("leave_one_out_balanced", Json::number(site_loo))
                                   .add("leave_one_site_out_balanced", Json::number(site_held))
                                   .json(6));
  }
  return Json::Object()
      .add("k", Json::integer(static_cast<long long>(k)))
      .add("variants", table.json(4))
      .add("per_site", per_site.json(4))
      .add("nested_leave_one_out_balanced", Json::number(loo))
      .add("nested_leave_one_site_out_balanced", Json::number(held))
      .add("chosen_on_every_site", Json::string(variants[overall].name))
      .add("chosen_is_the_default", Json::boolean(is_default))
      .add("per_site_chosen_on_every_site", by_site.json(4))
      .json(2);
}

}  // namespace feeler_examples
