// The contracts of the agent's policy slots (paper Fig. 3): what a memory, a probe planner, a probe
// executor and a traversal gate must offer to be plugged into `Agent`. The descriptor slot's contract
// is `Descriptor` (descriptor/descriptor.hpp). examples/policies and examples/extending fill them.
#pragma once

#include <concepts>
#include <span>

#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/probe_result.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/core/descriptor_layout.hpp"
#include "feeler/gist/gist_meter.hpp"
#include "feeler/memory/agent_memory.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/planner/plan.hpp"

namespace feeler {

// The memory slot's concept, AgentMemory, is in memory/agent_memory.hpp (persistence/ names it too).

/// The planner slot: `p.plan(object_C, T_antenna_camera, confidence)` -> Plan<float>, the object's points in the
/// camera frame and the recall's confidence in [0, 1] (the cutoff of paper II.F). HapticPlanner<float> is one.
template <class P>
concept ProbePlanner = requires(const P& p, const Cloud<float>& object_C, const Isometry3<float>& T, float confidence) {
  { p.plan(object_C, T, confidence) } -> std::same_as<Plan<float>>;
};

/// The executor slot, for antenna drivers of type D: `e.execute(driver, plan)` -> ProbeResult, whose label is
/// set only when the probe says traversable or not (a Fault or a timeout is never a label). PlanExecutor is one.
template <class E, class D>
concept ProbeExecutor = AntennaDriver<D> && requires(const E& e, D& driver, const Plan<float>& plan) {
  { e.execute(driver, plan) } -> std::same_as<ProbeResult>;
};

/// The gate slot (paper II.G): `g.start(reference_gist, time_s)` when a traversal starts, then
/// `g.update(gist, time_s)` -> true once the frame changed enough to reassess; `g.reference()` the reference
/// value. GistGate is one.
template <class G>
concept TraversalGate = requires(G& g, const G& cg, const Gist& gist, double t) {
  g.start(gist, t);
  { g.update(gist, t) } -> std::convertible_to<bool>;
  { cg.reference() } -> std::convertible_to<double>;
};

}  // namespace feeler
