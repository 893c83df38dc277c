// Bindings of planner/ and antenna/kinematics (paper II.E-F: where to touch, joint targets) and gist/ (paper
// II.G: the scene gist and the change gate).
#include <feeler/antenna/kinematics.hpp>
#include <feeler/gist/gist_gate.hpp>
#include <feeler/gist/gist_meter.hpp>
#include <feeler/planner/haptic_planner.hpp>

#include "common.hpp"

namespace feeler::python {

namespace {

using PlanF = Plan<float>;

/// One column per target field, so a plan reads as arrays too.
template <class F>
py::array_t<float> target_column(const PlanF& p, F&& field) {
  std::vector<float> v;
  for (const auto& t : p.targets) v.push_back(field(t));
  return to_numpy(std::move(v));
}

template <class F>
py::array_t<float> target_points(const PlanF& p, F&& point) {
  std::vector<float> v;
  for (const auto& t : p.targets) {
    const Point3<float>& q = point(t);
    v.insert(v.end(), {q.x(), q.y(), q.z()});
  }
  return to_numpy(std::move(v), 3);
}

void bind_kinematics(py::module_& m) {
  py::class_<JointTarget>(m, "JointTarget", "A joint-space command for the antenna")
      .def(py::init([](double pan, double tilt, double ext) {
             return JointTarget{pan, tilt, ext};
           }),
           py::arg("pan_rad") = 0.0, py::arg("tilt_rad") = 0.0, py::arg("extension_m") = 0.0)
      .def_readwrite("pan_rad", &JointTarget::pan_rad)
      .def_readwrite("tilt_rad", &JointTarget::tilt_rad)
      .def_readwrite("extension_m", &JointTarget::extension_m)
      .def("__repr__", [](const JointTarget& t) {
        return "JointTarget(pan_rad=" + std::to_string(t.pan_rad) + ", tilt_rad=" + std::to_string(t.tilt_rad) +
               ", extension_m=" + std::to_string(t.extension_m) + ")";
      });
  py::enum_<Reach>(m, "Reach", "Why a point has no joint target")
      .value("Ok", Reach::Ok)
      .value("TooClose", Reach::TooClose)
      .value("TooFar", Reach::TooFar)
      .value("PanLimit", Reach::PanLimit)
      .value("TiltLimit", Reach::TiltLimit)
      .value("NonFinite", Reach::NonFinite);
  py::class_<IkResult>(m, "IkResult")
      .def_readonly("target", &IkResult::target)
      .def_readonly("reach", &IkResult::reach)
      .def("ok", &IkResult::ok);
  using KS = AntennaKinematics::Settings;
  py::class_<KS>(m, "AntennaKinematicsSettings", "Joint and reach limits (paper robot: 180 deg pan and tilt, 1 m)")
      .def(py::init<>())
      .def_readwrite("pan_min_rad", &KS::pan_min_rad)
      .def_readwrite("pan_max_rad", &KS::pan_max_rad)
      .def_readwrite("tilt_min_rad", &KS::tilt_min_rad)
      .def_readwrite("tilt_max_rad", &KS::tilt_max_rad)
      .def_readwrite("extension_min_m", &KS::extension_min_m)
      .def_readwrite("extension_max_m", &KS::extension_max_m);
  py::class_<AntennaKinematics>(m, "AntennaKinematics", "Pan-tilt-extension inverse and forward kinematics")
      .def(py::init<const KS&>(), py::arg("settings") = KS{})
      .def_property_readonly("settings", &AntennaKinematics::settings)
      .def_static("forward", [](const JointTarget& t) { return point_array<double>(AntennaKinematics::forward(t)); })
      .def(
          "inverse",
          [](const AntennaKinematics& k, const py::handle& p) { return k.inverse(to_point<double>(p, "inverse")); },
          py::arg("p_A"))
      .def("within_limits", &AntennaKinematics::within_limits);
}

void bind_haptic_planner(py::module_& m) {
  using PS = PlannerSettings<float>;
  py::class_<PS>(m, "PlannerSettings", "C = a C_h + b C_d + g C_rho, spacing, cutoff max(floor, alpha c), shift")
      .def(py::init<>())
      .def_readwrite("weight_height", &PS::weight_height)
      .def_readwrite("weight_centroid", &PS::weight_centroid)
      .def_readwrite("weight_density", &PS::weight_density)
      .def_readwrite("joint_height_m", &PS::joint_height_m)
      .def_readwrite("neighbor_radius_m", &PS::neighbor_radius_m)
      .def_readwrite("spacing_m", &PS::spacing_m)
      .def_readwrite("score_floor", &PS::score_floor)
      .def_readwrite("alpha", &PS::alpha)
      .def_readwrite("shift_m", &PS::shift_m);
  py::enum_<CutReason>(m, "CutReason")
      .value("BelowCutoff", CutReason::BelowCutoff)
      .value("TooClose", CutReason::TooClose)
      .value("Unreachable", CutReason::Unreachable)
      .value("SameTarget", CutReason::SameTarget);
  using PT = ProbeTarget<float>;
  py::class_<PT>(m, "ProbeTarget", "One probe target: the object point, the tip goal, its joints and scores")
      .def_readonly("index", &PT::index)
      .def_property_readonly("surface_point_A", [](const PT& t) { return point_array(t.surface_point_A); })
      .def_property_readonly("position_A", [](const PT& t) { return point_array(t.position_A); })
      .def_readonly("joints", &PT::joints)
      .def_readonly("score", &PT::score)
      .def_readonly("height_score", &PT::height_score)
      .def_readonly("centroid_score", &PT::centroid_score)
      .def_readonly("density_score", &PT::density_score);
  using CC = CutCandidate<float>;
  py::class_<CC>(m, "CutCandidate", "A point that is not a target, and why")
      .def_readonly("index", &CC::index)
      .def_property_readonly("point_A", [](const CC& c) { return point_array(c.point_A); })
      .def_readonly("score", &CC::score)
      .def_readonly("reason", &CC::reason)
      .def_readonly("reach", &CC::reach)
      .def_readonly("conflict", &CC::conflict);
  py::class_<PlanF>(m, "Plan", "The haptic plan (paper II.E-F); the *_A arrays are the targets' fields by column")
      .def_readonly("targets", &PlanF::targets, "in execution order: rightmost first, then nearest")
      .def_readonly("approach", &PlanF::approach, "Fig. 5: point at the first target, stretch to the furthest range")
      .def_readonly("cut", &PlanF::cut, "every finite point that is not a target, best score first")
      .def_property_readonly("centroid_A", [](const PlanF& p) { return point_array(p.centroid_A); })
      .def_readonly("confidence", &PlanF::confidence)
      .def_readonly("cutoff", &PlanF::cutoff)
      .def_readonly("points", &PlanF::points)
      .def("empty", &PlanF::empty)
      .def("cut_count", &PlanF::cut_count, py::arg("reason"))
      .def_property_readonly("target_indices",
                             [](const PlanF& p) {
                               std::vector<std::uint32_t> v;
                               for (const auto& t : p.targets) v.push_back(t.index);
                               return to_numpy(std::move(v));
                             })
      .def_property_readonly(
          "surface_points_A",
          [](const PlanF& p) { return target_points(p, [](const PT& t) { return t.surface_point_A; }); })
      .def_property_readonly("positions_A",
                             [](const PlanF& p) { return target_points(p, [](const PT& t) { return t.position_A; }); })
      .def_property_readonly(
          "joints",
          [](const PlanF& p) {
            std::vector<double> v;
            for (const auto& t : p.targets)
              v.insert(v.end(), {t.joints.pan_rad, t.joints.tilt_rad, t.joints.extension_m});
            return to_numpy(std::move(v), 3);
          },
          "float64 (T, 3): pan_rad, tilt_rad, extension_m per target")
      .def_property_readonly("scores",
                             [](const PlanF& p) { return target_column(p, [](const PT& t) { return t.score; }); })
      .def_property_readonly(
          "height_scores", [](const PlanF& p) { return target_column(p, [](const PT& t) { return t.height_score; }); })
      .def_property_readonly(
          "centroid_scores",
          [](const PlanF& p) { return target_column(p, [](const PT& t) { return t.centroid_score; }); })
      .def_property_readonly("density_scores", [](const PlanF& p) {
        return target_column(p, [](const PT& t) { return t.density_score; });
      });
  py::class_<HapticPlanner<float>>(m, "HapticPlanner", "Scores an object's points and picks the probe targets")
      .def(py::init<const PS&, const AntennaKinematics&>(), py::arg("settings") = PS{},
           py::arg("kinematics") = AntennaKinematics{})
      .def_property_readonly("settings", &HapticPlanner<float>::settings)
      .def_property_readonly("kinematics", &HapticPlanner<float>::kinematics)
      .def(
          "plan",
          [](const HapticPlanner<float>& planner, const py::handle& object_A, float confidence) {
            return with_float_cloud(object_A, "HapticPlanner.plan", [&](const StridedView<float>& view) {
              py::gil_scoped_release release;
              return planner.plan(view, confidence);
            });
          },
          py::arg("object_A"), py::arg("confidence"),
          "The plan for an object's float32 points in the antenna frame A, for a recall of `confidence`");
}

void bind_gist(py::module_& m) {
  py::class_<Gist>(m, "Gist", "voxels / points of a whole frame (paper II.G)")
      .def_readonly("value", &Gist::value)
      .def_readonly("voxel_count", &Gist::voxel_count)
      .def_readonly("point_count", &Gist::point_count)
      .def_readonly("points", &Gist::points);
  py::class_<GistMeter<float>>(m, "GistMeter", "Measures the gist of successive frames")
      .def(py::init([](float leaf) { return GistMeter<float>({.leaf_size_m = leaf}); }), py::arg("leaf_size_m") = 0.01f)
      .def_property_readonly("leaf_size_m", [](const GistMeter<float>& g) { return g.settings().leaf_size_m; })
      .def(
          "measure",
          [](GistMeter<float>& meter, const py::handle& frame) {
            return with_float_cloud(frame, "GistMeter.measure", [&](const StridedView<float>& view) {
              py::gil_scoped_release release;
              return meter.measure(view);
            });
          },
          py::arg("frame"), "The gist of a whole float32 frame");
  using GS = GistGate::Settings;
  py::class_<GistGate::Sample>(m, "GistSample", "One entry of the gate's series (the paper's Table III)")
      .def_readonly("time_s", &GistGate::Sample::time_s)
      .def_readonly("gist", &GistGate::Sample::gist)
      .def_readonly("difference", &GistGate::Sample::difference)
      .def_readonly("evaluated", &GistGate::Sample::evaluated)
      .def_readonly("exceeded", &GistGate::Sample::exceeded)
      .def_readonly("open", &GistGate::Sample::open);
  py::class_<GistGate>(m, "GistGate", "Opens once |gist - reference| > rho (paper III.D: 0.03)")
      .def(py::init([](double rho, std::size_t consecutive_frames, double min_interval_s) {
             return GistGate(GS{rho, consecutive_frames, min_interval_s});
           }),
           py::arg("rho") = 0.03, py::arg("consecutive_frames") = 1, py::arg("min_interval_s") = 0.0)
      .def("start", py::overload_cast<const Gist&, double>(&GistGate::start), py::arg("reference"),
           py::arg("time_s") = 0.0)
      .def("start", py::overload_cast<double, double>(&GistGate::start), py::arg("reference"), py::arg("time_s") = 0.0)
      .def("update", py::overload_cast<const Gist&, double>(&GistGate::update), py::arg("gist"),
           py::arg("time_s") = 0.0)
      .def("update", py::overload_cast<double, double>(&GistGate::update), py::arg("gist"), py::arg("time_s") = 0.0)
      .def_property_readonly("started", &GistGate::started)
      .def_property_readonly("open", &GistGate::open)
      .def_property_readonly("reference", &GistGate::reference)
      .def_property_readonly("opened_at_evaluation", &GistGate::opened_at_evaluation)
      .def_property_readonly("evaluations", &GistGate::evaluations)
      .def_property_readonly("series", &GistGate::series);
}

}  // namespace

void bind_planner(py::module_& m) {
  bind_kinematics(m);
  bind_haptic_planner(m);
  bind_gist(m);
}

}  // namespace feeler::python
