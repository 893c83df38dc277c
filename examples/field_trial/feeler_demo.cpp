// feeler_demo: the paper's field trial (section III) in simulation. Runs Table I, Fig. 7, Fig. 9,
// Table II, Fig. 10 and Table III over several seeds (each seed draws new object instances, approach
// angles and sensor noise), prints each as mean +- standard deviation beside the paper's numbers, and
// writes results.json and SVG figures. Usage: feeler_demo [--out DIR] [--seed N] [--seeds M] [--jobs J] [--quick]
// One header per experiment: each draws its per-seed results from the seed's shared SeedContext and reports
// them over the seeds. Everything is one translation unit, so the simulator and the agent compile once.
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
  return r;
}

/// One experiment's results, in seed order.
template <class T>
std::vector<T> column(const std::vector<SeedRun>& runs, T SeedRun::*experiment) {
  std::vector<T> v;
  for (const SeedRun& r : runs) v.push_back(r.*experiment);
  return v;
}

void report_settings(Report& rep) {
  std::vector<Json> seeds;
  for (std::uint64_t s : rep.seeds) seeds.push_back(Json::integer(long(s)));
  rep.results.add("seed", Json::integer(long(rep.opt.seed)));
  rep.results.add("seeds", Json::array(seeds));
  rep.results.add(
      "settings",
      Json::Object()
          .add("quick", Json::boolean(rep.opt.quick))
          .add("camera", Json::string(rep.sizes.half_vga ? "320x240, fx = fy = 262.5, at the robot's front face"
                                                         : "640x480, fx = fy = 525, at the robot's front face"))
          .add("skip_confidence", Json::number(kSkip))
          .add("alpha", Json::number(kAlpha))
          .add("voxel_leaf_m", Json::number(0.01))
          .add("descriptor", Json::string("line histogram 16 x 14, 56 floats"))
          .add("metric", Json::string("weighted L1, equal weights"))
          .add("rho", Json::number(GistGate::Settings{}.rho))
          .add("views_per_object", Json::integer(rep.sizes.views_per_object))
          .add("novel_encounters_each", Json::integer(rep.sizes.novel_encounters))
          .add("fig10_queries", Json::integer(rep.sizes.fig10_queries))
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
  write_plan_figures(rep, runs.front().shrub_plan);
  std::ofstream(opt.out + "/results.json") << results.json().text() << "\n";
  std::printf("\nwrote results.json");
  for (const std::string& f : figures) std::printf(", %s", f.c_str());
  std::printf(" to %s (%.1f s)\n", std::filesystem::absolute(opt.out).string().c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
