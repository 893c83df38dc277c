// One event of a memory's history as the journal holds it: an Add, a Relabel, a Remove, a ReserveIds or, in
// format 3, an Evidence (paper II.D persistence; docs/journal.md "Events").
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "feeler/core/label.hpp"
#include "feeler/memory/event_time.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// One decoded frame. For an Evidence event, `id` is the record the probe added (when `evidence.record` is set),
/// `origin` and `origin_id` that record's identity, `time` the evidence's clock reading, and `evidence` the rest;
/// evidence_event() and evidence_of() keep the two views in step.
struct JournalEvent {
  enum class Kind : unsigned char { Add = 1, Relabel = 2, Remove = 3, ReserveIds = 4, Evidence = 5 };
  static constexpr unsigned kLastKind = static_cast<unsigned>(Kind::Evidence);
  Kind kind = Kind::Add;
  std::uint64_t offset = 0;  ///< byte offset of the frame in the file
  RecordId id = 0;           ///< the record in this memory (ReserveIds: the next id to hand out)
  Label label = Label::NotTraversable;
  Source source = Source::Probe;
  std::uint32_t relabels = 0;
  double timestamp_s = 0.0;             ///< the caller's clock
  std::string origin{};                 ///< the robot that made the record
  RecordId origin_id = 0;               ///< its id there (== id for a record made here)
  EventTime time{};                     ///< when this event happened
  std::span<const float> descriptor{};  ///< Add only; valid during the visitor call
  Evidence evidence{};                  ///< Evidence only
};

inline const char* to_string(JournalEvent::Kind k) {
  switch (k) {
    case JournalEvent::Kind::Add:
      return "add";
    case JournalEvent::Kind::Relabel:
      return "relabel";
    case JournalEvent::Kind::Remove:
      return "remove";
    case JournalEvent::Kind::ReserveIds:
      return "reserve_ids";
    case JournalEvent::Kind::Evidence:
      return "evidence";
  }
  return "invalid";
}

/// The journal event of `e`; `record_origin` and `record_origin_id` name the record `e.record` is (ignored without
/// one).
inline JournalEvent evidence_event(const Evidence& e, std::string record_origin = {}, RecordId record_origin_id = 0) {
  JournalEvent j{.kind = JournalEvent::Kind::Evidence, .time = e.time, .evidence = e};
  if (e.record) {
    j.id = *e.record;
    j.origin = std::move(record_origin);
    j.origin_id = record_origin_id;
  }
  j.evidence.time = e.time;
  return j;
}

/// The Evidence an Evidence event holds, with its record and clock reading.
inline Evidence evidence_of(const JournalEvent& j) {
  Evidence e = j.evidence;
  e.time = j.time;
  if (e.record) e.record = j.id;
  return e;
}

}  // namespace feeler
