// Byte layout of the memory journal: header and CRC-checked, length-prefixed frames (paper II.D persistence).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "feeler/memory/detail/crc32.hpp"

namespace feeler::detail {

// Header, 128 bytes: magic[8] "FEELERMJ", u32 version, u32 dim, u32 layout code, u32 reserved (0),
// char metric[32], char layout_tag[64] (both NUL padded), u32 crc32 of bytes [0,120), u32 reserved (0).
inline constexpr unsigned char kJournalMagic[8] = {'F', 'E', 'E', 'L', 'E', 'R', 'M', 'J'};
inline constexpr std::uint32_t kJournalVersion = 1;
inline constexpr std::size_t kHeaderBytes = 128;
inline constexpr std::size_t kMetricNameBytes = 32;
inline constexpr std::size_t kLayoutTagBytes = 64;
inline constexpr std::size_t kHeaderCrcAt = 120;

// Frame: u32 payload length, u32 crc32 of those 4 bytes, payload, u32 crc32 of the payload.
// A separate CRC on the length lets a damaged length be told apart from a torn tail.
inline constexpr std::size_t kFrameOverhead = 12;

// Payload: u8 type, u8 label, u8 source, u8 reserved, u32 relabels, u64 id, f64 timestamp_s,
// then dim x f32 for Add only.
enum class FrameType : unsigned char { Add = 1, Relabel = 2, Remove = 3, ReserveIds = 4 };
inline constexpr std::size_t kPayloadFixedBytes = 24;

inline void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
inline void put_u64(std::vector<unsigned char>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
inline void put_f32(std::vector<unsigned char>& out, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(out, v);
}
inline void put_f64(std::vector<unsigned char>& out, double f) {
  std::uint64_t v;
  std::memcpy(&v, &f, 8);
  put_u64(out, v);
}
inline std::uint32_t get_u32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline float get_f32(const unsigned char* p) {
  const std::uint32_t v = get_u32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}
inline double get_f64(const unsigned char* p) {
  const std::uint64_t v = get_u64(p);
  double f;
  std::memcpy(&f, &v, 8);
  return f;
}

inline std::vector<unsigned char> encode_header(std::uint32_t dim, std::uint32_t layout, const std::string& metric,
                                                const std::string& layout_tag) {
  std::vector<unsigned char> h(kJournalMagic, kJournalMagic + 8);
  put_u32(h, kJournalVersion);
  put_u32(h, dim);
  put_u32(h, layout);
  put_u32(h, 0);
  for (std::size_t i = 0; i < kMetricNameBytes; ++i)
    h.push_back(i < metric.size() ? static_cast<unsigned char>(metric[i]) : 0);
  for (std::size_t i = 0; i < kLayoutTagBytes; ++i)
    h.push_back(i < layout_tag.size() ? static_cast<unsigned char>(layout_tag[i]) : 0);
  put_u32(h, crc32(h.data(), h.size()));
  put_u32(h, 0);
  return h;
}

/// Wraps a payload into a frame.
inline std::vector<unsigned char> encode_frame(const std::vector<unsigned char>& payload) {
  std::vector<unsigned char> f;
  f.reserve(payload.size() + kFrameOverhead);
  put_u32(f, static_cast<std::uint32_t>(payload.size()));
  put_u32(f, crc32(f.data(), 4));
  f.insert(f.end(), payload.begin(), payload.end());
  put_u32(f, crc32(payload.data(), payload.size()));
  return f;
}

}  // namespace feeler::detail
