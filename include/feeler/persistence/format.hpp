// The memory journal's format, format 3, defined once: what a header names, the versions this build reads, and
// every bound a reader and a writer share (paper II.D persistence; the byte layout is in docs/journal.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "feeler/core/check.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/store.hpp"

namespace feeler {

/// What a journal is for. A file made for another descriptor layout, metric or similarity, or by another
/// robot, is refused; the settings texts are written down and reported, not compared.
struct JournalFormat {
  std::size_t dimension = 0;
  std::string layout;  ///< the descriptor's DescriptorLayout::id()
  std::string metric;  ///< a Metric's `name`
  std::string metric_settings{};
  std::string similarity{};  ///< a Similarity's `name`
  std::string similarity_settings{};
  std::string origin = "local";  ///< the writing robot's name (1 to kMaxOriginBytes bytes)

  friend bool operator==(const JournalFormat&, const JournalFormat&) = default;
};

/// The format this build writes. Format 2 (the same header and record events, no Evidence) is read as it is and
/// converted when opened for writing; format 1 is converted once by migrate_journal_v1.
inline constexpr std::uint32_t kJournalVersion = 3;
inline constexpr std::uint32_t kOldestReadableJournalVersion = 2;

inline constexpr std::size_t kMaxOriginBytes = 255;        ///< robot names, place keys: a u8 length
inline constexpr std::size_t kMaxHeaderTextBytes = 65535;  ///< any one header text (a layout id is far below it)
inline constexpr std::size_t kMaxJournalDimension =
    (std::size_t{1} << 24) - 1;  ///< 64 MiB per Add: a bound, not a goal

namespace journal_layout {
// Header: magic[8], u32 version, u32 header length (all of it, CRC included), u32 dimension, six texts (u32 length
// + bytes: layout, metric, metric settings, similarity, similarity settings, origin), u32 crc32 of what precedes.
inline constexpr unsigned char kMagic[8] = {'F', 'E', 'E', 'L', 'E', 'R', 'M', 'J'};
inline constexpr std::size_t kVersionAt = 8;
inline constexpr std::size_t kLengthAt = 12;
inline constexpr std::size_t kDimensionAt = 16;
inline constexpr std::size_t kHeaderFixedBytes = 20;
inline constexpr std::size_t kHeaderTexts = 6;
inline constexpr std::size_t kMinHeaderBytes = kHeaderFixedBytes + kHeaderTexts * 4 + 4;
inline constexpr std::size_t kMaxHeaderBytes = kMinHeaderBytes + 5 * kMaxHeaderTextBytes + kMaxOriginBytes;

// Frame: u32 payload length, u32 crc32 of those 4 bytes, payload, u32 crc32 of the payload. The CRC on the length
// tells a damaged length from a torn tail.
inline constexpr std::size_t kFrameOverhead = 12;
/// Every payload begins with 44 fixed bytes, then short texts (u8 length + bytes): record events two (the
/// record's origin, the clock's origin), Evidence four (the record's origin, the clock's, the context's origin,
/// the place); an Add ends with its dimension of f32 values.
inline constexpr std::size_t kPayloadFixedBytes = 44;
inline constexpr std::size_t kShortTextMaxBytes = 1 + kMaxOriginBytes;
inline constexpr std::size_t kRecordEventTexts = 2;
inline constexpr std::size_t kEvidenceTexts = 4;
inline constexpr std::size_t kMinPayloadBytes = kPayloadFixedBytes + kRecordEventTexts;

/// The longest payload a journal of `dimension` may hold: the one bound on a frame's length.
constexpr std::size_t max_payload_bytes(std::size_t dimension) {
  return kPayloadFixedBytes +
         std::max(kRecordEventTexts * kShortTextMaxBytes + 4 * dimension, kEvidenceTexts * kShortTextMaxBytes);
}
static_assert(max_payload_bytes(kMaxJournalDimension) + kFrameOverhead < (std::size_t{1} << 32),
              "a frame's length is a u32");
}  // namespace journal_layout

namespace detail {

inline bool name_fits(const std::string& s) { return !s.empty() && s.size() <= kMaxOriginBytes; }

/// Throws InvalidArgument unless a journal can be written for `f`.
inline void check_format(const JournalFormat& f) {
  FEELER_CHECK(f.dimension > 0 && f.dimension <= kMaxJournalDimension, "JournalFormat",
               "dimension must be in [1, 2^24 - 1], got " + std::to_string(f.dimension));
  FEELER_CHECK(!f.layout.empty() && !f.metric.empty(), "JournalFormat", "the layout and the metric must be named");
  for (const std::string* s : {&f.layout, &f.metric, &f.metric_settings, &f.similarity, &f.similarity_settings})
    FEELER_CHECK(s->size() <= kMaxHeaderTextBytes, "JournalFormat", "a header text is longer than 65535 bytes");
  FEELER_CHECK(name_fits(f.origin), "JournalFormat", "origin must be 1 to 255 bytes");
}

/// Why an Evidence cannot be journalled ("" when it can): the fields' ranges and the format's name lengths.
inline std::string evidence_problem(const Evidence& e) {
  if (!name_fits(e.context.origin)) return "the context's origin must be 1 to 255 bytes";
  if (e.context.place.size() > kMaxOriginBytes) return "the place key must be at most 255 bytes";
  if (e.predicted != Label::Traversable && e.predicted != Label::NotTraversable && e.predicted != Label::Unknown)
    return "the predicted label must be Traversable, NotTraversable or Unknown";
  if (!is_record_label(e.outcome)) return "the outcome must be Traversable or NotTraversable";
  if (!is_valid(e.source)) return "the source must be Probe, Exploration or Stuck";
  if (!(e.confidence >= 0.0f && e.confidence <= 1.0f)) return "the confidence must be in [0, 1]";
  if (!(e.novelty >= 0.0f)) return "the novelty must be >= 0 (or +inf)";
  if (e.record && *e.record == kLastRecordId) return "record id 2^64-1 is never handed out";
  return {};
}

/// Descriptor values a record may hold (memory/store.hpp's rule, which every reader applies to stored values).
inline bool storable_value(float v) { return std::isfinite(v) && std::fabs(v) <= kMaxDescriptorMagnitude; }

}  // namespace detail

}  // namespace feeler
