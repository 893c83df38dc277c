// Lesson 05: the scene gist and the change gate of paper II.G (rho = 0.03, paper III.D).
// Look at: the gist (voxels / points) of each frame as the robot drives on, and the frame where
// its difference from the reference first exceeds rho: there the robot stops and looks again.
#include <cmath>
#include <cstdio>

#include <feeler/gist.hpp>
#include <feeler/sim.hpp>

#include "lesson.hpp"

int main() {
  std::printf("Lesson 05: the gist gate\n\n");
  namespace sim = feeler::sim;

  // A quarter-resolution Kinect keeps the lesson fast; the gist is a ratio, so it needs no full frame.
  const sim::DepthCamera camera(
      {.width_px = 160, .height_px = 120, .fx_px = 131.25, .fy_px = 131.25, .cx_px = 79.5, .cy_px = 59.5});
  sim::World world;
  world.add(sim::make_ground());
  world.add({sim::Box{Eigen::Vector3d(0.0, -0.3, 3.0), Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0.3, 0.2)},
             sim::Material::Rigid});  // a low wall far ahead: part of the scene the robot accepted

  // The gist is cheap (one voxel pass) and needs no segmentation, so it can run on every frame while
  // the robot traverses; only a change in it costs a new description, recall and probe.
  feeler::GistMeter<float> meter;  // 1 cm voxels
  feeler::GistGate gate;           // rho = 0.03
  const std::size_t person_step = 6;
  for (std::size_t step = 0; step <= 9; ++step) {
    Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
    T_world_camera.translation() = Eigen::Vector3d(0.0, -0.3, 0.1 * double(step));  // 10 cm per step
    sim::World frame_world = world;
    if (step >= person_step) {  // someone steps in front of the robot, 1 m ahead
      frame_world.add({sim::Box{Eigen::Vector3d(0.1, -0.8, 0.1 * double(step) + 1.0), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(0.2, 0.8, 0.15)},
                       sim::Material::Rigid});
    }
    const feeler::Gist g = meter.measure(camera.render(frame_world, T_world_camera, 100 + step));
    if (step == 0) {
      gate.start(g, 0.0);  // the reference: the scene the robot decided to traverse
      std::printf("step  time s  voxels  points  gist    |gist - ref|  open\n");
      std::printf("  0     0.0  %6zu  %6zu  %.4f  (reference)\n", g.voxel_count, g.point_count, g.value);
      continue;
    }
    gate.update(g, 0.5 * double(step));
    const auto& s = gate.series().back();
    std::printf("%3zu   %5.1f  %6zu  %6zu  %.4f  %.4f %s    %s\n", step, s.time_s, g.voxel_count, g.point_count, s.gist,
                s.difference, s.exceeded ? "> rho" : "     ", s.open ? "OPEN" : "closed");
  }

  // The gate stays open once opened: the robot must call start() with a fresh reference after it
  // has reassessed the scene, so a changed scene is never silently accepted.
  lesson::expect(gate.open(), "the person changes the gist by more than rho");
  lesson::expect(gate.opened_at_evaluation() == person_step, "the gate opens on the frame the person appears");
  std::printf("\ngate opened at evaluation %zu (step %zu)\n", gate.opened_at_evaluation(), person_step);
  std::printf("What to look at: driving on changes the gist a little; a new object close by changes it a lot.\n");
  std::printf("lesson 05 done\n");
}
