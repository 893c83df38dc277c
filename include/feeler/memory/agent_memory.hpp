// The contract of the agent's memory slot (paper Fig. 3: recall, learn, correct), here so that what fills it
// (memory/, and the journal's replay in persistence/) can name it without including agent/.
#pragma once

#include <concepts>
#include <span>

#include "feeler/core/label.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// The memory slot: what Memory and PersistentMemory offer.
///   - `m.layout()`: the descriptor layout its records have (the agent checks it against its descriptor's);
///   - `m.recall(descriptor)` -> Recall; `m.add(descriptor, label, time_s, source)` -> AddResult;
///   - `m.relabel(id, label, time_s, source)`: a correction of a stored record.
template <class M>
concept AgentMemory = requires(M& m, const M& cm, std::span<const float> d, RecordId id, Label l, double t, Source s) {
  { cm.layout() } -> std::convertible_to<const DescriptorLayout&>;
  { cm.recall(d) } -> std::same_as<Recall>;
  { m.add(d, l, t, s) } -> std::same_as<AddResult>;
  m.relabel(id, l, t, s);
};

}  // namespace feeler
