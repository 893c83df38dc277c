// The library's default descriptor: a fixed choice, the same for every input (feeler_evaluate reports it as
// "recommended"; the agent uses it unless told otherwise). docs/decisions.md says how it was chosen.
#pragma once

#include "feeler/descriptor/local_geometry.hpp"

namespace feeler {

/// Local geometry with its default settings, frozen before the simulated proxy test seeds were drawn.
using RecommendedDescriptor = LocalGeometry;
inline constexpr const char* kRecommendedDescriptorName = "local_geometry";

}  // namespace feeler
