// The fleet's MQTT message: a short header, then journal frames in the journal's own encoding (format 3's codec),
// each with its origin, origin id and hybrid logical clock (paper II.D, shared across robots; docs/fleet.md).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <feeler/core/label.hpp>
#include <feeler/memory/record.hpp>
#include <feeler/persistence/codec.hpp>
#include <feeler/persistence/crc32.hpp>
#include <feeler/persistence/event.hpp>
#include <feeler/persistence/format.hpp>

namespace feeler::fleet {

/// One shared event: an Add or a Relabel, without the local id (that is each robot's own business).
struct FleetEvent {
  JournalEvent::Kind kind = JournalEvent::Kind::Add;
  Label label = Label::NotTraversable;
  Source source = Source::Probe;
  std::uint32_t relabels = 0;
  double timestamp_s = 0.0;
  std::string origin{};  ///< the robot that first learned the record
  RecordId origin_id = 0;
  EventTime time{};                 ///< when it happened; time.origin is the robot that made this event (its author)
  std::vector<float> descriptor{};  ///< Add only

  /// The journal frame's event under local id `local` (its descriptor views this event).
  JournalEvent journal_event(RecordId local) const {
    return JournalEvent{.kind = kind,
                        .id = local,
                        .label = label,
                        .source = source,
                        .relabels = relabels,
                        .timestamp_s = timestamp_s,
                        .origin = origin,
                        .origin_id = origin_id,
                        .time = time,
                        .descriptor = descriptor};
  }
  static FleetEvent of(const JournalEvent& e) {
    return {.kind = e.kind,
            .label = e.label,
            .source = e.source,
            .relabels = e.relabels,
            .timestamp_s = e.timestamp_s,
            .origin = e.origin,
            .origin_id = e.origin_id,
            .time = e.time,
            .descriptor = {e.descriptor.begin(), e.descriptor.end()}};
  }
};

inline constexpr unsigned char kMessageMagic[4] = {'F', 'L', 'T', '1'};
inline constexpr std::size_t kMessageHeaderBytes = 8;  // magic, u32 format fingerprint

/// What every robot of one fleet must share: dimension, layout, metric and similarity. A message carries its
/// crc32, so a robot with another descriptor refuses it instead of merging values it would misread.
inline std::uint32_t format_fingerprint(const JournalFormat& f) {
  const std::string s = std::to_string(f.dimension) + '\n' + f.layout + '\n' + f.metric + '\n' + f.similarity;
  return crc32(reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

/// The message holding `events`, each as the journal frame it is in its author's journal (local id 0).
inline std::vector<unsigned char> encode_message(std::uint32_t fingerprint, std::span<const FleetEvent> events) {
  std::vector<unsigned char> out(kMessageMagic, kMessageMagic + 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(fingerprint >> (8 * i)));
  for (const FleetEvent& e : events) append_frame(out, e.journal_event(0));
  return out;
}

/// A decoded message, or why it was refused (then `events` is empty: a message is taken whole or not at all).
struct DecodedMessage {
  std::vector<FleetEvent> events;
  std::string error;  ///< empty when it decoded
};

/// Decodes a message for a fleet of `fingerprint` with descriptors of `dim` values. Each frame goes through the
/// journal's own decoder (decode_frame: both CRCs, the length bound, every rule an event meets in a journal, so
/// nothing a journal would refuse is merged), plus the fleet's rules: only Adds and Relabels are shared, with
/// finite timestamps. A message is taken whole or not at all.
inline DecodedMessage decode_message(std::span<const unsigned char> bytes, std::uint32_t fingerprint, std::size_t dim) {
  DecodedMessage m;
  const auto refuse = [&](const std::string& why, std::size_t at) {
    m.events.clear();
    m.error = why + " (at byte " + std::to_string(at) + ")";
    return m;
  };
  const auto u32 = [&](std::size_t at) {
    return std::uint32_t{bytes[at]} | std::uint32_t{bytes[at + 1]} << 8 | std::uint32_t{bytes[at + 2]} << 16 |
           std::uint32_t{bytes[at + 3]} << 24;
  };
  if (bytes.size() < kMessageHeaderBytes || std::memcmp(bytes.data(), kMessageMagic, 4) != 0)
    return refuse("not a feeler fleet message", 0);
  if (u32(4) != fingerprint) return refuse("a message of another descriptor layout, metric or similarity", 4);
  std::size_t off = kMessageHeaderBytes;
  if (off == bytes.size()) return refuse("a message without events", off);
  std::vector<float> values;
  while (off < bytes.size()) {
    const FrameDecode d = decode_frame(bytes.subspan(off), dim, kJournalVersion, values);
    if (d.status != JournalVerdict::Kind::Ok)
      return refuse(
          std::string(d.status == JournalVerdict::Kind::Torn ? "a truncated frame: " : "a bad frame: ") + d.reason,
          off);
    const JournalEvent& j = d.event;
    if (j.kind != JournalEvent::Kind::Add && j.kind != JournalEvent::Kind::Relabel)
      return refuse(
          "an event of kind " + std::to_string(static_cast<unsigned>(j.kind)) + " (the fleet shares adds and relabels)",
          off);
    if (!std::isfinite(j.timestamp_s)) return refuse("a timestamp that is not finite", off);
    m.events.push_back(FleetEvent::of(j));
    off += d.bytes;
  }
  return m;
}

}  // namespace feeler::fleet
