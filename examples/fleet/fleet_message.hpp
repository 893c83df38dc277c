// The fleet's MQTT message: a short header, then journal frames in the journal's own encoding (format 2), each
// with its origin, origin id and hybrid logical clock (paper II.D, shared across robots; docs/fleet.md).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <feeler/core/label.hpp>
#include <feeler/memory/detail/crc32.hpp>
#include <feeler/memory/detail/journal_codec.hpp>
#include <feeler/memory/journal.hpp>
#include <feeler/memory/record.hpp>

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
  return detail::crc32(reinterpret_cast<const unsigned char*>(s.data()), s.size());
}

/// The message holding `events`, each as the journal frame it is in its author's journal (local id 0).
inline std::vector<unsigned char> encode_message(std::uint32_t fingerprint, std::span<const FleetEvent> events) {
  std::vector<unsigned char> out(kMessageMagic, kMessageMagic + 4);
  detail::ByteWriter{out}.u32(fingerprint);
  for (const FleetEvent& e : events) {
    const auto frame = detail::encode_frame(detail::fields_of(e.journal_event(0)), e.descriptor);
    out.insert(out.end(), frame.begin(), frame.end());
  }
  return out;
}

/// A decoded message, or why it was refused (then `events` is empty: a message is taken whole or not at all).
struct DecodedMessage {
  std::vector<FleetEvent> events;
  std::string error;  ///< empty when it decoded
};

/// Decodes a message for a fleet of `fingerprint` with descriptors of `dim` values. Checks what the journal's
/// reader checks (both CRCs, lengths, kinds, labels, sources) plus finite descriptor values and named origins;
/// only Adds and Relabels are shared.
inline DecodedMessage decode_message(std::span<const unsigned char> bytes, std::uint32_t fingerprint, std::size_t dim) {
  using namespace detail;
  DecodedMessage m;
  const auto refuse = [&](const std::string& why, std::size_t at) {
    m.events.clear();
    m.error = why + " (at byte " + std::to_string(at) + ")";
    return m;
  };
  if (bytes.size() < kMessageHeaderBytes || std::memcmp(bytes.data(), kMessageMagic, 4) != 0)
    return refuse("not a feeler fleet message", 0);
  if (get_u32(bytes.data() + 4) != fingerprint)
    return refuse("a message of another descriptor layout, metric or similarity", 4);
  std::size_t off = kMessageHeaderBytes;
  if (off == bytes.size()) return refuse("a message without events", off);
  while (off < bytes.size()) {
    const unsigned char* frame = bytes.data() + off;
    const std::size_t left = bytes.size() - off;
    if (left < kFrameOverhead) return refuse("a truncated frame", off);
    const std::uint32_t len = get_u32(frame);
    if (crc32(frame, 4) != get_u32(frame + 4)) return refuse("a frame length failing its CRC", off);
    if (len < kPayloadFixedBytes || left < len + kFrameOverhead) return refuse("a frame of impossible length", off);
    const unsigned char* p = frame + 8;
    if (crc32(p, len) != get_u32(p + len)) return refuse("a frame failing its CRC", off);
    EventFields f;
    const auto values_at = decode_fields(p, len, f);
    if (!values_at) return refuse("a frame whose fields run past its length", off);
    const auto kind = static_cast<JournalEvent::Kind>(f.kind);
    if (kind != JournalEvent::Kind::Add && kind != JournalEvent::Kind::Relabel)
      return refuse("an event of kind " + std::to_string(f.kind) + " (the fleet shares adds and relabels)", off);
    if (len - *values_at != (kind == JournalEvent::Kind::Add ? 4 * dim : 0))
      return refuse("a frame whose length does not match its kind and the fleet's dimension", off);
    if (!is_record_label(static_cast<Label>(f.label)) || !is_valid(static_cast<Source>(f.source)))
      return refuse("an invalid label or source", off);
    if (f.origin.empty() || f.clock_origin.empty()) return refuse("an event without its origin", off);
    FleetEvent e{.kind = kind,
                 .label = static_cast<Label>(f.label),
                 .source = static_cast<Source>(f.source),
                 .relabels = f.relabels,
                 .timestamp_s = f.timestamp_s,
                 .origin = f.origin,
                 .origin_id = f.origin_id,
                 .time = {f.wall_ns, f.counter, f.clock_origin}};
    for (std::size_t i = 0; i < (kind == JournalEvent::Kind::Add ? dim : 0); ++i) {
      e.descriptor.push_back(get_f32(p + *values_at + 4 * i));
      if (!std::isfinite(e.descriptor.back())) return refuse("a descriptor value that is not finite", off);
    }
    if (!std::isfinite(e.timestamp_s)) return refuse("a timestamp that is not finite", off);
    m.events.push_back(std::move(e));
    off += len + kFrameOverhead;
  }
  return m;
}

}  // namespace feeler::fleet
