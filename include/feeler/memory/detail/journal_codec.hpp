// Byte layout of the memory journal, format 2: the header and the CRC-checked, length-prefixed frames, with
// the encoder and the decoder of each side by side (paper II.D persistence; docs/decisions.md "Journal").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/memory/detail/crc32.hpp"

namespace feeler::detail {

inline constexpr unsigned char kJournalMagic[8] = {'F', 'E', 'E', 'L', 'E', 'R', 'M', 'J'};
inline constexpr std::uint32_t kJournalVersion = 2;

/// Little-endian appends.
struct ByteWriter {
  std::vector<unsigned char>& out;
  void u8(unsigned v) { out.push_back(static_cast<unsigned char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void f32(float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    u32(v);
  }
  void f64(double f) {
    std::uint64_t v;
    std::memcpy(&v, &f, 8);
    u64(v);
  }
  /// u32 length, then the bytes.
  void text(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
  }
};

/// Little-endian reads that never run past the end: a short read sets `ok` to false and returns 0.
struct ByteReader {
  const unsigned char* p;
  std::size_t size;
  std::size_t at = 0;
  bool ok = true;

  bool has(std::size_t n) {
    if (size - at < n) ok = false;
    return ok;
  }
  unsigned u8() { return has(1) ? p[at++] : 0u; }
  std::uint32_t u32() {
    if (!has(4)) return 0;
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | p[at + static_cast<std::size_t>(i)];
    at += 4;
    return v;
  }
  std::uint64_t u64() {
    if (!has(8)) return 0;
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[at + static_cast<std::size_t>(i)];
    at += 8;
    return v;
  }
  float f32() {
    const std::uint32_t v = u32();
    float f;
    std::memcpy(&f, &v, 4);
    return f;
  }
  double f64() {
    const std::uint64_t v = u64();
    double f;
    std::memcpy(&f, &v, 8);
    return f;
  }
  std::string text(std::size_t max_bytes) {
    const std::uint32_t n = u32();
    if (n > max_bytes) ok = false;
    if (!ok || !has(n)) return {};
    std::string s(reinterpret_cast<const char*>(p + at), n);
    at += n;
    return s;
  }
};

inline std::uint32_t get_u32(const unsigned char* p) { return ByteReader{p, 4}.u32(); }

// ---- header -----------------------------------------------------------------------------------------------
// magic[8], u32 version, u32 header length in bytes (all of it, CRC included), u32 dimension, then six texts
// (u32 length + bytes): descriptor layout id, metric name, metric settings, similarity name, similarity
// settings, origin (the writing robot's name); then u32 crc32 of every byte before it.
inline constexpr std::size_t kHeaderVersionAt = 8;  // after the magic
inline constexpr std::size_t kHeaderLengthAt = 12;
inline constexpr std::size_t kHeaderDimensionAt = 16;
inline constexpr std::size_t kHeaderFixedBytes = 20;    // magic, version, length, dimension
inline constexpr std::size_t kMaxHeaderText = 1 << 16;  // any one text; a layout id is well under it
inline constexpr std::size_t kMaxHeaderBytes = 7 * kMaxHeaderText;

struct JournalHeaderFields {
  std::uint32_t dimension = 0;
  std::string layout, metric, metric_settings, similarity, similarity_settings, origin;
};

inline std::vector<unsigned char> encode_header(const JournalHeaderFields& h) {
  std::vector<unsigned char> out(kJournalMagic, kJournalMagic + 8);
  ByteWriter w{out};
  w.u32(kJournalVersion);
  w.u32(0);  // length, patched below
  w.u32(h.dimension);
  for (const std::string* s :
       {&h.layout, &h.metric, &h.metric_settings, &h.similarity, &h.similarity_settings, &h.origin})
    w.text(*s);
  const auto total = static_cast<std::uint32_t>(out.size() + 4);
  for (int i = 0; i < 4; ++i)
    out[kHeaderLengthAt + static_cast<std::size_t>(i)] = static_cast<unsigned char>(total >> (8 * i));
  w.u32(crc32(out.data(), out.size()));
  return out;
}

/// What decoding a header found: the fields and its length, or an error and whether the file is a journal of
/// another version (then `version` says which).
struct HeaderDecode {
  std::optional<JournalHeaderFields> fields;
  std::size_t bytes = 0;
  std::uint32_t version = 0;
  std::string error;
};

inline HeaderDecode decode_header(const unsigned char* p, std::size_t size) {
  HeaderDecode r;
  if (size < kHeaderFixedBytes) return r.error = "too short for a memory journal header", r;
  if (std::memcmp(p, kJournalMagic, kHeaderVersionAt) != 0)
    return r.error = "not a feeler memory journal (bad magic)", r;
  ByteReader in{p, size, kHeaderVersionAt};
  r.version = in.u32();
  if (r.version != kJournalVersion) return r.error = "unsupported version", r;
  const std::uint32_t length = in.u32();
  if (length < kHeaderFixedBytes + 6 * 4 + 4 || length > kMaxHeaderBytes || length > size)
    return r.error = "header length " + std::to_string(length) + " is impossible or beyond the file", r;
  if (crc32(p, length - 4) != get_u32(p + length - 4)) return r.error = "header is damaged (CRC mismatch)", r;
  ByteReader h{p, length - 4, kHeaderDimensionAt};
  JournalHeaderFields f;
  f.dimension = h.u32();
  for (std::string* s : {&f.layout, &f.metric, &f.metric_settings, &f.similarity, &f.similarity_settings, &f.origin})
    *s = h.text(kMaxHeaderText);
  if (!h.ok || h.at != length - 4) return r.error = "header fields do not fit its length", r;
  r.fields = std::move(f);
  r.bytes = length;
  return r;
}

// ---- frames -----------------------------------------------------------------------------------------------
// u32 payload length, u32 crc32 of those 4 bytes, payload, u32 crc32 of the payload. A separate CRC on the
// length lets a damaged length be told apart from a torn tail.
inline constexpr std::size_t kFrameOverhead = 12;
inline constexpr std::size_t kMaxOriginBytes = 255;  ///< robot names

// Payload: u8 kind, u8 label, u8 source, u8 reserved (0), u32 relabels, u64 id, u64 origin id, f64 timestamp_s,
// u64 clock wall time (ns, as a signed 64-bit value), u32 clock counter, u8 + bytes record origin, u8 + bytes
// clock origin, then dim x f32 for Add only.
inline constexpr std::size_t kPayloadFixedBytes = 44;

/// One event's fields as the frame holds them (the public JournalEvent adds its offset and a descriptor view).
struct EventFields {
  unsigned kind = 0, label = 0, source = 0;
  std::uint32_t relabels = 0;
  std::uint64_t id = 0, origin_id = 0;
  double timestamp_s = 0;
  std::int64_t wall_ns = 0;
  std::uint32_t counter = 0;
  std::string origin, clock_origin;
};

inline void put_origin(ByteWriter& w, const std::string& s) {
  w.u8(static_cast<unsigned>(s.size()));
  w.out.insert(w.out.end(), s.begin(), s.end());
}
inline std::string get_origin(ByteReader& in) {
  const unsigned n = in.u8();
  if (!in.has(n)) return {};
  std::string s(reinterpret_cast<const char*>(in.p + in.at), n);
  in.at += n;
  return s;
}

/// The whole frame of an event; `descriptor` is empty except for an Add.
inline std::vector<unsigned char> encode_frame(const EventFields& e, std::span<const float> descriptor) {
  std::vector<unsigned char> f(8, 0);  // length and its CRC, patched below
  ByteWriter w{f};
  w.u8(e.kind);
  w.u8(e.label);
  w.u8(e.source);
  w.u8(0);
  w.u32(e.relabels);
  w.u64(e.id);
  w.u64(e.origin_id);
  w.f64(e.timestamp_s);
  w.u64(static_cast<std::uint64_t>(e.wall_ns));
  w.u32(e.counter);
  put_origin(w, e.origin);
  put_origin(w, e.clock_origin);
  for (float v : descriptor) w.f32(v);
  const auto length = static_cast<std::uint32_t>(f.size() - 8);
  for (int i = 0; i < 4; ++i) f[static_cast<std::size_t>(i)] = static_cast<unsigned char>(length >> (8 * i));
  const std::uint32_t length_crc = crc32(f.data(), 4);
  for (int i = 0; i < 4; ++i) f[4 + static_cast<std::size_t>(i)] = static_cast<unsigned char>(length_crc >> (8 * i));
  w.u32(crc32(f.data() + 8, length));
  return f;
}

/// Decodes the fields of a payload whose CRC held; returns where the descriptor values begin (the caller checks
/// that what is left matches the kind), or nullopt when the fields run past the payload.
inline std::optional<std::size_t> decode_fields(const unsigned char* p, std::size_t length, EventFields& e) {
  ByteReader in{p, length};
  e.kind = in.u8();
  e.label = in.u8();
  e.source = in.u8();
  in.u8();
  e.relabels = in.u32();
  e.id = in.u64();
  e.origin_id = in.u64();
  e.timestamp_s = in.f64();
  e.wall_ns = static_cast<std::int64_t>(in.u64());
  e.counter = in.u32();
  e.origin = get_origin(in);
  e.clock_origin = get_origin(in);
  if (!in.ok) return std::nullopt;
  return in.at;
}

inline float get_f32(const unsigned char* p) { return ByteReader{p, 4}.f32(); }

}  // namespace feeler::detail
