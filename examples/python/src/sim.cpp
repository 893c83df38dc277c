// Bindings of sim/ (paper III): the encounters (scenes), the Kinect-like depth camera, the simulated antenna
// that probes a plan, and the simulated robot's mount and planner settings. A submodule: feeler.sim.
#include <feeler/antenna/executor.hpp>
#include <feeler/sim/agent_setup.hpp>
#include <feeler/sim/antenna.hpp>
#include <feeler/sim/depth_camera.hpp>
#include <feeler/sim/lidar.hpp>
#include <feeler/sim/scene.hpp>

#include "common.hpp"

namespace feeler::python {

namespace {

py::array_t<double> matrix_array(const Eigen::Matrix4d& M) {
  py::array_t<double> out({4, 4});
  auto r = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 4; ++i)
    for (py::ssize_t j = 0; j < 4; ++j) r(i, j) = M(i, j);
  return out;
}

Eigen::Isometry3d isometry(const py::handle& obj, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) value_error(std::string(what) + ": expected 4 x 4");
  Eigen::Isometry3d T;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) T.matrix()(i, j) = a.at(i, j);
  return T;
}

Eigen::Isometry3d pose_or(const sim::Scene& scene, const py::object& pose) {
  return pose.is_none() ? scene.T_world_camera : isometry(pose, "T_world_camera");
}

sim::DepthCamera::Settings camera_settings(const py::kwargs& kw) {
  sim::DepthCamera::Settings s;
  for (const auto& [key, value] : kw) {
    const std::string k = py::str(key);
    if (k == "width_px")
      s.width_px = value.cast<int>();
    else if (k == "height_px")
      s.height_px = value.cast<int>();
    else if (k == "fx_px")
      s.fx_px = value.cast<double>();
    else if (k == "fy_px")
      s.fy_px = value.cast<double>();
    else if (k == "cx_px")
      s.cx_px = value.cast<double>();
    else if (k == "cy_px")
      s.cy_px = value.cast<double>();
    else if (k == "min_range_m")
      s.min_range_m = value.cast<double>();
    else if (k == "max_range_m")
      s.max_range_m = value.cast<double>();
    else if (k == "noise_base_m")
      s.noise_base_m = value.cast<double>();
    else if (k == "noise_quadratic_per_m")
      s.noise_quadratic_per_m = value.cast<double>();
    else if (k == "disparity_step_px")
      s.disparity_step_px = value.cast<double>();
    else if (k == "edge_drop_probability")
      s.edge_drop_probability = value.cast<double>();
    else if (k == "blob_fraction")
      s.blob_fraction = value.cast<double>();
    else
      value_error("sim.DepthCamera: unknown or unbound setting '" + k + "'");
  }
  return s;
}

/// Runs a plan with the simulated antenna in the scene's world: the probe of paper II.F.
ProbeResult probe(const sim::Scene& scene, const Plan<float>& plan, const py::object& pose) {
  const Eigen::Isometry3d T_world_camera = pose_or(scene, pose);
  py::gil_scoped_release release;
  sim::SimAntenna antenna(scene.world, T_world_camera);
  std::vector<JointTarget> targets;
  for (const auto& t : plan.targets) targets.push_back(t.joints);
  const PlanExecutor<> executor({}, antenna.kinematics());
  return executor.execute(antenna, std::span<const JointTarget>(targets), plan.approach);
}

sim::LidarSettings lidar_settings(const std::string& model, const py::kwargs& kw) {
  sim::LidarSettings s = model == "VLP-16"    ? sim::LidarSettings::vlp16()
                         : model == "HDL-64E" ? sim::LidarSettings::hdl64e()
                         : model == "OS1-64"  ? sim::LidarSettings::os1_64()
                         : model == "custom"  ? sim::LidarSettings{}
                                              : (value_error("sim.SpinningLidar: model must be 'VLP-16', 'HDL-64E', "
                                                              "'OS1-64' or 'custom', got '" +
                                                             model + "'"),
                                                sim::LidarSettings{});
  for (const auto& [key, value] : kw) {
    const std::string k = py::str(key);
    if (k == "elevations_deg")
      s.elevations_deg = value.cast<std::vector<double>>();
    else if (k == "azimuth_step_deg")
      s.azimuth_step_deg = value.cast<double>();
    else if (k == "azimuth_min_deg")
      s.azimuth_min_deg = value.cast<double>();
    else if (k == "azimuth_max_deg")
      s.azimuth_max_deg = value.cast<double>();
    else if (k == "min_range_m")
      s.min_range_m = value.cast<double>();
    else if (k == "max_range_m")
      s.max_range_m = value.cast<double>();
    else if (k == "range_noise_m")
      s.range_noise_m = value.cast<double>();
    else if (k == "dropout")
      s.dropout = value.cast<double>();
    else if (k == "mounting_height_m")
      s.mounting_height_m = value.cast<double>();
    else
      value_error("sim.SpinningLidar: unknown setting '" + k + "'");
  }
  return s;
}

/// A sweep as one (N, 4) float32 array: x, y, z and the ring, the layout a LiDAR driver delivers.
py::array_t<float> lidar_rows(const sim::LidarScan& scan) {
  std::vector<float> rows;
  rows.reserve(4 * scan.points.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Point3<float>& p = scan.points[i];
    rows.insert(rows.end(), {p.x(), p.y(), p.z(), static_cast<float>(scan.ring[i])});
  }
  return to_numpy(std::move(rows), 4);
}

}  // namespace

void bind_sim(py::module_& parent) {
  py::module_ m = parent.def_submodule("sim", "The simulator of the paper's experiments (III)");

  py::enum_<sim::ObjectKind> kinds(m, "ObjectKind", "The paper's objects (Figs. 6, 8, 11) and the kinds beyond them");
  for (sim::ObjectKind k : sim::kAllObjectKinds) {
    // Enum names as in C++: the to_string text would not be an identifier.
    static const char* names[] = {"Wall",
                                  "Rock",
                                  "BigPlant",
                                  "Shrub",
                                  "SmallShrub",
                                  "TallPlants",
                                  "TallPlant",
                                  "VerticalLogs",
                                  "HorizontalLogs",
                                  "NovelTraversable",
                                  "NovelNonTraversable",
                                  "ShrubPatch",
                                  "FlimsyCanes",
                                  "Twigs",
                                  "Fence",
                                  "CarBody",
                                  "Pole",
                                  "Trunk",
                                  "Hedge",
                                  "GrassPatch",
                                  "FoliageEdge",
                                  "FoliageOverTrunk",
                                  "MeshFence",
                                  "ClippedHedge"};
    static_assert(std::size(names) == sim::kAllObjectKinds.size());
    kinds.value(names[static_cast<std::size_t>(k)], k);
  }
  auto kind_list = [](auto const& arr) { return std::vector<sim::ObjectKind>(arr.begin(), arr.end()); };
  m.attr("DATA_SET_1") = kind_list(sim::kDataSet1);
  m.attr("DATA_SET_2") = kind_list(sim::kDataSet2);
  m.attr("CHANGE_DETECTION") = kind_list(sim::kChangeDetection);
  m.attr("EXTRA_KINDS") = kind_list(sim::kExtraKinds);
  m.attr("ALL_OBJECT_KINDS") = kind_list(sim::kAllObjectKinds);
  m.def("is_traversable", &sim::is_traversable, py::arg("kind"), "Ground truth of a kind");
  m.def(
      "kind_name", [](sim::ObjectKind k) { return std::string(sim::to_string(k)); }, py::arg("kind"));
  py::enum_<sim::Backdrop>(m, "Backdrop").value("Open", sim::Backdrop::Open).value("Wall", sim::Backdrop::Wall);

  py::class_<sim::World>(m, "World", "The bodies a camera sees and an antenna touches (opaque)")
      .def_property_readonly("body_count", [](const sim::World& w) { return w.bodies.size(); });
  py::class_<sim::SimObject>(m, "SimObject", "The object alone: ground truth")
      .def_readonly("kind", &sim::SimObject::kind)
      .def_readonly("seed", &sim::SimObject::seed)
      .def_readonly("traversable", &sim::SimObject::traversable)
      .def_property_readonly("bounds", [](const sim::SimObject& o) {
        const auto b = o.bounds();
        return py::make_tuple(point_array<double>(b.min), point_array<double>(b.max));
      });
  py::class_<sim::Scene>(m, "Scene", "One encounter: the world, the object, the robot's starting camera pose")
      .def_readonly("world", &sim::Scene::world)
      .def_readonly("object", &sim::Scene::object)
      .def_property_readonly("T_world_camera",
                             [](const sim::Scene& s) { return matrix_array(s.T_world_camera.matrix()); });
  m.def(
      "make_scene",
      [](sim::ObjectKind kind, std::uint64_t seed, sim::Backdrop backdrop) {
        return sim::make_scene(kind, seed, backdrop);
      },
      py::arg("kind"), py::arg("seed"), py::arg("backdrop") = sim::Backdrop::Open,
      "The encounter `seed` with an object of `kind` (the same arguments give the same scene)");
  m.def(
      "make_scene_view",
      [](sim::ObjectKind kind, std::uint64_t seed, std::uint64_t view, sim::Backdrop backdrop) {
        return sim::make_scene_view(kind, seed, view, backdrop);
      },
      py::arg("kind"), py::arg("seed"), py::arg("view"), py::arg("backdrop") = sim::Backdrop::Open,
      "Another view of instance `seed` (views of one instance form a leave-one-out group)");

  py::class_<sim::DepthCamera>(m, "DepthCamera",
                               "Kinect-like 640 x 480 depth camera; keyword arguments override its Settings")
      .def(py::init([](const py::kwargs& kw) { return sim::DepthCamera(camera_settings(kw)); }))
      .def_property_readonly("width_px", [](const sim::DepthCamera& c) { return c.settings().width_px; })
      .def_property_readonly("height_px", [](const sim::DepthCamera& c) { return c.settings().height_px; })
      .def(
          "render",
          [](const sim::DepthCamera& camera, const sim::Scene& scene, std::uint64_t seed, const py::object& pose) {
            const Eigen::Isometry3d T = pose_or(scene, pose);
            Cloud<float> frame;
            {
              py::gil_scoped_release release;
              frame = camera.render(scene.world, T, seed);
            }
            return to_numpy(std::move(frame));
          },
          py::arg("scene"), py::arg("seed"), py::arg("T_world_camera") = py::none(),
          "One frame: float32 (height * width, 3) in the camera frame, row-major pixels, NaN where invalid");

  py::class_<sim::SpinningLidar>(m, "SpinningLidar",
                                 "A spinning LiDAR (model 'VLP-16', 'HDL-64E', 'OS1-64' or 'custom'); keyword "
                                 "arguments override its LidarSettings fields")
      .def(py::init([](const std::string& model, const py::kwargs& kw) {
             return sim::SpinningLidar(lidar_settings(model, kw));
           }),
           py::arg("model") = "VLP-16")
      .def_property_readonly("model", [](const sim::SpinningLidar& l) { return l.settings().model; })
      .def_property_readonly("elevations_deg", [](const sim::SpinningLidar& l) { return l.settings().elevations_deg; })
      .def(
          "scan",
          [](const sim::SpinningLidar& lidar, const sim::Scene& scene, const py::handle& T_world_sensor,
             std::uint64_t seed) {
            const Eigen::Isometry3d T = isometry(T_world_sensor, "T_world_sensor");
            sim::LidarScan scan;
            {
              py::gil_scoped_release release;
              scan = lidar.scan(scene.world, T, seed);
            }
            return lidar_rows(scan);
          },
          py::arg("scene"), py::arg("T_world_sensor"), py::arg("seed"),
          "One sweep: float32 (N, 4) rows of x, y, z (sensor frame, camera convention) and ring index");
  m.def(
      "lidar_pose",
      [](double height_m, double x_m, double z_m, double yaw_rad) {
        return matrix_array(sim::lidar_pose(height_m, x_m, z_m, yaw_rad).matrix());
      },
      py::arg("height_m"), py::arg("x_m") = 0.0, py::arg("z_m") = 0.0, py::arg("yaw_rad") = 0.0,
      "T_world_sensor of a level sensor height_m above the ground at (x, z), turned yaw_rad to the right");

  py::enum_<ProbeOutcome>(m, "ProbeOutcome")
      .value("Traversable", ProbeOutcome::Traversable)
      .value("NotTraversable", ProbeOutcome::NotTraversable)
      .value("Fault", ProbeOutcome::Fault)
      .value("Timeout", ProbeOutcome::Timeout)
      .value("NothingToProbe", ProbeOutcome::NothingToProbe);
  py::enum_<MoveStatus>(m, "MoveStatus")
      .value("Reached", MoveStatus::Reached)
      .value("Blocked", MoveStatus::Blocked)
      .value("Fault", MoveStatus::Fault);
  py::class_<ProbeStep>(m, "ProbeStep", "One move of a probe and the driver's answer")
      .def_property_readonly("is_approach", [](const ProbeStep& s) { return s.kind == ProbeStep::Kind::Approach; })
      .def_property_readonly("target",
                             [](const ProbeStep& s) -> py::object {
                               return s.target == kNoStep ? py::object(py::none()) : py::cast(s.target);
                             })
      .def_readonly("command", &ProbeStep::command)
      .def_property_readonly("status", [](const ProbeStep& s) { return s.result.status; })
      .def_property_readonly("blocked_at_extension_m",
                             [](const ProbeStep& s) { return s.result.blocked_at_extension_m; });
  py::class_<ProbeResult>(m, "ProbeResult", "What running a plan gave (paper II.F)")
      .def_readonly("outcome", &ProbeResult::outcome)
      .def_readonly("label", &ProbeResult::label, "Traversable / NotTraversable, or None: no evidence")
      .def_readonly("trace", &ProbeResult::trace)
      .def_property_readonly("final_step",
                             [](const ProbeResult& r) -> py::object {
                               return r.final_step == kNoStep ? py::object(py::none()) : py::cast(r.final_step);
                             })
      .def_readonly("message", &ProbeResult::message)
      .def("labelled", &ProbeResult::labelled);
  m.def("probe", &probe, py::arg("scene"), py::arg("plan"), py::arg("T_world_camera") = py::none(),
        "Runs the plan's approach and targets with the simulated antenna in the scene's world");

  // The simulated robot: where its antenna sits and how high its joint is.
  m.def(
      "T_antenna_camera", [] { return matrix_array(sim::T_antenna_camera().matrix().cast<double>()); },
      "p_A = T_antenna_camera p_C for the simulated antenna's mount (4 x 4)");
  m.def("planner_settings", &sim::planner_settings, py::arg("alpha") = PlannerSettings<float>{}.alpha,
        "The planner settings of the simulated robot (its joint height)");
  m.def("haptic_planner", &sim::haptic_planner, py::arg("alpha") = PlannerSettings<float>{}.alpha);
  m.attr("CAMERA_HEIGHT_M") = sim::SceneSettings{}.camera_height_m;
}

}  // namespace feeler::python
