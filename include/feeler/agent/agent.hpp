// The assessing agent: paper Fig. 3 (assess -> recall -> probe if unsure -> learn -> traverse with
// the gist gate -> relabel when stuck), composed from policy classes that are public members.
#pragma once

#include <chrono>
#include <cmath>
#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "feeler/agent/decision.hpp"
#include "feeler/agent/object_region.hpp"
#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/executor.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/core/check.hpp"
#include "feeler/descriptor/line_histogram.hpp"
#include "feeler/gist/gist_gate.hpp"
#include "feeler/gist/gist_meter.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/planner/haptic_planner.hpp"

namespace feeler {

struct AgentSettings {
  /// Paper II.A: "when confidence rises to a certain level the interaction is skipped altogether";
  /// the level is not in the paper. At 0.9 the field-trial simulation (examples/field_trial, Fig. 9)
  /// stops probing a kind after about six encounters with it. > 1 never skips.
  float skip_confidence = 0.9f;
  /// p_A = T_antenna_camera * p_C (calibration, paper II.B).
  Isometry3<float> T_antenna_camera = Isometry3<float>::Identity();
  float reach_m = 1.0f;                ///< crop radius around the joint; paper II: the antenna stretches to 1 m
  float ground_y_m = 0.3f;             ///< camera-frame y of the ground (y down); paper III: camera ~0.3 m high
  float ground_clearance_m = 0.02f;    ///< points nearer the ground are ground (sensor noise); not in the paper
  float leaf_size_m = 0.01f;           ///< paper II.C: 1 cm voxels
  std::size_t min_object_voxels = 20;  ///< fewer: no object; not in the paper
};

/// `Descriptor`: compute(cloud).values() -> span<const float> (LineHistogram, DynamicLineHistogram).
/// `MemoryT`: recall(span), add(span, Label, time, Source), relabel(id, Label) (Memory, PersistentMemory).
/// `Planner`: plan(cloud_C, T_antenna_camera, confidence) -> Plan<float> (HapticPlanner).
/// `Executor`: execute(driver, plan) -> ProbeResult (PlanExecutor). `Gate`: start/update (GistGate).
/// The antenna driver is a call argument: it is hardware (or a simulated world) the caller owns.
template <class Descriptor = LineHistogram<>, class MemoryT = Memory<>, class Planner = HapticPlanner<float>,
          class Executor = PlanExecutor<>, class Gate = GistGate>
class Agent {
 public:
  using Settings = AgentSettings;
  using DecisionType = Decision<float>;

  Descriptor descriptor;
  MemoryT memory;
  Planner planner;
  Executor executor;
  Gate gate;
  GistMeter<float> gist_meter;

  Agent() : Agent(Settings{}) {}
  explicit Agent(const Settings& s, Descriptor d = Descriptor{}, MemoryT m = MemoryT{}, Planner p = Planner{},
                 Executor e = Executor{}, Gate g = Gate{})
      : descriptor(std::move(d)),
        memory(std::move(m)),
        planner(std::move(p)),
        executor(std::move(e)),
        gate(std::move(g)),
        gist_meter({.leaf_size_m = s.leaf_size_m}),
        settings_(validated(s)),
        voxels_({.leaf_size_m = s.leaf_size_m}) {
    const Point3<float> joint_C = s.T_antenna_camera.inverse() * Point3<float>::Zero();
    region_ = {{joint_C, s.reach_m}, GroundPlane<float>::level(s.ground_y_m), s.ground_clearance_m};
  }

  const Settings& settings() const { return settings_; }
  const ReachAboveGround<float>& region() const { return region_; }

  /// The object in `frame_C` (camera frame): its 1 cm voxel centroids within reach above the ground.
  template <PointCloud C>
  requires std::same_as < scalar_t<C>,
  float > VoxelResult<float> perceive(const C& frame_C) { return voxels_.downsample(frame_C, region_); }

  /// Assess the object ahead (paper Fig. 3) and learn from the probe when there is one. `time_s`
  /// stamps the record the probe adds.
  template <PointCloud C, AntennaDriver D>
  requires std::same_as < scalar_t<C>,
  float > DecisionType assess(const C& frame_C, D& driver, double time_s = 0) {
    DecisionType d;
    const auto t0 = Clock::now();
    auto mark = t0;
    auto lap = [&mark]() {
      const auto now = Clock::now();
      const double s = std::chrono::duration<double>(now - mark).count();
      mark = now;
      return s;
    };
    current_ = Encounter{};

    const VoxelResult<float> object = perceive(frame_C);
    d.frame = object.counts;
    d.voxels = object.centroids.size();
    d.times.perceive_s = lap();
    if (d.voxels < settings_.min_object_voxels) {
      d.reason = std::to_string(d.voxels) + " voxels in reach, fewer than min_object_voxels";
      return finish(d, t0);
    }

    const auto described = descriptor.compute(object.centroids);
    const std::span<const float> values = described.values();
    d.descriptor.assign(values.begin(), values.end());
    d.times.describe_s = lap();

    d.recall = memory.recall(std::span<const float>(d.descriptor));
    d.times.recall_s = lap();
    current_ = Encounter{d.descriptor, std::nullopt, true};
    const bool known = d.recall.label != Label::Unknown;
    if (known && d.recall.confidence >= settings_.skip_confidence) {
      d.action = Action::FromMemory;
      d.label = d.recall.label;
      d.reason = "recall confidence " + std::to_string(d.recall.confidence) + " >= skip_confidence";
      return finish(d, t0);
    }

    d.plan = planner.plan(object.centroids, settings_.T_antenna_camera, clamp01(d.recall.confidence));
    d.times.plan_s = lap();
    if (d.plan->empty()) {
      d.action = known ? Action::FromMemory : Action::Undecided;
      d.label = d.recall.label;
      d.reason = "the plan kept no target above the cutoff " + std::to_string(d.plan->cutoff) +
                 (known ? ": act on memory" : " and the memory is empty");
      return finish(d, t0);
    }

    d.probe = executor.execute(driver, *d.plan);
    d.times.execute_s = lap();
    if (!d.probe->labelled()) {  // a Fault or Timeout is an error, never a label
      d.action = Action::Undecided;
      d.reason = std::string("probe ended with ") + to_string(d.probe->outcome) + ": " + d.probe->message;
      return finish(d, t0);
    }
    d.action = Action::Probed;
    d.label = *d.probe->label;
    d.learned = memory.add(std::span<const float>(d.descriptor), d.label, time_s, Source::Probe).id;
    current_.record = d.learned;
    d.times.learn_s = lap();
    d.reason = std::string("probed: ") + to_string(d.probe->outcome);
    return finish(d, t0);
  }

  /// Traversal starts: the gist of this frame is the gate's reference (paper II.G).
  template <PointCloud C>
  requires std::same_as < scalar_t<C>,
  float > Gist begin_traversal(const C& frame_C, double time_s = 0) {
    const Gist g = gist_meter.measure(frame_C);
    gate.start(g, time_s);
    return g;
  }

  /// A progression step's frame: reassess once the gist moved more than rho from the reference.
  template <PointCloud C>
  requires std::same_as < scalar_t<C>,
  float > TraverseStep traverse_step(const C& frame_C, double time_s = 0) {
    TraverseStep step;
    step.gist = gist_meter.measure(frame_C);
    step.reassess = gate.update(step.gist, time_s);
    step.difference = std::abs(step.gist.value - gate.reference());
    return step;
  }

  /// The robot got stuck in the object of the last assessment: it is not traversable. Its record
  /// is corrected in place; an encounter decided from memory had none, so one is added.
  StuckReport stuck(double time_s = 0) {
    StuckReport r;
    if (!current_.assessed) return r;
    if (current_.record) {
      if constexpr (requires { memory.relabel(*current_.record, Label::NotTraversable, time_s, Source::Stuck); }) {
        memory.relabel(*current_.record, Label::NotTraversable, time_s, Source::Stuck);
      } else {
        memory.relabel(*current_.record, Label::NotTraversable);
      }
      r.relabelled = current_.record;
    } else {
      current_.record =
          memory.add(std::span<const float>(current_.descriptor), Label::NotTraversable, time_s, Source::Stuck).id;
      r.added = current_.record;
    }
    return r;
  }

 private:
  using Clock = std::chrono::steady_clock;

  struct Encounter {
    std::vector<float> descriptor;
    std::optional<RecordId> record;
    bool assessed = false;
  };

  static const Settings& validated(const Settings& s) {
    const char* where = "AgentSettings";
    FEELER_CHECK(!std::isnan(s.skip_confidence) && s.skip_confidence >= 0, where,
                 "skip_confidence must be >= 0 (> 1: never skip)");
    FEELER_CHECK(s.T_antenna_camera.matrix().allFinite(), where, "T_antenna_camera must be finite");
    FEELER_CHECK(std::isfinite(s.reach_m) && s.reach_m > 0, where, "reach_m must be finite and > 0");
    FEELER_CHECK(std::isfinite(s.ground_y_m) && std::isfinite(s.ground_clearance_m) && s.ground_clearance_m >= 0, where,
                 "ground_y_m must be finite and ground_clearance_m finite and >= 0");
    FEELER_CHECK(std::isfinite(s.leaf_size_m) && s.leaf_size_m > 0, where, "leaf_size_m must be finite and > 0");
    FEELER_CHECK(s.min_object_voxels >= 1, where, "min_object_voxels must be >= 1");
    return s;
  }

  static float clamp01(float c) { return c < 0 ? 0.0f : c > 1 ? 1.0f : c; }

  static DecisionType finish(DecisionType& d, Clock::time_point t0) {
    d.times.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return std::move(d);
  }

  Settings settings_;
  VoxelGrid<float> voxels_;
  ReachAboveGround<float> region_;
  Encounter current_;
};

}  // namespace feeler
