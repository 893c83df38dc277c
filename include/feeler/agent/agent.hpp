// The assessing agent: paper Fig. 3 (assess -> recall -> probe if unsure -> learn -> traverse with
// the gist gate -> relabel when stuck), composed from policy classes given at construction.
#pragma once

#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "feeler/agent/decision.hpp"
#include "feeler/agent/evidence_journal.hpp"
#include "feeler/agent/ground_estimator.hpp"
#include "feeler/agent/object_region.hpp"
#include "feeler/agent/scene_check.hpp"
#include "feeler/agent/slots.hpp"
#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/executor.hpp"
#include "feeler/cloud/frame_voxels.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/descriptor/descriptor.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/descriptor/recommended.hpp"
#include "feeler/geometry/rotation.hpp"
#include "feeler/gist/gist_gate.hpp"
#include "feeler/gist/gist_meter.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/planner/haptic_planner.hpp"
#include "feeler/reliability/acting_rule.hpp"
#include "feeler/reliability/fixed_threshold.hpp"
#include "feeler/reliability/measured_reliability.hpp"

namespace feeler {

struct AgentSettings {
  /// The paper's acting rule, read when the agent's reliability slot is FixedThreshold and the agent builds it
  /// (the default slot, MeasuredReliability, has its own settings). Paper II.A: "when confidence rises to a certain
  /// level the interaction is skipped altogether"; the level is not in the paper. For the memory's calibrated
  /// confidence (exponential similarity, width 8 spreads), recalls at 0.8 or more were right 99.9% of the time in
  /// simulation (docs/decisions.md). Ours, as is 0.9 for the paper's 1 - d in the agent tests; the demo's paper
  /// agents never skip. > 1 never skips.
  float skip_confidence = 0.8f;
  /// A recall whose nearest record is farther than this many spreads (Recall::novelty) is of a novel object:
  /// it is probed whatever its vote. In simulation 99% of objects of kinds the memory knew recalled within 3.2
  /// spreads and the median object seen by another sensor at 5.9 (docs/decisions.md). Not in the paper (its
  /// similarity 1 - d has no spread); infinity never calls an object novel.
  float max_novelty = 3.0f;
  /// Seed of the exploration draw (reliability/acting_rule.hpp), with the time passed to assess and the object's
  /// descriptor: the same encounter at the same time draws alike, also after a restart.
  std::uint64_t exploration_seed = 1;
  /// p_A = T_antenna_camera * p_C (calibration, paper II.B).
  Isometry3<float> T_antenna_camera = Isometry3<float>::Identity();
  float reach_m = 1.0f;  ///< crop radius around the joint; paper II: the antenna stretches to 1 m
  /// Camera-frame y of the ground (y down) for a level camera over flat ground; not in the paper (no height
  /// given). The ground estimate starts from it; without estimate_ground it is the ground of every frame.
  float ground_y_m = 0.3f;
  float ground_clearance_m = 0.02f;  ///< points nearer the ground are ground (sensor noise); not in the paper
  /// Fit the ground in every frame (agent/ground_estimator.hpp): needed on slopes or with a pitched camera.
  /// Off by default: the paper's experiments stand on flat ground, and the fixed plane costs nothing.
  bool estimate_ground = false;
  GroundEstimatorSettings ground_estimator = {};
  float leaf_size_m = 0.01f;           ///< paper II.C: 1 cm voxels
  std::size_t min_object_voxels = 20;  ///< fewer: no object; not in the paper
  /// Does the frame fit this geometry (agent/scene_check.hpp)? On a scene that does not, the agent never acts
  /// from memory: it probes (or is undecided). Not in the paper.
  SceneCheckSettings scene_check = {};
  /// The threads of the frame pass, the descriptor and the planner (core/execution.hpp): the caller's and
  /// count - 1 started for each parallel loop. Decisions are the same, bit for bit, for every count; 1 (the
  /// default) runs everything in the caller's thread. Not in the paper.
  Threads execution = {1};
};

/// The slots and their contracts (agent/slots.hpp): `DescriptorT` a Descriptor (LineHistogram, LocalGeometry,
/// Concatenation, yours); `MemoryT` an AgentMemory (Memory, PersistentMemory) whose layout is the descriptor's;
/// `Planner` a ProbePlanner (HapticPlanner); `Executor` a ProbeExecutor for the driver passed to `assess`
/// (PlanExecutor); `Gate` a TraversalGate (GistGate); `Reliability` a ReliabilityModel (MeasuredReliability, the
/// default; FixedThreshold, the paper's rule; reliability/reliability_model.hpp). The antenna driver is a call
/// argument: it is hardware (or a simulated world) the caller owns.
template <Descriptor DescriptorT = RecommendedDescriptor, AgentMemory MemoryT = Memory<>,
          ProbePlanner Planner = HapticPlanner<float>, class Executor = PlanExecutor<>, TraversalGate Gate = GistGate,
          ReliabilityModel Reliability = MeasuredReliability>
class Agent {
 public:
  using Settings = AgentSettings;
  using DecisionType = Decision<float>;

  Agent() requires std::default_initializable<DescriptorT> && std::constructible_from<MemoryT, const DescriptorLayout&>
      : Agent(Settings{}) {}
  /// A fresh memory for the descriptor's layout.
  explicit Agent(const Settings& s,
                 DescriptorT d = DescriptorT{}) requires std::constructible_from<MemoryT, const DescriptorLayout&>
      : Agent(s, d, MemoryT(d.layout())) {}
  /// Throws InvalidArgument when the memory's layout is not the descriptor's (a memory of other descriptors).
  /// Without a reliability model the agent builds one: FixedThreshold from the settings' skip_confidence and
  /// max_novelty, any other with its default settings. A memory that journals evidence (EvidenceJournal,
  /// PersistentMemory) gives the model every evidence it holds, in order, here: a model passed in should start
  /// empty, and an agent built again on the same journal decides as the one before it would have.
  Agent(const Settings& s, DescriptorT d, MemoryT m, Planner p = Planner{}, Executor e = Executor{}, Gate g = Gate{},
        std::optional<Reliability> r = std::nullopt)
      : descriptor_(std::move(d)),
        memory_(std::move(m)),
        planner_(std::move(p)),
        executor_(std::move(e)),
        gate_(std::move(g)),
        reliability_(r ? std::move(*r) : built_reliability(validated(s))),
        settings_(validated(s)),
        voxels_({.leaf_size_m = s.leaf_size_m}),
        frame_voxels_({.leaf_size_m = s.leaf_size_m}),
        ground_(GroundPlane<float>::level(s.ground_y_m), s.ground_estimator),
        scene_checker_(s.scene_check) {
    const DescriptorLayout& dl = descriptor_.layout();
    const DescriptorLayout& ml = memory_.layout();
    FEELER_CHECK(dl.dimension == ml.dimension && dl.id() == ml.id(), "Agent",
                 "the memory holds descriptors of layout '" + ml.id() + "' (" + std::to_string(ml.dimension) +
                     " values), the descriptor makes '" + dl.id() + "' (" + std::to_string(dl.dimension) + ")");
    const Point3<float> joint_C = s.T_antenna_camera.inverse() * Point3<float>::Zero();
    region_ = {{joint_C, s.reach_m}, GroundPlane<float>::level(s.ground_y_m), s.ground_clearance_m};
    values_.resize(dl.dimension);
    if constexpr (HasOrigin<MemoryT>) context_.origin = memory_.origin();
    if constexpr (EvidenceJournal<MemoryT>)
      memory_.replay_evidence([this](const Evidence& e) { reliability_.observe(e); });
  }

  const Settings& settings() const { return settings_; }
  /// The policies, read-only: the constructor checked that the memory holds the descriptor's layout, and only
  /// the agent changes them afterwards (assess and learn add, stuck relabels, the traversal drives the gate).
  /// To start from other policies, build another agent: a memory filled beforehand is the constructor's to check.
  const DescriptorT& descriptor() const { return descriptor_; }
  const MemoryT& memory() const { return memory_; }
  const Planner& planner() const { return planner_; }
  const Executor& executor() const { return executor_; }
  const Gate& gate() const { return gate_; }
  const Reliability& reliability() const { return reliability_; }

  /// The robot is now in `place` (a site, a field, a room; set by the user): the context whose evidence the
  /// reliability model weighs, with the robot's origin. Records learned elsewhere stay in memory and vote;
  /// what changes is how far their votes are trusted here. A move the user does not declare is detected by
  /// the default model from a fall in reliability. The origin is the memory's robot when the memory names one
  /// (HasOrigin: PersistentMemory's journal origin), else empty.
  void enter_context(std::string place) { context_.place = std::move(place); }
  const ContextKey& context() const { return context_; }
  /// The crop of the last frame looked at (its ground the estimate's, with estimate_ground).
  const ReachAboveGround<float>& region() const { return region_; }
  /// The ground of the last frame looked at, in the camera frame.
  const GroundPlane<float>& ground() const { return region_.ground; }
  /// With estimate_ground: forget the last plane (the robot was moved elsewhere); the next frame starts from
  /// the fixed camera geometry.
  void reset_ground() {
    ground_.reset();
    region_.ground = ground_.prior();
  }

  /// The object in `frame_C` (camera frame): its 1 cm voxel centroids within reach above the ground.
  template <FloatCloud C>
  VoxelResult<float> perceive(const C& frame_C) {
    return voxels_.downsample(frame_C, region_);
  }

  /// One read of `frame_C`: the gist of the whole finite frame and the object within reach above the
  /// ground (cloud/frame_voxels.hpp). assess, traverse_step and begin_traversal all look through it;
  /// the result stays for reassess().
  template <FloatCloud C>
  const FrameVoxelsResult<float>& look(const C& frame_C) {
    return look(frame_C, settings_.execution);
  }
  /// The same with the frame pass run by `exec` instead of settings().execution.
  template <FloatCloud C, ExecutionPolicy E>
  const FrameVoxelsResult<float>& look(const C& frame_C, const E& exec) {
    if (settings_.estimate_ground) {
      ground_estimate_ = ground_.estimate(frame_C);
      region_.ground = ground_estimate_->plane;
    }
    frame_voxels_.measure_into(frame_C, region_, seen_, exec);
    scene_ = scene_checker_.check(frame_C, region_, seen_.object.centroids, ground_estimate_);
    return seen_;
  }

  /// Assess the object ahead (paper Fig. 3) and learn from the probe when there is one. `time_s`
  /// stamps the record the probe adds.
  template <FloatCloud C, AntennaDriver D>
  DecisionType assess(const C& frame_C, D& driver, double time_s = 0) requires ProbeExecutor<Executor, D> {
    return assess(frame_C, driver, time_s, settings_.execution);
  }
  /// The same with the frame pass, the descriptor and the planner run by `exec` (core/execution.hpp) instead
  /// of settings().execution: the same decision, bit for bit.
  template <FloatCloud C, AntennaDriver D, ExecutionPolicy E>
  DecisionType assess(const C& frame_C, D& driver, double time_s, const E& exec) requires ProbeExecutor<Executor, D> {
    const auto t0 = Clock::now();
    look(frame_C, exec);
    return decide(driver, time_s, t0, exec);
  }

  /// Assess the object of the last frame looked at (traverse_step's, when its gate opened) without
  /// reading the frame again. Nothing looked at yet: a NoObject decision.
  template <AntennaDriver D>
  DecisionType reassess(D& driver, double time_s = 0) requires ProbeExecutor<Executor, D> {
    return decide(driver, time_s, Clock::now(), settings_.execution);
  }

  /// The descriptor of an object's points `object_C` (camera frame), computed in the levelled ground frame the
  /// Descriptor concept specifies: the ground is y = 0 with y along its down. Over the fixed ground that is a
  /// shift by ground_y_m; over an estimated one, the turn that levels the plane and then the shift.
  template <PointCloud C>
  std::span<const float> describe(const C& object_C) {
    return describe(object_C, settings_.execution);
  }
  /// The same with the descriptor run by `exec` when it declares takes_execution (descriptor/descriptor.hpp).
  template <PointCloud C, ExecutionPolicy E>
  std::span<const float> describe(const C& object_C, const E& exec) {
    ground_points_.resize(feeler::size(object_C));
    const GroundPlane<float>& g = region_.ground;
    const Point3<float> shift(0, g.offset_m, 0);
    if (!settings_.estimate_ground) {  // level: no rotation, so the fixed ground's values stay bit for bit
      for (std::size_t i = 0; i < ground_points_.size(); ++i)
        ground_points_[i] = Point3<float>(feeler::point(object_C, i).template cast<float>()) - shift;
    } else {
      const Eigen::Matrix3f R = rotation_between(g.up, Point3<float>(0, -1, 0)).toRotationMatrix();
      for (std::size_t i = 0; i < ground_points_.size(); ++i)
        ground_points_[i] = R * Point3<float>(feeler::point(object_C, i).template cast<float>()) - shift;
    }
    if constexpr (descriptor_takes_execution_v<DescriptorT>)
      descriptor_.describe(ground_points_, std::span<float>(values_), exec);
    else
      descriptor_.describe(ground_points_, std::span<float>(values_));
    return values_;
  }

  /// The gist of a whole frame, without touching the gate (say, of a frame where the robot made no progress).
  template <FloatCloud C>
  Gist gist(const C& frame_C) {
    return gist_of(look(frame_C).frame);
  }

  /// Traversal starts: the gist of this frame is the gate's reference (paper II.G).
  template <FloatCloud C>
  Gist begin_traversal(const C& frame_C, double time_s = 0) {
    return begin_traversal(gist(frame_C), time_s);
  }
  /// The same from a gist already measured: the Decision of the assessment that let the robot go.
  Gist begin_traversal(const Gist& g, double time_s = 0) {
    gate_.start(g, time_s);
    return g;
  }

  /// A progression step's frame: reassess once the gist moved more than rho from the reference.
  /// The frame's object stays for reassess().
  template <FloatCloud C>
  TraverseStep traverse_step(const C& frame_C, double time_s = 0) {
    TraverseStep step;
    step.gist = gist(frame_C);
    step.object_voxels = seen_.object.centroids.size();
    step.reassess = gate_.update(step.gist, time_s);
    step.difference = std::abs(step.gist.value - gate_.reference());
    return step;
  }

  /// A label from elsewhere (an operator, a labelled data set, another robot) for an object this agent
  /// described (describe()): stored as a probe's would be, with `source`. The memory refuses a descriptor of
  /// another dimension, so this cannot change what the memory holds, only add to it.
  AddResult learn(std::span<const float> descriptor, Label label, double time_s, Source source = Source::External) {
    return memory_.add(descriptor, label, time_s, source);
  }

  /// The robot got stuck in the object of the last assessment: it is not traversable. Its record
  /// is corrected in place; an encounter decided from memory had none, so one is added.
  /// It is also evidence against the decision that led there, given to the reliability model.
  StuckReport stuck(double time_s = 0) {
    StuckReport r;
    if (!current_.assessed) return r;
    if (current_.record) {
      memory_.relabel(*current_.record, Label::NotTraversable, time_s, Source::Stuck);
      r.relabelled = current_.record;
    } else {
      current_.record =
          memory_.add(std::span<const float>(current_.descriptor), Label::NotTraversable, time_s, Source::Stuck).id;
      r.added = current_.record;
    }
    Evidence e = evidence_of(current_.rule, current_.recall, Label::NotTraversable, current_.record);
    e.source = EvidenceSource::Stuck;
    r.evidence = give(std::move(e), time_s, r.evidence_error);
    return r;
  }

 private:
  using Clock = std::chrono::steady_clock;

  struct Encounter {
    std::vector<float> descriptor;
    std::optional<RecordId> record;
    bool assessed = false;
    Recall recall{};  // what memory said, for the evidence of a later stuck event
    ReliabilityDecision rule{};
  };

  /// Fig. 3 from the object of the last look: recall, probe if unsure, learn.
  template <AntennaDriver D, ExecutionPolicy E>
  DecisionType decide(D& driver, double time_s, Clock::time_point t0, const E& exec) {
    DecisionType d;
    auto mark = t0;
    auto lap = [&mark]() {
      const auto now = Clock::now();
      const double s = std::chrono::duration<double>(now - mark).count();
      mark = now;
      return s;
    };
    current_ = Encounter{};

    const VoxelResult<float>& object = seen_.object;
    d.frame = object.counts;
    d.voxels = object.centroids.size();
    d.gist = gist_of(seen_.frame);
    d.ground = ground_estimate_;
    d.scene = scene_;
    d.times.perceive_s = lap();
    if (d.voxels < settings_.min_object_voxels) {
      d.reason = std::to_string(d.voxels) + " voxels in reach, fewer than min_object_voxels";
      return finish(d, t0);
    }
    d.nearest_m = nearest_ahead(object.centroids, region_.ground);

    describe(object.centroids, exec);
    d.descriptor.assign(values_.begin(), values_.end());
    d.times.describe_s = lap();

    d.recall = memory_.recall(std::span<const float>(d.descriptor));
    d.times.recall_s = lap();
    const bool known = d.recall.label != Label::Unknown;
    // The checks before acting from memory, in order; the first that fails decides (docs/decisions.md
    // "Reliability"): the scene check (Decision::scene), then novelty against this context, the reliability
    // model's verdict for this label here and the exploration draw (ask_reliability, Decision::reliability).
    const bool scene_fits = d.scene.verified;
    d.reliability = ask_reliability(reliability_, context_, d.recall,
                                    exploration_draw(settings_.exploration_seed, time_s, d.descriptor));
    current_ = Encounter{d.descriptor, std::nullopt, true, d.recall, d.reliability};
    if (scene_fits && d.reliability.act()) {
      d.action = Action::FromMemory;
      d.label = d.recall.label;
      d.reason = d.reliability.verdict.reason;
      return finish(d, t0);
    }

    // One geometry: a planner that takes the ground gets the agent's (fixed or estimated) rather than its own.
    const auto plan = [&](float confidence) {
      constexpr bool ground = planner_takes_ground_v<Planner>, policy = planner_takes_execution_v<Planner>;
      if constexpr (ground && policy)
        return planner_.plan(object.centroids, settings_.T_antenna_camera, region_.ground, confidence, exec);
      else if constexpr (ground)
        return planner_.plan(object.centroids, settings_.T_antenna_camera, region_.ground, confidence);
      else if constexpr (policy)
        return planner_.plan(object.centroids, settings_.T_antenna_camera, confidence, exec);
      else
        return planner_.plan(object.centroids, settings_.T_antenna_camera, confidence);
    };
    // On an unverified scene memory's confidence does not shorten the probe either: the full plan.
    const float confidence = scene_fits ? clamp01(d.reliability.probe_confidence()) : 0.0f;
    const bool may_skip = known && scene_fits && d.reliability.verdict.act_when_nothing_to_probe;
    d.plan = plan(confidence);
    if (d.plan->empty() && !may_skip && confidence > 0) d.plan = plan(0.0f);  // memory is not trusted: probe in full
    d.times.plan_s = lap();
    if (d.plan->empty()) {
      d.action = may_skip ? Action::FromMemory : Action::Undecided;
      d.label = may_skip ? d.recall.label : Label::Unknown;
      d.reason = "the plan kept no target above the cutoff " + std::to_string(d.plan->cutoff) +
                 (may_skip               ? std::string(": act on memory")
                  : known && !scene_fits ? " and the scene is unverified: " + d.scene.reason
                  : known                ? std::string(": nothing to probe")
                                         : std::string(" and the memory is empty"));
      return finish(d, t0);
    }

    d.probe = executor_.execute(driver, *d.plan);
    d.times.execute_s = lap();
    if (!d.probe->labelled()) {  // a Fault or Timeout is an error, never a label
      d.action = Action::Undecided;
      d.reason = std::string("probe ended with ") + to_string(d.probe->outcome) + ": " + d.probe->message;
      return finish(d, t0);
    }
    d.action = Action::Probed;
    d.label = *d.probe->label;
    d.reason = std::string("probed: ") + to_string(d.probe->outcome);
    if (!scene_fits) d.reason += " (scene unverified: " + d.scene.reason + ")";
    if (d.reliability.check != MemoryCheck::Empty && !d.reliability.verdict.reason.empty())
      d.reason += std::string(" (") + (d.reliability.check == MemoryCheck::Explored ? "explored: " : "") +
                  d.reliability.verdict.reason + ")";
    try {  // the probe's label stands even when the memory cannot store it (a full disk, say)
      d.learned = memory_.add(std::span<const float>(d.descriptor), d.label, time_s, Source::Probe).id;
      current_.record = d.learned;
    } catch (const std::exception& e) {
      d.learn_error = e.what();
      d.reason += "; nothing learned: " + d.learn_error;
    }
    // every probe also tests what memory would have said
    d.evidence = give(evidence_of(d.reliability, d.recall, d.label, d.learned), time_s, d.evidence_error);
    d.times.learn_s = lap();
    return finish(d, t0);
  }

  static const Settings& validated(const Settings& s) {
    const char* where = "AgentSettings";
    FEELER_CHECK(!std::isnan(s.skip_confidence) && s.skip_confidence >= 0, where,
                 "skip_confidence must be >= 0 (> 1: never skip)");
    FEELER_CHECK(!std::isnan(s.max_novelty) && s.max_novelty > 0, where,
                 "max_novelty must be > 0 (infinity: never novel)");
    FEELER_CHECK(s.T_antenna_camera.matrix().allFinite(), where, "T_antenna_camera must be finite");
    FEELER_CHECK(std::isfinite(s.reach_m) && s.reach_m > 0, where, "reach_m must be finite and > 0");
    // The crop compares squared distances with reach_m^2: an infinite one would keep infinite points.
    FEELER_CHECK(std::isfinite(s.reach_m * s.reach_m), where, "reach_m^2 must be finite (reach_m <= about 1.8e19)");
    FEELER_CHECK(std::isfinite(s.ground_y_m) && std::isfinite(s.ground_clearance_m) && s.ground_clearance_m >= 0, where,
                 "ground_y_m must be finite and ground_clearance_m finite and >= 0");
    FEELER_CHECK(std::isfinite(s.leaf_size_m) && s.leaf_size_m > 0, where, "leaf_size_m must be finite and > 0");
    FEELER_CHECK(s.min_object_voxels >= 1, where, "min_object_voxels must be >= 1");
    FEELER_CHECK(s.execution.count >= 1 && s.execution.count <= 1024, where, "execution.count must be in [1, 1024]");
    return s;
  }

  static float clamp01(float c) { return c < 0 ? 0.0f : c > 1 ? 1.0f : c; }

  /// Journals `e` where the memory keeps evidence (the journal fills its origin and clock reading; a restart
  /// replays it into the model), then gives it to the model. A journal that refuses it (a full disk, say) loses
  /// only the record of it: the model still learns from it, and `error` says why it was not kept.
  Evidence give(Evidence e, double time_s, std::string& error) {
    if constexpr (EvidenceJournal<MemoryT>) {
      try {
        e = memory_.add_evidence(e, time_s);
      } catch (const std::exception& x) {
        error = x.what();
      }
    }
    reliability_.observe(e);
    return e;
  }

  static Reliability built_reliability(const Settings& s) {
    if constexpr (std::same_as<Reliability, FixedThreshold>)
      return FixedThreshold({.skip_confidence = s.skip_confidence, .max_novelty = s.max_novelty});
    else
      return Reliability{};
  }

  static DecisionType finish(DecisionType& d, Clock::time_point t0) {
    d.times.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return std::move(d);
  }

  DescriptorT descriptor_;
  MemoryT memory_;
  Planner planner_;
  Executor executor_;
  Gate gate_;
  Reliability reliability_;
  ContextKey context_{};
  Settings settings_;
  VoxelGrid<float> voxels_;          // perceive(): the object alone
  FrameVoxels<float> frame_voxels_;  // look(): the object and the gist in one read
  FrameVoxelsResult<float> seen_;    // the last look (empty before the first), reused between frames
  ReachAboveGround<float> region_;
  GroundEstimator<float> ground_;                         // with estimate_ground
  std::optional<GroundEstimate<float>> ground_estimate_;  // of the last look, with estimate_ground
  SceneChecker<float> scene_checker_;
  SceneCheck scene_;  // of the last look
  Encounter current_;
  Cloud<float> ground_points_;  // the object in the ground frame, reused between frames
  std::vector<float> values_;   // its descriptor
};

/// An agent that acts by the paper's fixed threshold (FixedThreshold, built from AgentSettings::skip_confidence
/// and max_novelty) instead of the reliability it measures: FixedThresholdAgent<LineHistogram<>, PaperMemory<>>
/// is the paper's agent.
template <Descriptor DescriptorT = RecommendedDescriptor, AgentMemory MemoryT = Memory<>>
using FixedThresholdAgent = Agent<DescriptorT, MemoryT, HapticPlanner<float>, PlanExecutor<>, GistGate, FixedThreshold>;

}  // namespace feeler
