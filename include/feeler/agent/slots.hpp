// The contracts of the agent's policy slots (paper Fig. 3): what a memory, a probe planner, a probe
// executor and a traversal gate must offer to be plugged into `Agent`. The descriptor slot's contract
// is `Descriptor` (descriptor/descriptor.hpp). examples/policies and examples/extending fill them.
#pragma once

#include <concepts>
#include <span>
#include <type_traits>

#include "feeler/antenna/driver.hpp"
#include "feeler/antenna/probe_result.hpp"
#include "feeler/cloud/region.hpp"
#include "feeler/cloud/traits.hpp"
#include "feeler/cloud/transform.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/gist/gist_meter.hpp"
#include "feeler/memory/agent_memory.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/planner/plan.hpp"

namespace feeler {

// The memory slot's concept, AgentMemory, is in memory/agent_memory.hpp (persistence/ names it too).

namespace detail {
template <class P>
concept PlansWithoutGround = requires(const P& p, const Cloud<float>& object_C, const Isometry3<float>& T, float c) {
  { p.plan(object_C, T, c) } -> std::same_as<Plan<float>>;
};
template <class P>
concept PlansAboveGround = requires(const P& p, const Cloud<float>& object_C, const Isometry3<float>& T,
                                    const GroundPlane<float>& ground_C, float c) {
  { p.plan(object_C, T, ground_C, c) } -> std::same_as<Plan<float>>;
};
/// A member named takes_ground of any kind (a constant, a function): declared, so it must be right.
template <class P>
concept DeclaresTakesGround = requires {
  &P::takes_ground;
};
template <class P>
concept TakesGroundIsBoolConstant = requires {
  requires std::same_as<decltype(P::takes_ground), const bool>;
  typename std::bool_constant<P::takes_ground>;
};
template <class P>
concept DeclaresGround = TakesGroundIsBoolConstant<P> && std::bool_constant<P::takes_ground>::value;
template <class P>
concept DeclaresNoGround = TakesGroundIsBoolConstant<P> && !std::bool_constant<P::takes_ground>::value;

template <class P, class E>
concept PlansWithoutGroundWith = requires(const P& p, const Cloud<float>& object_C, const Isometry3<float>& T, float c,
                                          const E& exec) {
  { p.plan(object_C, T, c, exec) } -> std::same_as<Plan<float>>;
};
template <class P, class E>
concept PlansAboveGroundWith = requires(const P& p, const Cloud<float>& object_C, const Isometry3<float>& T,
                                        const GroundPlane<float>& ground_C, float c, const E& exec) {
  { p.plan(object_C, T, ground_C, c, exec) } -> std::same_as<Plan<float>>;
};
/// takes_execution (core/execution.hpp) declared true: the overload the agent calls, with the ground or
/// without as takes_ground says, and a policy last, exists for Sequential and Threads. Undeclared: none exists.
template <class P>
concept PlannerDeclaresItsExecution = (DeclaresExecution<P> && DeclaresGround<P> &&
                                       PlansAboveGroundWith<P, Sequential> && PlansAboveGroundWith<P, Threads>) ||
                                      (DeclaresExecution<P> && !DeclaresGround<P> &&
                                       PlansWithoutGroundWith<P, Sequential> && PlansWithoutGroundWith<P, Threads>) ||
                                      DeclaresNoExecution<P> ||
                                      (DeclaresNothingAboutExecution<P> && !PlansAboveGroundWith<P, Sequential> &&
                                       !PlansWithoutGroundWith<P, Sequential>);
}  // namespace detail

/// The planner slot: `p.plan(object_C, T_antenna_camera, confidence)` -> Plan<float>, the object's points in the
/// camera frame and the recall's confidence in [0, 1] (the cutoff of paper II.F). HapticPlanner<float> is one.
/// A planner that scores heights above the agent's ground (one geometry for the crop, the descriptor and the
/// plan) declares `static constexpr bool takes_ground = true;` and offers
/// `p.plan(object_C, T_antenna_camera, ground_C, confidence)` -> Plan<float> instead; the agent then calls that
/// overload with its fixed or estimated ground, the other never. Declared, the overload must match (a typo fails
/// here, never falls back), and `takes_ground` must be a bool constant. A planner with a matching ground
/// overload that declares nothing is refused too: say `takes_ground = false` to have the agent ignore it.
/// A planner that runs its loops under the agent's execution policy declares `takes_execution = true` in the
/// same way (core/execution.hpp) and offers that overload with a policy as its last argument, for Sequential
/// and Threads; its plans must be the same for every policy. HapticPlanner does.
template <class P>
concept ProbePlanner = ((detail::DeclaresGround<P> && detail::PlansAboveGround<P>) ||
                        (detail::DeclaresNoGround<P> && detail::PlansWithoutGround<P>) ||
                        (!detail::DeclaresTakesGround<P> && detail::PlansWithoutGround<P> &&
                         !detail::PlansAboveGround<P>)) &&
                       detail::PlannerDeclaresItsExecution<P>;

/// Whether the agent hands planner P its ground (P declares takes_ground = true).
template <ProbePlanner P>
inline constexpr bool planner_takes_ground_v = detail::DeclaresGround<P>;
/// Whether the agent hands planner P its execution policy (P declares takes_execution = true).
template <ProbePlanner P>
inline constexpr bool planner_takes_execution_v = DeclaresExecution<P>;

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
