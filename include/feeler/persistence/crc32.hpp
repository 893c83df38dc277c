// CRC-32 (IEEE 802.3, reflected 0xEDB88320) for the memory journal's frames and the fleet's message fingerprint
// (paper II.D persistence). Written here because none of feeler's dependencies provides one (zlib is not one).
// Eight bytes a step through eight tables ("slicing by 8"): the eight lookups of a step are independent, where
// a byte at a time waits on each lookup in turn. A journal's load spends most of its decoding here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "feeler/persistence/detail/bytes.hpp"

namespace feeler {

namespace detail {
using Crc32Tables = std::array<std::array<std::uint32_t, 256>, 8>;

/// tables[0] is the byte-at-a-time table; tables[s][b] is the CRC of byte b followed by s zero bytes.
inline const Crc32Tables& crc32_tables() {
  static const Crc32Tables tables = [] {
    Crc32Tables t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][i] = c;
    }
    for (std::size_t s = 1; s < 8; ++s)
      for (std::uint32_t i = 0; i < 256; ++i) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
    return t;
  }();
  return tables;
}

}  // namespace detail

/// crc32("123456789") == 0xCBF43926; `crc` continues an earlier sum.
inline std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0) {
  const auto& t = detail::crc32_tables();
  crc = ~crc;
  for (; n >= 8; data += 8, n -= 8) {
    // Little-endian words (the bytes in the CRC's order, on any host).
    const std::uint32_t lo = crc ^ detail::get_u32(data), hi = detail::get_u32(data + 4);
    crc = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^ t[4][lo >> 24] ^ t[3][hi & 0xFFu] ^
          t[2][(hi >> 8) & 0xFFu] ^ t[1][(hi >> 16) & 0xFFu] ^ t[0][hi >> 24];
  }
  for (; n > 0; ++data, --n) crc = t[0][(crc ^ *data) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace feeler
