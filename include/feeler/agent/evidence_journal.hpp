// What the agent asks of a memory that also keeps its evidence (PersistentMemory's journal): the evidence of each
// probe is written there beside its record and read back into the reliability model when an agent is built on
// it, so the same run gives the same decisions after a restart. A memory without these (Memory<>) keeps none.
#pragma once

#include <concepts>
#include <string>

#include "feeler/memory/evidence.hpp"

namespace feeler {

/// A memory that journals evidence:
///   - `m.add_evidence(evidence, time_s)` -> Evidence: writes it and returns it as written (its context's empty
///     origin filled with the memory's, its clock reading set);
///   - `m.replay_evidence(sink)`: calls `sink(evidence)` for every evidence written so far, in order.
template <class M>
concept EvidenceJournal = requires(M& m, const M& cm, const Evidence& e, double t) {
  { m.add_evidence(e, t) } -> std::convertible_to<Evidence>;
  cm.replay_evidence([](const Evidence&) {});
};

/// A memory that names the robot whose records it holds (the journal's origin): the origin of the agent's context.
template <class M>
concept HasOrigin = requires(const M& m) {
  { m.origin() } -> std::convertible_to<std::string>;
};

}  // namespace feeler
