// CRC-32 (IEEE 802.3, reflected 0xEDB88320) for the memory journal's frames and the fleet's message fingerprint
// (paper II.D persistence). Written here because none of feeler's dependencies provides one (zlib is not one).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace feeler {

namespace detail {
inline const std::array<std::uint32_t, 256>& crc32_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}
}  // namespace detail

/// crc32("123456789") == 0xCBF43926; `crc` continues an earlier sum.
inline std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0) {
  const auto& t = detail::crc32_table();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = t[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace feeler
