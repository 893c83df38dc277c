// Simulator cost: one 640x480 depth frame per scene kind (ray casting, then the sensor model),
// plus an antenna probe and a robot step. A demo renders a few hundred frames.
#include <benchmark/benchmark.h>

#include <feeler/sim.hpp>

namespace {

using feeler::sim::ObjectKind;

void per_pixel(benchmark::State& state, std::size_t pixels) {
  state.counters["ns_per_pixel"] = benchmark::Counter(static_cast<double>(pixels) * state.iterations(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_render_frame(benchmark::State& state) {
  const auto kind = static_cast<ObjectKind>(state.range(0));
  const feeler::sim::Scene scene = feeler::sim::make_scene(kind, 1);
  const feeler::sim::DepthCamera camera;
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(camera.render(scene.world, scene.T_world_camera, ++seed));
  state.SetLabel(std::string(to_string(kind)) + ", " + std::to_string(scene.world.bodies.size()) + " bodies");
  per_pixel(state, camera.pixel_count());
}
BENCHMARK(BM_render_frame)
    ->DenseRange(0, static_cast<int>(feeler::sim::kAllObjectKinds.size()) - 1)
    ->Unit(benchmark::kMillisecond);

void BM_ray_cast_only(benchmark::State& state) {
  const feeler::sim::Scene scene = feeler::sim::make_scene(ObjectKind::Shrub, 1);
  const feeler::sim::DepthCamera camera;
  for (auto _ : state) benchmark::DoNotOptimize(camera.render_ideal_depth(scene.world, scene.T_world_camera));
  per_pixel(state, camera.pixel_count());
}
BENCHMARK(BM_ray_cast_only)->Unit(benchmark::kMillisecond);

void BM_sensor_model_only(benchmark::State& state) {
  const feeler::sim::Scene scene = feeler::sim::make_scene(ObjectKind::Shrub, 1);
  const feeler::sim::DepthCamera camera;
  const auto ideal = camera.render_ideal_depth(scene.world, scene.T_world_camera);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(camera.sense(ideal, ++seed));
  per_pixel(state, camera.pixel_count());
}
BENCHMARK(BM_sensor_model_only)->Unit(benchmark::kMillisecond);

void BM_antenna_probe(benchmark::State& state) {
  const feeler::sim::Scene scene = feeler::sim::make_scene(ObjectKind::BigPlant, 1);
  feeler::sim::SimAntenna antenna(scene.world, scene.T_world_camera);
  for (auto _ : state) benchmark::DoNotOptimize(antenna.move_to({0.05, 0.1, 0.95}));
}
BENCHMARK(BM_antenna_probe);

void BM_robot_step(benchmark::State& state) {
  // Flimsy canes are dense-bendable: every cane in the swept volume is tested with the contact rays.
  const feeler::sim::Scene scene = feeler::sim::make_scene(ObjectKind::FlimsyCanes, 1);
  for (auto _ : state) {
    feeler::sim::SimRobot robot(scene.world);
    benchmark::DoNotOptimize(robot.step(1.0));
  }
}
BENCHMARK(BM_robot_step)->Unit(benchmark::kMicrosecond);

void BM_make_scene(benchmark::State& state) {
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(feeler::sim::make_scene(ObjectKind::Shrub, ++seed));
}
BENCHMARK(BM_make_scene)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
