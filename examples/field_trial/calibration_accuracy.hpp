// Calibration (paper II.B, thesis 4.3): how far each seed's own calibration lies from the simulator's mount, and
// our own study of the estimate's error against the number of babbling poses and the sensor's noise (the thesis
// names a calibration experiment, 6.1.1 and Table 6.1, only by captions: its poses and figures are not known).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>

#include "calibration_trial.hpp"
#include "report.hpp"
#include "seed_context.hpp"
#include "svg.hpp"

namespace field_trial {

struct CalibrationSeed {
  CalibrationError trial;                            ///< the seed's own calibration against the truth
  std::vector<std::vector<CalibrationError>> study;  ///< [grid][noise] (calibration_trial.hpp)
};

inline CalibrationSeed calibration_seed(const SeedContext& c) {
  return {c.calibration.error, calibration_study(c.camera, c.seed_base + kCalibrationOffset, c.calibration.error,
                                                 c.sizes.calibration_noise_study)};
}

/// Translation and rotation error of the calibrations that succeeded, and how many failed.
struct CalibrationCell {
  Stats translation_mm, rotation_deg, rms_mm;
  std::size_t failed = 0;
};
inline CalibrationCell cell_over(const std::vector<CalibrationSeed>& runs,
                                 const std::function<const CalibrationError&(const CalibrationSeed&)>& of) {
  std::vector<double> t, r, rms;
  CalibrationCell c;
  for (const CalibrationSeed& run : runs) {
    const CalibrationError& e = of(run);
    if (!e.ok) {
      ++c.failed;
      continue;
    }
    t.push_back(e.translation_mm), r.push_back(e.rotation_deg), rms.push_back(e.rms_mm);
  }
  c.translation_mm = stats_of(t), c.rotation_deg = stats_of(r), c.rms_mm = stats_of(rms);
  return c;
}

inline void write_calibration_svg(Report& rep, const std::vector<std::vector<CalibrationCell>>& cells, bool rotation) {
  SvgPlot p(
      rotation ? "Calibration: rotation error vs babbling poses" : "Calibration: translation error vs babbling poses",
      "babbling poses", rotation ? "rotation error (deg)" : "translation error (mm)");
  double top = 0;
  for (const auto& row : cells)
    for (const CalibrationCell& c : row) {
      const Stats& s = rotation ? c.rotation_deg : c.translation_mm;
      top = std::max(top, s.mean + s.sd);
    }
  p.range(0, double(study_grids().back().poses()), 0, top > 0 ? top : 1);
  for (std::size_t n = 0; n < cells.front().size(); ++n) {
    std::vector<std::pair<double, double>> xy;
    for (std::size_t g = 0; g < cells.size(); ++g) {
      const Stats& s = rotation ? cells[g][n].rotation_deg : cells[g][n].translation_mm;
      if (s.n == 0) continue;  // every seed failed: nothing to draw
      const double x = double(study_grids()[g].poses()) + 0.4 * (double(n) - 1);
      xy.emplace_back(x, s.mean);
      p.error_bar(x, s.mean, s.sd, kColours[n]);
    }
    p.line(xy, kColours[n]);
    char label[48];
    std::snprintf(label, sizeof label, "noise %gx Kinect (mean +- sd)", kStudyNoise[n]);
    p.legend(label, kColours[n], SvgPlot::Swatch::Line);
  }
  p.write(rep.path(rotation ? "calibration_rotation.svg" : "calibration_error.svg"));
}

inline void report_calibration(Report& rep, const std::vector<CalibrationSeed>& runs) {
  const std::size_t n = runs.size();
  const CalibrationCell trial =
      cell_over(runs, [](const CalibrationSeed& r) -> const CalibrationError& { return r.trial; });
  std::printf(
      "\nCalibration (paper II.B), run first in every seed: %zu babbling poses in front of an empty scene, the\n"
      "  background learned, the tip found by RANSAC, T_antenna_camera fitted to the pairs; every experiment below\n"
      "  uses that estimate. Against the simulator's mount, over %zu seeds: translation %.2f +- %.2f mm, rotation\n"
      "  %.3f +- %.3f deg (fit rms %.2f mm, which is what a robot without the truth sees)\n",
      study_grids()[kTrialGrid].poses(), n, trial.translation_mm.mean, trial.translation_mm.sd, trial.rotation_deg.mean,
      trial.rotation_deg.sd, trial.rms_mm.mean);

  const std::size_t columns = runs.front().study.front().size();
  std::vector<std::vector<CalibrationCell>> cells(study_grids().size());
  for (std::size_t g = 0; g < cells.size(); ++g)
    for (std::size_t k = 0; k < columns; ++k)
      cells[g].push_back(
          cell_over(runs, [g, k](const CalibrationSeed& r) -> const CalibrationError& { return r.study[g][k]; }));
  std::printf(
      "Calibration error vs babbling poses and sensor noise (our own study: the thesis names one only by its\n"
      "  captions), translation mm / rotation deg, mean +- sd over %zu seeds\n  poses",
      n);
  for (std::size_t k = 0; k < columns; ++k) std::printf("   noise %gx Kinect        ", kStudyNoise[k]);
  std::printf("\n");
  for (std::size_t g = 0; g < cells.size(); ++g) {
    std::printf("  %5zu", study_grids()[g].poses());
    for (const CalibrationCell& c : cells[g]) {
      if (c.failed == n) {
        std::printf("   failed in every seed     ");
        continue;
      }
      std::printf("   %5.2f+-%4.2f / %5.3f+-%5.3f", c.translation_mm.mean, c.translation_mm.sd, c.rotation_deg.mean,
                  c.rotation_deg.sd);
      if (c.failed) std::printf(" (%zu failed)", c.failed);
    }
    std::printf("\n");
  }

  auto cell_json = [](const CalibrationCell& c) {
    return Json::Object()
        .add("translation_mm", stats_json(c.translation_mm, 3))
        .add("rotation_deg", stats_json(c.rotation_deg, 4))
        .add("rms_mm", stats_json(c.rms_mm, 3))
        .add("seeds_failed", Json::integer(long(c.failed)))
        .json(6);
  };
  std::vector<Json> rows;
  for (std::size_t g = 0; g < cells.size(); ++g)
    rows.push_back(Json::Object()
                       .add("poses", Json::integer(long(study_grids()[g].poses())))
                       .add("by_noise", Json::array_of(cells[g], cell_json))
                       .json(4));
  std::vector<double> noise(kStudyNoise, kStudyNoise + columns);
  rep.results.add("calibration", Json::Object()
                                     .add("trial_poses", Json::integer(long(study_grids()[kTrialGrid].poses())))
                                     .add("trial", cell_json(trial))
                                     .add("noise_scales", numbers(noise, 2))
                                     .add("study", Json::array(rows))
                                     .json(2));
  write_calibration_svg(rep, cells, false);
  write_calibration_svg(rep, cells, true);
}

}  // namespace field_trial
