// The demo's command line and how much each experiment draws per seed (the default run, or --quick for CI).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace field_trial {

struct Options {
  std::string out = "results";
  std::uint64_t seed = 1;  ///< the first seed; the run uses seed, seed + 1, ...
  int seeds = 0;           ///< 0: the mode's default (10, --quick 2)
  int jobs = 0;            ///< 0: one per core, at most one per seed
  bool quick = false;
};

/// How much each experiment draws per seed; --quick shrinks every one (CI runs it under the sanitizers).
struct Sizes {
  int seeds = 10;
  int views_per_object = 4;   ///< Fig. 7: approaches to each data set 1 object
  int novel_encounters = 20;  ///< Fig. 9: the paper's 20 encounters with each novel object
  int fig10_queries = 3;      ///< Fig. 10: new approaches to novel object 1 per memory size
  /// The descriptor study (not a section III experiment, and the run's costliest part): replicates of
  /// instances per kind and half. Four instances, so that leaving an object out leaves three of its kind.
  int study_replicates = 3;
  int study_instances = 4;
  /// The calibration experiment's noise columns (2x and 4x the Kinect model); without them only 1x.
  bool calibration_noise_study = true;
  /// A 320 x 240 camera with the same field of view: a quarter of the pixels to render and read.
  bool half_vga = false;
  /// Moved to a new place: encounters in place A (the garden), then in place B (the orchard).
  int place_a_encounters = 100;
  int place_b_encounters = 60;
};

inline Sizes sizes_for(const Options& o) {
  Sizes s;
  if (o.quick)
    s = {2, 2, 6, 2, 1, 1, false, true, 8, 8};  // CI (twice, once under the sanitizers): the path, not the numbers
  if (o.seeds > 0) s.seeds = o.seeds;
  s.study_replicates = std::min(s.study_replicates, s.seeds);  // the first seeds' tasks run them
  return s;
}

/// false (after saying why on stderr) when the arguments are not the demo's.
inline bool parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) {
      o.out = argv[++i];
    } else if (a == "--seed" && has_value) {
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--seeds" && has_value) {
      o.seeds = std::atoi(argv[++i]);
      if (o.seeds < 2) return std::fprintf(stderr, "--seeds needs at least 2 (a spread)\n"), false;
    } else if (a == "--jobs" && has_value) {
      o.jobs = std::atoi(argv[++i]);
      if (o.jobs < 1) return std::fprintf(stderr, "--jobs needs at least 1\n"), false;
    } else if (a == "--quick") {
      o.quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--seed N] [--seeds M >= 2] [--jobs J] [--quick]\n", argv[0]);
      return false;
    }
  }
  return true;
}

}  // namespace field_trial
