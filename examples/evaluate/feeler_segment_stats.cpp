// feeler_segment_stats: how a labelled segment set was sensed and cut (points per segment, range noise, mixed
// pixels, dropout, partial views, ground clutter; segment_stats.hpp), per environment and label: the medians,
// with the quartiles in brackets. Compares the simulator's LiDAR views with real ones beyond accuracy.
//
//   feeler_segment_stats --segments LIST.csv [--ground-y M]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "feeler/io/points.hpp"
#include "segment_stats.hpp"
#include "segments.hpp"

using namespace feeler;
using feeler_examples::SegmentStats;

int main(int argc, char** argv) {
  std::string list_path;
  float ground_y_m = 0.3f;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--segments" && i + 1 < argc) {
      list_path = argv[++i];
    } else if (a == "--ground-y" && i + 1 < argc) {
      char* end = nullptr;
      ground_y_m = std::strtof(argv[++i], &end);
      if (*end != '\0' || !std::isfinite(ground_y_m)) return std::fprintf(stderr, "--ground-y must be a number\n"), 2;
    } else {
      return std::fprintf(stderr, "usage: feeler_segment_stats --segments LIST.csv [--ground-y M]\n"), 2;
    }
  }
  if (list_path.empty())
    return std::fprintf(stderr, "usage: feeler_segment_stats --segments LIST.csv [--ground-y M]\n"), 2;
  try {
    const auto list = feeler_examples::read_segment_list(list_path);
    std::map<std::pair<std::string, std::string>, std::vector<SegmentStats>> by;
    for (const auto& s : list.segments) {
      Cloud<float> c = io::read_points(s.path);
      for (auto& p : c) p.y() -= ground_y_m;
      const std::string env = s.environment.empty() ? "all" : s.environment;
      by[{env, s.label == Label::Traversable ? "traversable" : "not_traversable"}].push_back(
          feeler_examples::segment_stats(c));
    }
    const std::pair<const char*, double SegmentStats::*> columns[] = {{"points", &SegmentStats::points},
                                                                      {"noise_m", &SegmentStats::noise_m},
                                                                      {"isolated", &SegmentStats::isolated},
                                                                      {"gaps", &SegmentStats::gaps},
                                                                      {"width_m", &SegmentStats::width_m},
                                                                      {"height_m", &SegmentStats::height_m},
                                                                      {"top_m", &SegmentStats::top_m},
                                                                      {"depth_m", &SegmentStats::depth_m},
                                                                      {"near_ground", &SegmentStats::near_ground}};
    std::printf("%-24s %-16s %5s", "environment", "label", "segs");
    for (const auto& c : columns) std::printf(" %20s", c.first);
    std::printf("\n");
    for (const auto& [key, stats] : by) {
      std::printf("%-24.24s %-16s %5zu", key.first.c_str(), key.second.c_str(), stats.size());
      for (const auto& c : columns) {
        std::vector<double> v;
        for (const auto& s : stats) v.push_back(s.*c.second);
        const double q1 = feeler_examples::detail::quantile_of(v, 0.25),
                     q2 = feeler_examples::detail::quantile_of(v, 0.5),
                     q3 = feeler_examples::detail::quantile_of(v, 0.75);
        char cell[64];
        if (c.second == &SegmentStats::points)
          std::snprintf(cell, sizeof cell, "%.0f [%.0f, %.0f]", q2, q1, q3);
        else
          std::snprintf(cell, sizeof cell, "%.3f [%.3f, %.3f]", q2, q1, q3);
        std::printf(" %20s", cell);
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "feeler_segment_stats: %s\n", e.what());
    return 1;
  }
  return 0;
}
