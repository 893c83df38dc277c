// Lesson 04: the haptic interaction plan of paper II.E-F: where to touch an object, and how many times.
// Look at: the score C = a C_h + b C_d + g C_rho of each target, how the cutoff max(floor, alpha c)
// thins the plan as the memory grows confident, and the probe order and 5 cm shift.
#include <cmath>
#include <cstdio>

#include <feeler/planner.hpp>

#include "lesson.hpp"

int main() {
  std::printf("Lesson 04: the haptic plan\n\n");

  // An object in the antenna frame A (x right, y down, z forward; ground at y = joint_height_m = 0.3):
  // the front face of a 40 cm wide, 30 cm tall box, 60 cm ahead, sampled every 2 cm.
  feeler::Cloud<float> face_A;
  for (int ix = -10; ix <= 10; ++ix)
    for (int iy = 0; iy <= 15; ++iy) face_A.push_back({0.02f * float(ix), 0.3f - 0.02f * float(iy), 0.6f});

  // The paper's 5 cm spacing and 5 cm shift; alpha 1 and the 0.5 floor are the library's (the paper gives neither).
  const feeler::HapticPlanner<float> planner;
  const auto& s = planner.settings();
  std::printf("%zu points; weights a %.1f (low), b %.1f (central), g %.1f (dense); floor %.2f, alpha %.2f\n\n",
              face_A.size(), s.weight_height, s.weight_centroid, s.weight_density, s.score_floor, s.alpha);

  // A confident memory needs fewer probes: only points scoring above alpha * c survive, so the plan
  // shrinks as c grows (the floor keeps an unsure robot from probing noise).
  std::printf("confidence  cutoff  targets  cut: below cutoff / too close / unreachable\n");
  std::size_t previous_targets = SIZE_MAX;
  for (const float c : {0.0f, 0.5f, 0.8f, 0.95f}) {
    const auto plan = planner.plan(face_A, c);
    std::printf("   %.2f      %.2f    %3zu     %3zu / %3zu / %zu\n", c, plan.cutoff, plan.targets.size(),
                plan.cut_count(feeler::CutReason::BelowCutoff), plan.cut_count(feeler::CutReason::TooClose),
                plan.cut_count(feeler::CutReason::Unreachable));
    lesson::expect(plan.targets.size() <= previous_targets, "a higher confidence never adds targets");
    lesson::expect(std::abs(plan.cutoff - std::max(s.score_floor, s.alpha * c)) < 1e-6f, "cutoff = max(floor, a c)");
    previous_targets = plan.targets.size();
  }

  // The order: rightmost target first, then always the nearest one left, so the antenna sweeps the
  // object instead of jumping across it. Each tip goal sits 5 cm closer to the centroid than the
  // surface point, so the tip presses into the object rather than grazing its edge.
  const auto plan = planner.plan(face_A, 0.5f);
  std::printf("\nplan at c = 0.5, centroid (%.2f, %.2f, %.2f), in execution order:\n", plan.centroid_A.x(),
              plan.centroid_A.y(), plan.centroid_A.z());
  std::printf("  #  surface x, y    tip goal x, y    C     C_h   C_d   C_rho  pan deg tilt deg ext m\n");
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const auto& t = plan.targets[i];
    if (i == 12) std::printf("  ... %zu more\n", plan.targets.size() - 12);
    if (i >= 12) continue;
    std::printf(" %2zu  %5.2f %5.2f    %5.2f %5.2f    %.2f  %.2f  %.2f  %.2f   %6.1f %6.1f  %.3f\n", i,
                t.surface_point_A.x(), t.surface_point_A.y(), t.position_A.x(), t.position_A.y(), t.score,
                t.height_score, t.centroid_score, t.density_score, t.joints.pan_rad * 57.29578,
                t.joints.tilt_rad * 57.29578, t.joints.extension_m);
    const float to_centroid_m = (t.surface_point_A - plan.centroid_A).norm();  // closer ones land on it
    lesson::expect(std::abs((t.surface_point_A - t.position_A).norm() - std::min(s.shift_m, to_centroid_m)) < 1e-4f,
                   "goals shift 5 cm toward the centroid, never past it");
    lesson::expect(t.position_A.x() <= plan.targets.front().position_A.x(), "the first target is the rightmost");
  }
  lesson::expect(!plan.empty() && plan.approach.has_value(), "the plan starts with an approach move");
  std::printf("approach: stretch to %.3f m pointing at target 0 (paper Fig. 5)\n", plan.approach->extension_m);
  std::printf("\nWhat to look at: low, central, dense points score highest; targets are >= 5 cm apart;\n");
  std::printf("c = 0 and c = 0.5 give the same plan because the floor (0.5) is above alpha * c there.\n");
  std::printf("lesson 04 done\n");
}
