// Where each experiment reports over the seeds: its table on stdout beside the paper's values, its section of
// results.json and its SVG figures; and the formatting they share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "../common/json.hpp"
#include "demo_options.hpp"
#include "feeler/sim.hpp"
#include "statistics.hpp"

namespace field_trial {

using feeler_examples::Json;

struct Report {
  const Options& opt;
  const Sizes& sizes;
  const std::vector<std::uint64_t>& seeds;  ///< the seeds that ran, in order
  Json::Object& results;                    ///< results.json, one section per experiment
  std::vector<std::string>& figures;        ///< the figures written, in order

  /// Where figure `name` goes; the run lists it at the end.
  std::string path(const std::string& name) {
    figures.push_back(name);
    return opt.out + "/" + name;
  }
};

inline constexpr const char* kLetters = "abcdefghi";
inline constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

inline const char* yes_no(bool b) { return b ? "yes" : "no"; }
/// "(d) shrub": data set 1's object i as the paper's tables name it.
inline std::string object_name(std::size_t i) {
  return std::string("(") + kLetters[i] + ") " + to_string(feeler::sim::kDataSet1[i]);
}

inline Json stats_json(const Stats& s, int digits = 4) {
  return Json::Object()
      .add("mean", Json::number(s.mean, digits))
      .add("sd", Json::number(s.sd, digits))
      .add("min", Json::number(s.min, digits))
      .add("max", Json::number(s.max, digits))
      .json(0);
}
inline Json numbers(const std::vector<double>& v, int digits = 4) {
  return Json::array_of(v, [digits](double x) { return Json::number(x, digits); });
}
/// "0.78 +- 0.09" (percent: "78 +- 9%").
inline std::string pm(const Stats& s, bool percent = false) {
  char b[48];
  if (percent)
    std::snprintf(b, sizeof b, "%.0f +- %.0f%%", 100 * s.mean, 100 * s.sd);
  else
    std::snprintf(b, sizeof b, "%.2f +- %.2f", s.mean, s.sd);
  return b;
}

}  // namespace field_trial
