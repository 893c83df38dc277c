// feeler_demo: the paper's field trial (section III) in simulation. Runs Table I, Fig. 7, Fig. 9,
// Table II, Fig. 10 and Table III over several seeds (each seed draws new object instances, approach
// angles and sensor noise), prints each as mean +- standard deviation beside the paper's numbers, and
// writes results.json and SVG figures; then, not in the paper, a robot moved to a new place. Usage: feeler_demo [--out
// DIR] [--seed N] [--seeds M] [--jobs J] [--quick] One header per experiment: each draws its per-seed results from the
// seed's shared SeedContext and reports them over the seeds. Everything is one translation unit, so the simulator and
// the agent compile once.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "calibration_accuracy.hpp"
#include "demo_options.hpp"
#include "descriptors_for_real_views.hpp"
#include "fig10_haptic_interactions.hpp"
#include "fig3_mission_loop.hpp"
#include "fig4_fig5_shrub_plan.hpp"
#include "fig7_leave_one_out.hpp"
#include "fig9_novel_objects.hpp"
#include "moved_to_new_place.hpp"
#include "report.hpp"
#include "seed_context.hpp"
#include "table1_probe_bands.hpp"
#include "table2_recall_from_set2.hpp"
#include "table3_gist_traversal.hpp"
#include "worker_pool.hpp"

using namespace field_trial;

namespace {

/// Every experiment's results for one seed.
struct SeedRun {
  std::uint64_t seed = 0;
  CalibrationSeed calibration;
  Table1Seed table1;
  Fig7Seed fig7;
  Fig9Seed fig9;
  Table2Seed table2;
  Fig10Seed fig10;
  Table3Seed table3;
  LoopSeed loop;  ///< the Fig. 3 loop on Table III's objects
  DescriptorSeed descriptors;
  Plan<float> shrub_plan;  ///< Fig. 4 and Fig. 5: data set 1's shrub (d) at confidence 0
  MovedSeed moved;         ///< moved to a new place (ours): a garden, then an orchard
};

SeedRun run_seed(const sim::DepthCamera& camera, const Sizes& sizes, std::uint64_t first_seed, int index) {
  SeedRun r;
  r.seed = first_seed + std::uint64_t(index);
  SeedContext c = make_seed_context(camera, sizes, r.seed);
  r.calibration = calibration_seed(c);
  r.table1 = table1_seed(c);
  r.fig7 = fig7_seed(c);
  r.fig9 = fig9_seed(c);
  r.table2 = table2_seed(c);
  r.fig10 = fig10_seed(c);
  r.table3 = table3_seed(c);
  r.loop = loop_seed(c);
  r.descriptors = descriptors_seed(c, first_seed, index < sizes.study_replicates ? index : -1);
  r.shrub_plan = shrub_plan_seed(c);
  r.moved = moved_seed(c);
  return r;
}

/// One experiment's results, in seed order.
template <class T>
std::vector<T> column(const std::vector<SeedRun>& runs, T SeedRun::*experiment) {
  std::vector<T> v;
  for (const SeedRun& r : runs) v.push_back(r.*experiment);
  return v;
}

/// What the agents of the run were built with, read back from agents built as the experiments build theirs.
template <class A>
Json agent_settings_json(const A& agent, const char* memory, const char* skip_note, const char* alpha_note) {
  const AgentSettings& s = agent.settings();
  const PlannerSettings<float>& p = agent.planner().settings();
  return Json::Object()
      .add("descriptor", Json::string(agent.descriptor().layout().id()))
      .add("memory", Json::string(memory))
      .add("k", Json::integer(long(agent.memory().settings().k)))
      .add("skip_confidence", Json::number(s.skip_confidence, 2))
      .add("skip_note", Json::string(skip_note))
      .add("max_novelty", Json::number(s.max_novelty, 2))
      .add("alpha", Json::number(p.alpha, 2))
      .add("alpha_note", Json::string(alpha_note))
      .add("score_floor", Json::number(p.score_floor, 2))
      .add("score_weights_height_centroid_density",
           Json::array({Json::number(p.weight_height, 2), Json::number(p.weight_centroid, 2),
                        Json::number(p.weight_density, 2)}))
      .json(4);
}

void report_settings(Report& rep) {
  std::vector<Json> seeds;
  for (std::uint64_t s : rep.seeds) seeds.push_back(Json::integer(long(s)));
  rep.results.add("seed", Json::integer(long(rep.opt.seed)));
  rep.results.add("seeds", Json::array(seeds));
  const Isometry3<float> T = sim::T_antenna_camera();  // the settings do not depend on the mount
  const sim::DepthCamera camera = trial_camera(rep.sizes);
  rep.results.add(
      "settings",
      Json::Object()
          .add("quick", Json::boolean(rep.opt.quick))
          .add("camera", Json::string(rep.sizes.half_vga ? "320x240, fx = fy = 262.5, at the robot's front face"
                                                         : "640x480, fx = fy = 525, at the robot's front face"))
          .add("camera_range_m", Json::array({Json::number(camera.settings().min_range_m, 2),
                                              Json::number(camera.settings().max_range_m, 2)}))
          .add("paper_agent",
               agent_settings_json(make_agent(T, kNeverSkip, kAlpha),
                                   "weighted L1, equal block weights (ours: the paper's are empirical and not given), "
                                   "similarity 1 - d",
                                   "above 1: never skips; every paper agent probes every encounter",
                                   "ours: the paper calls alpha empirical and gives no value"))
          .add("robot_agent",
               agent_settings_json(make_robot_agent(T), "scaled L1, exponential similarity (the library's Memory<>)",
                                   "the library's default for its calibrated confidence (ours)",
                                   "the library's default (ours)"))
          .add("voxel_leaf_m", Json::number(AgentSettings{}.leaf_size_m, 2))
          .add("rho", Json::number(GistGate::Settings{}.rho))
          .add("views_per_object", Json::integer(rep.sizes.views_per_object))
          .add("novel_encounters_each", Json::integer(rep.sizes.novel_encounters))
          .add("fig10_queries", Json::integer(rep.sizes.fig10_queries))
          .add("labels", Json::string("Fig. 7 and the descriptor study: hand-labelled (the truth); Fig. 9, Table II "
                                      "and Fig. 10: the labels the robot's probes gave"))
          .add("spread", Json::string("sample standard deviation over the seeds"))
          .json(2));
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse_options(argc, argv, opt)) return 2;
  const Sizes sizes = sizes_for(opt);
  std::filesystem::create_directories(opt.out);
  const int jobs = std::min(sizes.seeds, opt.jobs ? opt.jobs : std::max(1, int(std::thread::hardware_concurrency())));
  const auto t0 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "feeler_demo: %d seeds from %llu on %d thread%s\n", sizes.seeds,
               static_cast<unsigned long long>(opt.seed), jobs, jobs == 1 ? "" : "s");
  std::vector<SeedRun> runs;
  try {
    const sim::DepthCamera camera = trial_camera(sizes);
    runs = run_in_parallel<SeedRun>(
        sizes.seeds, jobs, [&](int i) { return run_seed(camera, sizes, opt.seed, i); },
        [&](int i, int done) {
          std::fprintf(stderr, "  seed %llu done (%d/%d)\n",
                       static_cast<unsigned long long>(opt.seed + std::uint64_t(i)), done, sizes.seeds);
        });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "feeler_demo: %s\n", e.what());
    return 1;
  }

  Json::Object results;
  std::vector<std::string> figures;
  const std::vector<std::uint64_t> seeds = column(runs, &SeedRun::seed);
  Report rep{opt, sizes, seeds, results, figures};
  report_settings(rep);
  report_calibration(rep, column(runs, &SeedRun::calibration));
  report_table1(rep, column(runs, &SeedRun::table1));
  report_fig7(rep, column(runs, &SeedRun::fig7));
  report_fig9(rep, column(runs, &SeedRun::fig9));
  report_table2(rep, column(runs, &SeedRun::table2));
  report_fig10(rep, column(runs, &SeedRun::fig10));
  report_table3(rep, column(runs, &SeedRun::table3));
  report_loop(rep, column(runs, &SeedRun::loop));
  report_descriptors(rep, column(runs, &SeedRun::descriptors));
  report_moved(rep, column(runs, &SeedRun::moved));
  write_plan_figures(rep, runs.front().shrub_plan);
  std::ofstream(opt.out + "/results.json") << results.json().text() << "\n";
  std::printf("\nwrote results.json");
  for (const std::string& f : figures) std::printf(", %s", f.c_str());
  std::printf(" to %s (%.1f s)\n", std::filesystem::absolute(opt.out).string().c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
