// Little-endian appends and bounded reads for the journal codec (paper II.D persistence).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace feeler::detail {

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
  void text32(const std::string& s) {  ///< u32 length, then the bytes
    u32(static_cast<std::uint32_t>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
  }
  void text8(const std::string& s) {  ///< u8 length, then the bytes (the caller checked the size)
    u8(static_cast<unsigned>(s.size()));
    out.insert(out.end(), s.begin(), s.end());
  }
  void patch_u32(std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(v >> (8 * i));
  }
};

/// Reads that never run past the end: a short read clears `ok` and returns 0 or "".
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
  std::string bytes(std::size_t n) {
    if (!has(n)) return {};
    std::string s(reinterpret_cast<const char*>(p + at), n);
    at += n;
    return s;
  }
  std::string text32(std::size_t max_bytes) {
    const std::uint32_t n = u32();
    if (n > max_bytes) ok = false;
    return ok ? bytes(n) : std::string();
  }
  std::string text8() { return bytes(u8()); }
};

inline std::uint32_t get_u32(const unsigned char* p) { return ByteReader{p, 4}.u32(); }

inline bool all_zero(const unsigned char* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (p[i] != 0) return false;
  return true;
}

}  // namespace feeler::detail
