// What a compacted journal holds (paper II.D persistence; docs/journal.md "Compaction"): the one definition,
// used by PersistentMemory::compact, by its rewrite after a failed sync, and so by `feeler_memory compact`.
#pragma once

#include <vector>

#include "feeler/memory/record.hpp"
#include "feeler/memory/store.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/replay.hpp"

namespace feeler {

/// The record events of a compaction of `memory` (a Memory) whose ledger is `ledger`: a ReserveIds with the next
/// id (so retired ids stay retired), then one Add per live record in id order with its current label, relabel
/// count, source, timestamp, origin, origin id and the clock reading of its current label. The history of
/// corrections and removals is dropped; Evidence events are history the reliability model needs and are kept
/// after these, in their order. Descriptor views point into `memory`.
template <class MemoryT>
std::vector<JournalEvent> compaction_events(const MemoryT& memory, const JournalLedger& ledger) {
  const RecordStore& st = memory.store();
  std::vector<JournalEvent> events;
  events.reserve(st.size() + 1);
  events.push_back(JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = memory.next_id()});
  for (std::size_t s = 0; s < st.slots(); ++s) {
    if (!st.alive(s)) continue;
    const Provenance& p = st.provenance(s);
    const auto info = ledger.info(p.id);
    FEELER_ASSERT(info.has_value());
    events.push_back(JournalEvent{.kind = JournalEvent::Kind::Add,
                                  .id = p.id,
                                  .label = st.label(s),
                                  .source = p.source,
                                  .relabels = p.relabels,
                                  .timestamp_s = p.timestamp_s,
                                  .origin = info->origin,
                                  .origin_id = info->origin_id,
                                  .time = info->label_time,
                                  .descriptor = {st.descriptor(s), st.dim()}});
  }
  return events;
}

}  // namespace feeler
