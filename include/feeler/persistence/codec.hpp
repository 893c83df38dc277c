// The memory journal's bytes: the header and the CRC-checked, length-prefixed frames, encoded and decoded side by
// side, with every rule an event must meet (paper II.D persistence; docs/journal.md). The reader (reader.hpp) adds
// the rules of a history; the fleet's messages are frames of this codec.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/persistence/crc32.hpp"
#include "feeler/persistence/detail/bytes.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/format.hpp"
#include "feeler/persistence/verdict.hpp"

namespace feeler {

// ---- header -------------------------------------------------------------------------------------------------

/// A header for `f` (checked: check_format), of format `version` (this build writes kJournalVersion; tests make
/// older ones).
inline std::vector<unsigned char> encode_header(const JournalFormat& f, std::uint32_t version = kJournalVersion) {
  namespace L = journal_layout;
  detail::check_format(f);
  std::vector<unsigned char> out(L::kMagic, L::kMagic + 8);
  detail::ByteWriter w{out};
  w.u32(version);
  w.u32(0);  // the length, patched below
  w.u32(static_cast<std::uint32_t>(f.dimension));
  for (const std::string* s :
       {&f.layout, &f.metric, &f.metric_settings, &f.similarity, &f.similarity_settings, &f.origin})
    w.text32(*s);
  w.patch_u32(L::kLengthAt, static_cast<std::uint32_t>(out.size() + 4));
  w.u32(crc32(out.data(), out.size()));
  return out;
}

/// What decoding a header found.
struct HeaderDecode {
  std::optional<JournalFormat> format{};  ///< the fields, when the header is valid
  std::uint32_t version = 0;              ///< what the version field says (0 when there is none)
  std::size_t bytes = 0;                  ///< the header's length
  JournalVerdict refusal{};               ///< Refused, with the byte and the reason, when it is not valid
};

inline HeaderDecode decode_header(std::span<const unsigned char> bytes) {
  namespace L = journal_layout;
  HeaderDecode r;
  const auto refuse = [&](std::uint64_t at, std::string why) {
    r.refusal = {JournalVerdict::Kind::Refused, at, std::move(why)};
    return r;
  };
  const unsigned char* p = bytes.data();
  const std::size_t size = bytes.size();
  if (size < L::kHeaderFixedBytes || std::memcmp(p, L::kMagic, 8) != 0)
    return refuse(0, size >= 8 && std::memcmp(p, L::kMagic, 8) == 0 ? "too short for a memory journal header"
                                                                    : "not a feeler memory journal (bad magic)");
  r.version = detail::get_u32(p + L::kVersionAt);
  if (r.version == 1)
    return refuse(L::kVersionAt,
                  "a format 1 memory journal; this build writes format 3: convert it once with "
                  "feeler::migrate_journal_v1 (the original is kept beside it as '<path>.v1')");
  if (r.version < kOldestReadableJournalVersion || r.version > kJournalVersion)
    return refuse(L::kVersionAt, "format version " + std::to_string(r.version) + "; this build reads formats " +
                                     std::to_string(kOldestReadableJournalVersion) + " to " +
                                     std::to_string(kJournalVersion));
  const std::uint32_t length = detail::get_u32(p + L::kLengthAt);
  if (length < L::kMinHeaderBytes || length > L::kMaxHeaderBytes || length > size)
    return refuse(L::kLengthAt, "header length " + std::to_string(length) + " is impossible or beyond the file");
  if (crc32(p, length - 4) != detail::get_u32(p + length - 4)) return refuse(0, "header is damaged (CRC mismatch)");
  detail::ByteReader h{p, length - 4, L::kDimensionAt};
  JournalFormat f;
  f.dimension = h.u32();
  if (f.dimension == 0 || f.dimension > kMaxJournalDimension)
    return refuse(L::kDimensionAt,
                  "header: dimension " + std::to_string(f.dimension) + " is outside the format's [1, 2^24 - 1]");
  for (std::string* s : {&f.layout, &f.metric, &f.metric_settings, &f.similarity, &f.similarity_settings})
    *s = h.text32(kMaxHeaderTextBytes);
  f.origin = h.text32(kMaxOriginBytes);
  if (!h.ok || h.at != length - 4) return refuse(0, "header fields do not fit its length");
  if (f.layout.empty() || f.metric.empty()) return refuse(0, "header names no layout or no metric");
  if (f.origin.empty()) return refuse(0, "header names no origin");
  r.format = std::move(f);
  r.bytes = length;
  return r;
}

// ---- events -------------------------------------------------------------------------------------------------

/// Why `e` cannot be a journal event of a `dimension`-value journal ("" when it can): the rules every reader
/// applies to one event (kinds, labels, sources, names, clock range, ids, values). A history's own rules (ids
/// increase, a relabel names a live record) are the reader's.
inline std::string event_problem(const JournalEvent& e, std::size_t dimension) {
  using K = JournalEvent::Kind;
  const unsigned kind = static_cast<unsigned>(e.kind);
  if (kind < 1 || kind > JournalEvent::kLastKind) return "record has unknown type " + std::to_string(kind);
  if (e.kind == K::Evidence) {
    if (const std::string p = detail::evidence_problem(evidence_of(e)); !p.empty()) return "evidence: " + p;
    if (!detail::name_fits(e.time.origin)) return "evidence without the origin of its clock";
    if (!in_event_time_range(e.time)) return "evidence at a clock reading beyond the format's range";
    if (e.evidence.record) {
      if (!detail::name_fits(e.origin) || e.origin_id == kLastRecordId)
        return "evidence names its record without a valid identity";
    } else if (!e.origin.empty() || e.id != 0 || e.origin_id != 0) {
      return "evidence without a record names one";
    }
    return {};
  }
  if (!is_record_label(e.label)) return "record has invalid label " + std::to_string(static_cast<unsigned>(e.label));
  if (!is_valid(e.source)) return "record has invalid source " + std::to_string(static_cast<unsigned>(e.source));
  if (e.kind == K::ReserveIds) return {};
  if (!detail::name_fits(e.origin) || !detail::name_fits(e.time.origin))
    return "record without its origin or its clock's origin (1 to 255 bytes each)";
  if (!in_event_time_range(e.time))
    return "record at clock reading " + std::to_string(e.time.wall_ns) + " ns, beyond the format's range";
  if (e.origin_id == kLastRecordId) return "record's origin id 2^64-1 leaves no id for the next";
  if (std::isnan(e.timestamp_s)) return "record's timestamp_s is NaN";
  if (e.kind != K::Add) return {};
  if (e.id == kLastRecordId) return "record id 2^64-1 leaves no id for the next";
  if (e.descriptor.size() != dimension)
    return "an Add holds " + std::to_string(e.descriptor.size()) + " values, the journal " + std::to_string(dimension);
  for (std::size_t i = 0; i < e.descriptor.size(); ++i)
    if (!detail::storable_value(e.descriptor[i]))
      return "descriptor value " + std::to_string(i) + " is " + std::to_string(e.descriptor[i]) +
             " (values must be finite and at most 1e15 in magnitude)";
  return {};
}

/// Appends the frame of `e` (a ReserveIds needs no names; an Add holds its descriptor). Throws InvalidArgument for
/// what the bytes cannot hold (a name over 255 bytes); the content rules are event_problem's.
inline void append_frame(std::vector<unsigned char>& out, const JournalEvent& e) {
  using K = JournalEvent::Kind;
  const bool evidence = e.kind == K::Evidence;
  FEELER_CHECK(e.origin.size() <= kMaxOriginBytes && e.time.origin.size() <= kMaxOriginBytes, "journal frame",
               "an origin longer than 255 bytes");
  FEELER_CHECK(!evidence || (e.evidence.context.origin.size() <= kMaxOriginBytes &&
                             e.evidence.context.place.size() <= kMaxOriginBytes),
               "journal frame", "a context origin or place longer than 255 bytes");
  const std::size_t start = out.size();
  out.resize(start + 8);  // the length and its CRC, patched below
  detail::ByteWriter w{out};
  w.u8(static_cast<unsigned>(e.kind));
  if (!evidence) {
    w.u8(static_cast<unsigned>(e.label));
    w.u8(static_cast<unsigned>(e.source));
    w.u8(0);
    w.u32(e.relabels);
    w.u64(e.id);
    w.u64(e.origin_id);
    w.f64(e.timestamp_s);
  } else {
    const Evidence& v = e.evidence;
    w.u8(static_cast<unsigned>(v.predicted));
    w.u8(static_cast<unsigned>(v.source));
    w.u8((v.record ? 1u : 0u) | (v.would_act_from_memory ? 2u : 0u));
    w.u8(static_cast<unsigned>(v.outcome));
    w.u8(0), w.u8(0), w.u8(0);
    w.u64(v.record ? e.id : 0);
    w.u64(v.record ? e.origin_id : 0);
    w.f32(v.confidence);
    w.f32(v.novelty);
  }
  w.u64(static_cast<std::uint64_t>(e.time.wall_ns));
  w.u32(e.time.counter);
  w.text8(evidence && !e.evidence.record ? std::string() : e.origin);
  w.text8(e.time.origin);
  if (evidence) {
    w.text8(e.evidence.context.origin);
    w.text8(e.evidence.context.place);
  }
  if (e.kind == K::Add)
    for (float v : e.descriptor) w.f32(v);
  const auto length = static_cast<std::uint32_t>(out.size() - start - 8);
  w.patch_u32(start, length);
  w.patch_u32(start + 4, crc32(out.data() + start, 4));
  w.u32(crc32(out.data() + start + 8, length));
}

inline std::vector<unsigned char> encode_frame(const JournalEvent& e) {
  std::vector<unsigned char> out;
  append_frame(out, e);
  return out;
}

/// What decoding the frame at the front of some bytes found.
struct FrameDecode {
  JournalVerdict::Kind status = JournalVerdict::Kind::Ok;
  std::string reason{};   ///< why it is torn, damaged or refused
  std::size_t bytes = 0;  ///< the whole frame's length (Ok, Damaged; 0 when no length could be trusted)
  JournalEvent event{};   ///< Ok: the event, its descriptor a view of the caller's buffer; Damaged: see `decoded`
  bool decoded = false;   ///< Damaged: the fields decoded to `event`, which is not to be trusted (its CRC failed)
};

namespace detail {
// The fields of a payload into `e`; false when they run past it. An Add's values go to `values`.
inline bool decode_payload(const unsigned char* p, std::size_t length, std::size_t dimension, JournalEvent& e,
                           std::vector<float>& values, std::string& problem) {
  using K = JournalEvent::Kind;
  ByteReader in{p, length};
  const unsigned kind = in.u8();
  e.kind = static_cast<K>(kind);
  if (kind < 1 || kind > JournalEvent::kLastKind)
    return problem = "record has unknown type " + std::to_string(kind), false;
  if (e.kind != K::Evidence) {
    e.label = static_cast<Label>(in.u8());
    e.source = static_cast<Source>(in.u8());
    in.u8();
    e.relabels = in.u32();
    e.id = in.u64();
    e.origin_id = in.u64();
    e.timestamp_s = in.f64();
  } else {
    Evidence& v = e.evidence;
    v.predicted = static_cast<Label>(in.u8());
    v.source = static_cast<EvidenceSource>(in.u8());
    const unsigned flags = in.u8();
    v.outcome = static_cast<Label>(in.u8());
    in.u8(), in.u8(), in.u8();
    e.id = in.u64();
    e.origin_id = in.u64();
    v.confidence = in.f32();
    v.novelty = in.f32();
    if (flags > 3) return problem = "evidence has unknown flags " + std::to_string(flags), false;
    v.would_act_from_memory = (flags & 2u) != 0;
    if (flags & 1u) v.record = e.id;
  }
  e.time.wall_ns = static_cast<std::int64_t>(in.u64());
  e.time.counter = in.u32();
  e.origin = in.text8();
  e.time.origin = in.text8();
  if (e.kind == K::Evidence) {
    e.evidence.context.origin = in.text8();
    e.evidence.context.place = in.text8();
    e.evidence.time = e.time;
  }
  if (!in.ok) return problem = "record's fields run past its length", false;
  const std::size_t want = e.kind == K::Add ? 4 * dimension : 0;
  if (length - in.at != want)
    return problem = "record length does not match its type and the journal's dimension", false;
  if (e.kind == K::Add) {
    values.resize(dimension);
    for (std::size_t i = 0; i < dimension; ++i) values[i] = in.f32();
    e.descriptor = values;
  }
  return true;
}
}  // namespace detail

/// Decodes the frame at the front of `rest`, the bytes of a `dimension`-value journal of format `version` from
/// that frame to the end of the file (or of a message). An incomplete frame or a zero-filled rest is Torn; a
/// complete frame failing its payload CRC is Damaged when it is the last one, Refused otherwise; a frame whose
/// CRCs hold but whose event breaks a rule is Refused.
inline FrameDecode decode_frame(std::span<const unsigned char> rest, std::size_t dimension, std::uint32_t version,
                                std::vector<float>& values) {
  namespace L = journal_layout;
  using V = JournalVerdict::Kind;
  FrameDecode d;
  const auto end = [&](V status, std::string why) {
    d.status = status;
    d.reason = std::move(why);
    return d;
  };
  const unsigned char* f = rest.data();
  const std::size_t left = rest.size();
  if (left < 8)
    return end(V::Torn, detail::all_zero(f, left)
                            ? "zero-filled tail of " + std::to_string(left) + " bytes"
                            : "torn tail: " + std::to_string(left) + " bytes, too short for a frame");
  const std::uint32_t len = detail::get_u32(f);
  if (crc32(f, 4) != detail::get_u32(f + 4)) {
    if (detail::all_zero(f, left))  // pre-allocated, never written: a power cut after the size grew
      return end(V::Torn, "zero-filled tail of " + std::to_string(left) + " bytes (a write that never finished)");
    return end(V::Refused, "frame length damaged (CRC mismatch); the " + std::to_string(left) +
                               " bytes from here cannot be checked");
  }
  if (len < L::kMinPayloadBytes || len > L::max_payload_bytes(dimension))
    return end(V::Refused, "frame has an impossible length " + std::to_string(len));
  if (left < len + L::kFrameOverhead)
    return end(V::Torn, "torn tail: an incomplete final frame (" + std::to_string(left) + " of " +
                            std::to_string(len + L::kFrameOverhead) + " bytes)");
  d.bytes = len + L::kFrameOverhead;
  const unsigned char* p = f + 8;
  std::string problem;
  if (crc32(p, len) != detail::get_u32(p + len)) {
    if (left != d.bytes) return end(V::Refused, "frame payload damaged (CRC mismatch)");
    d.decoded = detail::decode_payload(p, len, dimension, d.event, values, problem);
    return end(V::Damaged, "frame payload damaged (CRC mismatch): a complete final frame failing its CRC");
  }
  if (!detail::decode_payload(p, len, dimension, d.event, values, problem)) return end(V::Refused, problem);
  if (d.event.kind == JournalEvent::Kind::Evidence && version < 3)
    return end(V::Refused, "an Evidence event in a format " + std::to_string(version) + " journal");
  if (std::string why = event_problem(d.event, dimension); !why.empty()) return end(V::Refused, why);
  return d;
}

}  // namespace feeler
