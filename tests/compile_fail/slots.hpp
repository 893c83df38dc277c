// Minimal models of every agent slot, for the compile-fail cases: each case breaks one of them.
#pragma once
#include <feeler/agent/agent.hpp>

namespace slots {
using namespace feeler;

struct TinyDescriptor {  // a Descriptor: one value, the point count
  DescriptorLayout layout_ = DescriptorLayout::plain(1);
  const DescriptorLayout& layout() const { return layout_; }
  template <PointCloud C>
  void describe(const C& cloud, std::span<float> out) const {
    out[0] = static_cast<float>(feeler::size(cloud));
  }
};

struct NoProbePlanner {  // a ProbePlanner that never plans
  Plan<float> plan(const Cloud<float>&, const Isometry3<float>&, float) const { return {}; }
};

struct RefuseExecutor {  // a ProbeExecutor that never moves
  template <AntennaDriver D>
  ProbeResult execute(D&, const Plan<float>&) const {
    return {};
  }
};

struct NeverGate {  // a TraversalGate that never opens
  void start(const Gist&, double) {}
  bool update(const Gist&, double) { return false; }
  double reference() const { return 0; }
};

struct TrustNothing {  // a ReliabilityModel that never lets memory act
  ReliabilityVerdict judge(const ContextKey&, const Recall&) const { return {}; }
  void observe(const Evidence&) {}
};

struct StillDriver {  // an AntennaDriver
  MoveResult move_to(const JointTarget&) { return MoveResult::reached(); }
};
}  // namespace slots
