// Bindings of agent/ (paper Fig. 3): the default Agent (recommended descriptor, a Memory or a PersistentMemory
// journal, the haptic planner, the plan executor, the gist gate) and the MissionRunner, whose antenna, base,
// camera and clock are Python objects (adapters.hpp). Its own translation unit: the agent's templates are the
// module's heaviest, and compile beside the others.
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>

#include <feeler/agent/agent.hpp>
#include <feeler/agent/mission.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <feeler/sim/agent_setup.hpp>
#include <feeler/sim/mission_rig.hpp>

#include "adapters.hpp"
#include "common.hpp"

namespace feeler::python {

namespace {

using MemoryAgent = Agent<>;
using JournalAgent = Agent<RecommendedDescriptor, PersistentMemory<>>;
using Runner = MissionRunner<PyClock>;

py::array_t<double> matrix4(const Eigen::Matrix4f& M) {
  py::array_t<double> out({4, 4});
  auto r = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 4; ++i)
    for (py::ssize_t j = 0; j < 4; ++j) r(i, j) = M(i, j);
  return out;
}

Isometry3<float> isometry4(const py::handle& obj, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    value_error(std::string(what) + ": expected a 4 x 4 matrix, got " + described(obj));
  Isometry3<float> T;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) T.matrix()(i, j) = float(a.at(i, j));
  return T;
}

/// The default Agent over a Memory or a PersistentMemory. Its calls run with the GIL released under a lock, so
/// two threads take turns; a call from inside one of its own callbacks (a move_to that calls assess) raises
/// RuntimeError instead of deadlocking.
class PyAgent {
 public:
  explicit PyAgent(MemoryAgent&& a) : agent_(std::move(a)) {}
  explicit PyAgent(JournalAgent&& a) : agent_(std::move(a)), persistent_(true) {}

  /// f(agent) with the GIL released and the agent's lock held.
  template <class F>
  auto run(const char* what, F&& f) {
    not_inside(what);
    py::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    owner_.store(std::this_thread::get_id());
    struct Reset {
      std::atomic<std::thread::id>& o;
      ~Reset() { o.store(std::thread::id{}); }
    } reset{owner_};
    return std::visit([&](auto& a) { return f(a); }, open_one(what));
  }
  /// f(agent) with the GIL held (quick reads and calls that make Python objects).
  template <class F>
  auto peek(const char* what, F&& f) {
    not_inside(what);
    py::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    const auto& agent = open_one(what);
    py::gil_scoped_acquire gil;
    return std::visit([&](const auto& a) { return f(a); }, agent);
  }
  bool persistent() const { return persistent_; }
  /// Drops the agent after the call in flight; a journal is synced and closed (its writer lock released).
  void close() {
    not_inside("close");
    py::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    agent_.reset();
  }
  bool closed() {
    py::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    return !agent_;
  }

 private:
  void not_inside(const char* what) const {
    if (owner_.load() == std::this_thread::get_id())
      throw std::runtime_error(std::string("Agent.") + what +
                               ": called from inside the agent's own call (a driver, base, camera or clock callback)");
  }
  std::variant<MemoryAgent, JournalAgent>& open_one(const char* what) {
    if (!agent_) throw py::value_error(std::string("Agent.") + what + ": the agent is closed");
    return *agent_;
  }
  std::optional<std::variant<MemoryAgent, JournalAgent>> agent_;
  bool persistent_ = false;
  std::mutex mutex_;
  std::atomic<std::thread::id> owner_{};
};

std::unique_ptr<PyAgent> make_agent(const AgentSettings& s, const HapticPlanner<float>& planner, const GistGate& gate,
                                    const std::optional<std::string>& journal, const std::string& origin) {
  const RecommendedDescriptor descriptor;
  if (!journal)
    return std::make_unique<PyAgent>(
        MemoryAgent(s, descriptor, Memory<>(descriptor.layout()), planner, PlanExecutor<>{}, gate));
  PersistentMemory<>::Settings ps;
  ps.memory.layout = descriptor.layout();
  ps.origin = origin;
  py::gil_scoped_release release;
  return std::make_unique<PyAgent>(
      JournalAgent(s, descriptor, PersistentMemory<>::open(*journal, ps), planner, PlanExecutor<>{}, gate));
}

/// Settings from keyword arguments: the defaults, then each named field set through its Python property, so an
/// unknown name is refused in words and a value of the wrong type as pybind11 refuses it.
template <class SettingsT>
SettingsT from_kwargs(const py::kwargs& kw) {
  py::object self = py::cast(SettingsT{});
  for (const auto& [key, value] : kw) {
    if (!py::hasattr(self, key))
      value_error(std::string(py::str(py::type::handle_of(self).attr("__name__"))) + ": no setting '" +
                  std::string(py::str(key)) + "'");
    self.attr(key) = value;
  }
  return self.cast<SettingsT>();
}

void bind_settings(py::module_& m) {
  py::class_<AgentSettings>(m, "AgentSettings",
                            "The agent's geometry and acting rule (C++ AgentSettings; keyword arguments set fields)")
      .def(py::init(&from_kwargs<AgentSettings>))
      .def_readwrite("skip_confidence", &AgentSettings::skip_confidence)
      .def_readwrite("max_novelty", &AgentSettings::max_novelty)
      .def_readwrite("exploration_seed", &AgentSettings::exploration_seed)
      .def_readwrite("reach_m", &AgentSettings::reach_m)
      .def_readwrite("ground_y_m", &AgentSettings::ground_y_m)
      .def_readwrite("ground_clearance_m", &AgentSettings::ground_clearance_m)
      .def_readwrite("estimate_ground", &AgentSettings::estimate_ground)
      .def_readwrite("leaf_size_m", &AgentSettings::leaf_size_m)
      .def_readwrite("min_object_voxels", &AgentSettings::min_object_voxels)
      .def_property(
          "threads", [](const AgentSettings& s) { return s.execution.count; },
          [](AgentSettings& s, std::size_t n) { s.execution = Threads{n}; },
          "threads for the frame pass, the descriptor and the planner (C++ AgentSettings::execution; the "
          "decisions are the same for every count)")
      .def_property(
          "T_antenna_camera", [](const AgentSettings& s) { return matrix4(s.T_antenna_camera.matrix()); },
          [](AgentSettings& s, const py::handle& T) { s.T_antenna_camera = isometry4(T, "T_antenna_camera"); },
          "p_A = T_antenna_camera p_C (4 x 4)");

  py::class_<MissionSettings>(m, "MissionSettings", "The mission runner's steps and limits (keyword arguments)")
      .def(py::init(&from_kwargs<MissionSettings>))
      .def_readwrite("step_m", &MissionSettings::step_m)
      .def_readwrite("goal_m", &MissionSettings::goal_m)
      .def_readwrite("max_steps", &MissionSettings::max_steps)
      .def_readwrite("max_reassessments", &MissionSettings::max_reassessments)
      .def_readwrite("approach_first", &MissionSettings::approach_first)
      .def_readwrite("camera_behind_front_m", &MissionSettings::camera_behind_front_m);
}

void bind_results(py::module_& m) {
  py::class_<MoveResult>(m, "MoveResult", "What a move_to answers: reached, blocked (the haptic cue) or fault")
      .def_static("reached", &MoveResult::reached)
      .def_static("blocked", &MoveResult::blocked, py::arg("extension_m"), py::arg("fraction") = 1.0,
                  py::arg("joints") = std::nullopt)
      .def_static("fault", &MoveResult::fault, py::arg("message"))
      .def_readonly("status", &MoveResult::status)
      .def_readonly("blocked_at_extension_m", &MoveResult::blocked_at_extension_m)
      .def_readonly("contact_fraction", &MoveResult::contact_fraction)
      .def_readonly("message", &MoveResult::message)
      .def("__repr__", [](const MoveResult& r) { return std::string("MoveResult(") + to_string(r.status) + ")"; });
  py::class_<BaseMotion>(m, "BaseMotion", "One drive command's outcome: commanded and independently measured metres")
      .def(py::init([](double c, double me) {
             return BaseMotion{c, me};
           }),
           py::arg("commanded_m"), py::arg("measured_m"))
      .def_readonly("commanded_m", &BaseMotion::commanded_m)
      .def_readonly("measured_m", &BaseMotion::measured_m);

  py::enum_<Action>(m, "Action")
      .value("NoObject", Action::NoObject)
      .value("FromMemory", Action::FromMemory)
      .value("Probed", Action::Probed)
      .value("Undecided", Action::Undecided);
  py::class_<StageTimes>(m, "StageTimes", "Wall-clock seconds per stage")
      .def_readonly("perceive_s", &StageTimes::perceive_s)
      .def_readonly("describe_s", &StageTimes::describe_s)
      .def_readonly("recall_s", &StageTimes::recall_s)
      .def_readonly("plan_s", &StageTimes::plan_s)
      .def_readonly("execute_s", &StageTimes::execute_s)
      .def_readonly("learn_s", &StageTimes::learn_s)
      .def_readonly("total_s", &StageTimes::total_s);
  using D = Decision<float>;
  py::class_<D>(m, "Decision", "What the agent decided about the object ahead and why (paper Fig. 3)")
      .def_readonly("action", &D::action)
      .def_readonly("label", &D::label)
      .def_readonly("reason", &D::reason)
      .def_readonly("frame", &D::frame)
      .def_readonly("voxels", &D::voxels)
      .def_readonly("nearest_m", &D::nearest_m)
      .def_readonly("gist", &D::gist)
      .def_property_readonly("scene_verified", [](const D& d) { return d.scene.verified; })
      .def_property_readonly("scene_ground", [](const D& d) { return std::string(to_string(d.scene.ground)); })
      .def_property_readonly("scene_reason", [](const D& d) { return d.scene.reason; })
      .def_property_readonly("descriptor", [](const D& d) { return to_numpy(std::vector<float>(d.descriptor)); })
      .def_readonly("recall", &D::recall)
      .def_property_readonly("reliability_reason", [](const D& d) { return d.reliability.reason; })
      .def_readonly("plan", &D::plan)
      .def_readonly("probe", &D::probe)
      .def_readonly("learned", &D::learned)
      .def_readonly("learn_error", &D::learn_error)
      .def_readonly("times", &D::times)
      .def_property_readonly("probes", &D::probes, "antenna moves made")
      .def("__repr__", [](const D& d) {
        return std::string("Decision(") + to_string(d.action) + ", " + to_string(d.label) + ": " + d.reason + ")";
      });
  py::class_<TraverseStep>(m, "TraverseStep", "One progression step behind the gist gate (paper II.G)")
      .def_readonly("gist", &TraverseStep::gist)
      .def_readonly("object_voxels", &TraverseStep::object_voxels)
      .def_readonly("difference", &TraverseStep::difference)
      .def_readonly("reassess", &TraverseStep::reassess);
  py::class_<StuckReport>(m, "StuckReport", "What getting stuck changed in the memory")
      .def_readonly("relabelled", &StuckReport::relabelled)
      .def_readonly("added", &StuckReport::added)
      .def_property_readonly("changed", &StuckReport::changed);

  py::enum_<MissionOutcome>(m, "MissionOutcome")
      .value("Completed", MissionOutcome::Completed)
      .value("TurnedBack", MissionOutcome::TurnedBack)
      .value("Stuck", MissionOutcome::Stuck)
      .value("Undecided", MissionOutcome::Undecided)
      .value("GaveUp", MissionOutcome::GaveUp);
  using K = MissionEvent::Kind;
  py::enum_<K>(m, "MissionEventKind")
      .value("Assess", K::Assess)
      .value("Approach", K::Approach)
      .value("Reference", K::Reference)
      .value("Step", K::Step)
      .value("Reassess", K::Reassess)
      .value("Stuck", K::Stuck);
  py::class_<MissionEvent>(m, "MissionEvent", "One entry of a mission's trace")
      .def_readonly("kind", &MissionEvent::kind)
      .def_readonly("time_s", &MissionEvent::time_s)
      .def_readonly("step", &MissionEvent::step)
      .def_readonly("measured_m", &MissionEvent::measured_m)
      .def_readonly("motion", &MissionEvent::motion)
      .def_readonly("traverse", &MissionEvent::traverse)
      .def_readonly("action", &MissionEvent::action)
      .def_readonly("label", &MissionEvent::label)
      .def_readonly("probe_moves", &MissionEvent::probe_moves)
      .def_readonly("reason", &MissionEvent::reason)
      .def_readonly("relabel", &MissionEvent::relabel)
      .def_property_readonly("stuck_window_measured_m", [](const MissionEvent& e) { return e.window.measured_m; });
  py::class_<MissionReport>(m, "MissionReport", "How a mission ended, and its trace")
      .def_readonly("outcome", &MissionReport::outcome)
      .def_readonly("reason", &MissionReport::reason)
      .def_readonly("trace", &MissionReport::trace)
      .def_readonly("steps", &MissionReport::steps)
      .def_readonly("assessments", &MissionReport::assessments)
      .def_readonly("probe_moves", &MissionReport::probe_moves)
      .def_readonly("measured_m", &MissionReport::measured_m)
      .def_readonly("commanded_m", &MissionReport::commanded_m)
      .def("trace_csv", [](const MissionReport& r) { return trace_csv(r); });
  m.def(
      "outcome_name", [](MissionOutcome o) { return std::string(to_string(o)); }, py::arg("outcome"));
}

void bind_agent_class(py::module_& m) {
  py::class_<PyAgent>(m, "Agent",
                      "The default agent (paper Fig. 3): the recommended descriptor, a Memory (or, with `journal`, a "
                      "PersistentMemory kept in that file), the haptic planner, the plan executor and the gist gate")
      .def(py::init(&make_agent), py::arg("settings") = AgentSettings{}, py::arg("planner") = HapticPlanner<float>{},
           py::arg("gate") = GistGate{}, py::arg("journal") = py::none(), py::arg("origin") = "local")
      .def(
          "assess",
          [](PyAgent& self, const py::object& frame, const py::handle& antenna, double time_s) {
            const PyFrame f = frame_of_object(frame, "Agent.assess");
            PyAntenna driver{antenna};
            return self.run("assess", [&](auto& a) { return a.assess(f, driver, time_s); });
          },
          py::arg("frame"), py::arg("antenna"), py::arg("time_s") = 0.0,
          "Assess the object in a float32 (N, >=3) camera-frame cloud; probe with `antenna` (an object with "
          "move_to(JointTarget) -> MoveResult) when unsure, and learn. Exceptions from move_to propagate unchanged.")
      .def(
          "reassess",
          [](PyAgent& self, const py::handle& antenna, double time_s) {
            PyAntenna driver{antenna};
            return self.run("reassess", [&](auto& a) { return a.reassess(driver, time_s); });
          },
          py::arg("antenna"), py::arg("time_s") = 0.0, "Assess the object of the last frame looked at again")
      .def(
          "begin_traversal",
          [](PyAgent& self, const py::object& frame, double time_s) {
            if (py::isinstance<Gist>(frame)) {
              const Gist g = frame.cast<Gist>();
              return self.run("begin_traversal", [&](auto& a) { return a.begin_traversal(g, time_s); });
            }
            const PyFrame f = frame_of_object(frame, "Agent.begin_traversal");
            return self.run("begin_traversal", [&](auto& a) { return a.begin_traversal(f, time_s); });
          },
          py::arg("frame_or_gist"), py::arg("time_s") = 0.0, "The gate's reference: a frame's gist, or a Gist")
      .def(
          "traverse_step",
          [](PyAgent& self, const py::object& frame, double time_s) {
            const PyFrame f = frame_of_object(frame, "Agent.traverse_step");
            return self.run("traverse_step", [&](auto& a) { return a.traverse_step(f, time_s); });
          },
          py::arg("frame"), py::arg("time_s") = 0.0, "A progression step's frame through the gist gate")
      .def(
          "stuck", [](PyAgent& self, double t) { return self.run("stuck", [&](auto& a) { return a.stuck(t); }); },
          py::arg("time_s") = 0.0, "The robot got stuck in the last assessed object: relabel it not traversable")
      .def(
          "describe",
          [](PyAgent& self, const py::object& object) {
            const PyFrame f = frame_of_object(object, "Agent.describe");
            return to_numpy(self.run("describe", [&](auto& a) {
              const auto d = a.describe(f);
              return std::vector<float>(d.begin(), d.end());
            }));
          },
          py::arg("object_C"), "The descriptor of an object's float32 camera-frame points, in the agent's ground frame")
      .def(
          "learn",
          [](PyAgent& self, const py::handle& descriptor, Label label, double time_s, Source source) {
            const auto d = float_vector(descriptor, "Agent.learn");
            return self.run("learn", [&](auto& a) { return a.learn(d, label, time_s, source); });
          },
          py::arg("descriptor"), py::arg("label"), py::arg("time_s") = 0.0, py::arg("source") = Source::External,
          "A label from elsewhere for a descriptor this agent made")
      .def(
          "recall",
          [](PyAgent& self, const py::handle& descriptor) {
            const auto d = float_vector(descriptor, "Agent.recall");
            return self.run("recall", [&](auto& a) { return a.memory().recall(d); });
          },
          py::arg("descriptor"), "What the agent's memory recalls for a descriptor")
      .def(
          "enter_context",
          [](PyAgent& self, std::string place) {
            self.run("enter_context", [&](auto& a) {
              a.enter_context(place);
              return 0;
            });
          },
          py::arg("place"), "The robot is now in `place`: the context the reliability model weighs")
      .def_property_readonly(
          "memory_size",
          [](PyAgent& self) { return self.run("memory_size", [](auto& a) { return a.memory().size(); }); })
      .def_property_readonly("persistent", &PyAgent::persistent, "Whether the memory is kept in a journal")
      .def("close", &PyAgent::close,
           "Drops the agent after the call in flight (a journal is synced and closed); later calls raise ValueError")
      .def_property_readonly("closed", &PyAgent::closed)
      .def(
          "__enter__", [](PyAgent& self) -> PyAgent& { return self; }, py::return_value_policy::reference)
      .def("__exit__", [](PyAgent& self, const py::args&) { self.close(); })
      .def_property_readonly(
          "settings", [](PyAgent& self) { return self.peek("settings", [](const auto& a) { return a.settings(); }); })
      .def_property_readonly("gate_reference", [](PyAgent& self) {
        return self.peek("gate_reference", [](const auto& a) { return a.gate().reference(); });
      });
}

void bind_runner(py::module_& m) {
  py::class_<Runner>(m, "MissionRunner",
                     "The loop a robot runs (paper Fig. 3, II.G): assess, approach, traverse behind the gist gate, "
                     "verify by touch when it opens, relabel when stuck. `clock`: a callable returning seconds "
                     "(default: a steady clock)")
      .def(py::init([](const MissionSettings& s, py::object clock) {
             if (!clock.is_none() && !PyCallable_Check(clock.ptr()))
               throw py::type_error("MissionRunner: clock must be a callable returning seconds, got " +
                                    described(clock));
             return Runner(s, PyClock{std::move(clock)});
           }),
           py::arg("settings") = MissionSettings{}, py::arg("clock") = py::none())
      .def_property_readonly("settings", &Runner::settings)
      .def(
          "run",
          [](Runner& runner, PyAgent& agent, const py::handle& base, const py::handle& camera,
             const py::handle& antenna) {
            PyBase b{base};
            PyCamera c{camera};
            PyAntenna d{antenna};
            try {
              return agent.run("run", [&](auto& a) { return runner.run(a, b, c, d); });
            } catch (...) {
              // A callback's exception ends the mission where it was raised: stop the base, then raise it.
              try {
                base.attr("stop")();
              } catch (py::error_already_set&) {
              }
              throw;
            }
          },
          py::arg("agent"), py::arg("base"), py::arg("camera"), py::arg("antenna"),
          "Runs one mission. `base`: drive(distance_m) -> BaseMotion or (commanded_m, measured_m), and stop(); "
          "`camera`: capture() -> float32 (N, >=3) array; `antenna`: move_to(JointTarget) -> MoveResult. An "
          "exception raised in any of them stops the base and propagates unchanged.");
}

void bind_mission_rig(py::module_& sim_module) {
  using Rig = sim::MissionRig;
  py::class_<Rig::Base>(sim_module, "RigBase", "The simulated base: drive(distance_m) -> BaseMotion, stop()")
      .def("drive", &Rig::Base::drive, py::arg("distance_m"), py::call_guard<py::gil_scoped_release>())
      .def("stop", &Rig::Base::stop)
      .def_property_readonly("wheel_odometry_m", &Rig::Base::wheel_odometry_m)
      .def_property_readonly("stops", &Rig::Base::stops);
  py::class_<Rig::Camera>(sim_module, "RigCamera", "The simulated camera: capture() -> float32 (N, 3)")
      .def("capture", [](Rig::Camera& c) {
        Cloud<float> frame;
        {
          py::gil_scoped_release release;
          frame = c.capture();
        }
        return to_numpy(std::move(frame));
      });
  py::class_<sim::SimAntenna>(sim_module, "SimAntenna", "The simulated antenna: move_to(JointTarget) -> MoveResult")
      .def("move_to", &sim::SimAntenna::move_to, py::arg("target"), py::call_guard<py::gil_scoped_release>());
  py::class_<Rig>(sim_module, "MissionRig",
                  "A simulated robot (base, camera, antenna moving together through a scene's world)")
      .def(py::init([](const sim::Scene& scene, const sim::DepthCamera& camera, std::uint64_t seed,
                       double progress_noise_m) {
             Rig::Settings s;
             s.progress_noise_m = progress_noise_m;
             return std::make_unique<Rig>(scene.world, camera, sim::RobotPose{}, seed, s);
           }),
           py::arg("scene"), py::arg("camera"), py::arg("seed"), py::arg("progress_noise_m") = 0.01,
           py::keep_alive<1, 2>(), py::keep_alive<1, 3>())
      .def_property_readonly("base", &Rig::base, py::return_value_policy::reference_internal)
      .def_property_readonly("camera", &Rig::camera, py::return_value_policy::reference_internal)
      .def_property_readonly("antenna", &Rig::antenna, py::return_value_policy::reference_internal)
      .def_property_readonly("travelled_m", [](const Rig& r) { return r.robot().travelled_m(); })
      .def_property_readonly("stuck", [](const Rig& r) { return r.robot().stuck(); });
  sim_module.def(
      "agent_settings", [](float skip) { return sim::agent_settings(skip); },
      py::arg("skip_confidence") = AgentSettings{}.skip_confidence,
      "The AgentSettings of the simulated robot (its antenna mount and camera height)");
}

}  // namespace

void bind_agent(py::module_& m) {
  bind_settings(m);
  bind_results(m);
  bind_agent_class(m);
  bind_runner(m);
  py::module_ sim_module = m.attr("sim").cast<py::module_>();
  bind_mission_rig(sim_module);
  m.attr("MoveStatus") = sim_module.attr("MoveStatus");
}

}  // namespace feeler::python
