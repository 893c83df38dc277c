// Four float points at a time as x, y, z lanes (core/simd.hpp), for the per-frame scans: on
// x86-64 (SSE2) a 640x480 frame is read in about the time of one plain copy of it, and ARM runs
// the same code in NEON. Contiguous float clouds (BlockCloud) take these scans; other clouds take
// the per-point loops, which decide the same (tests/cloud/block_test.cpp checks both).
// Public because the scans outside cloud/ (the sphere model's inlier count) and a user region's
// four-lane contains(const PointBlock&) -> Mask4 read it; the loaders stay in detail.
#pragma once

#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/simd.hpp"

namespace feeler {

/// Four lanes of yes or no, one per point of a block.
using Mask4 = simd::Float4::mask_type;

/// Clouds the block scans take: contiguous float points (any stride >= 12 bytes).
template <class C>
concept BlockCloud = ContiguousCloud<C> && FloatCloud<C>;

/// Four points as lanes: lane j of x, y and z holds point i0 + j of the block starting at i0.
struct PointBlock {
  simd::Float4 x, y, z;
};

/// Lanes of a 4-bit mask, lowest first: for (unsigned m = mask; m; m &= m - 1) lane(m).
inline int lowest_lane(unsigned mask) { return std::countr_zero(mask); }

}  // namespace feeler

namespace feeler::detail {

// The short names the cloud's private block code reads.
using simd::bits;
using simd::Float4;
using simd::Int4;

/// Points [i, i + 4) of 12-byte packed xyz: three loads and six shuffles (AoS to SoA).
FEELER_ALWAYS_INLINE inline PointBlock load_packed(const float* p) {
  PointBlock b;
  simd::deinterleave3(p, b.x, b.y, b.z);
  return b;
}

/// Four points at `stride` bytes: 16-byte loads, valid while a fifth point follows (the load's
/// last 4 bytes then fall inside it), and a transpose.
FEELER_ALWAYS_INLINE inline PointBlock load_strided(const unsigned char* p, std::size_t stride) {
  PointBlock b;
  simd::columns3(p, p + stride, p + 2 * stride, p + 3 * stride, b.x, b.y, b.z);
  return b;
}

/// Up to four points one by one, the missing lanes NaN (no region keeps them).
inline PointBlock load_partial(const unsigned char* p, std::size_t stride, std::size_t count) {
  float x[4], y[4], z[4];
  for (std::size_t j = 0; j < 4; ++j) {
    float xyz[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::quiet_NaN()};
    if (j < count) std::memcpy(xyz, p + j * stride, sizeof xyz);
    x[j] = xyz[0], y[j] = xyz[1], z[j] = xyz[2];
  }
  return {Float4(x, simd::stdx::element_aligned), Float4(y, simd::stdx::element_aligned),
          Float4(z, simd::stdx::element_aligned)};
}

}  // namespace feeler::detail

namespace feeler {

/// Calls f(i0, block, lanes) for the blocks of four points starting at i0 = from, from + 4, ...,
/// in order, while f returns true; lanes holds the bits of the points that exist (0xF but for a
/// last, partial block). Returns where the next block would start (past the block f stopped at).
/// Give f FEELER_ALWAYS_INLINE too: only when both are inlined into the caller does the caller's
/// state (region, counters, constants) stay in registers; through a call per block it lives in
/// memory (measured 2x slower).
template <BlockCloud C, class F>
FEELER_ALWAYS_INLINE inline std::size_t for_each_block_from(const C& cloud, std::size_t from, F&& f) {
  const std::size_t n = feeler::size(cloud), stride = cloud_traits_t<C>::stride_bytes(cloud);
  const auto* base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(cloud));
  std::size_t i = from;
  if (stride == 3 * sizeof(float)) {  // reads exactly its 48 bytes
    const auto* p = reinterpret_cast<const float*>(base);
    for (; i + 8 <= n; i += 8) {  // two blocks per turn: half the loop overhead
      if (!f(i, detail::load_packed(p + 3 * i), 0xFu)) return i + 4;
      if (!f(i + 4, detail::load_packed(p + 3 * i + 12), 0xFu)) return i + 8;
    }
    for (; i + 4 <= n; i += 4) {
      if (!f(i, detail::load_packed(p + 3 * i), 0xFu)) return i + 4;
    }
  } else {  // 16-byte loads: a fifth point must follow
    for (; i + 4 < n; i += 4) {
      if (!f(i, detail::load_strided(base + i * stride, stride), 0xFu)) return i + 4;
    }
  }
  if (i < n) f(i, detail::load_partial(base + i * stride, stride, n - i), (1u << (n - i)) - 1);
  return n;
}

/// for_each_block_from(cloud, 0, f) for an f that returns nothing: every block.
template <BlockCloud C, class F>
FEELER_ALWAYS_INLINE inline void for_each_block(const C& cloud, F&& f) {
  for_each_block_from(cloud, 0, [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
    f(i0, b, lanes);
    return true;
  });
}

/// The block starting at point i0 (< size), as for_each_block_from loads it.
template <BlockCloud C>
PointBlock load_block(const C& cloud, std::size_t i0) {
  const std::size_t n = feeler::size(cloud), stride = cloud_traits_t<C>::stride_bytes(cloud);
  const auto* base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(cloud));
  if (stride == 3 * sizeof(float) && i0 + 4 <= n)
    return detail::load_packed(reinterpret_cast<const float*>(base) + 3 * i0);
  if (i0 + 4 < n) return detail::load_strided(base + i0 * stride, stride);
  return detail::load_partial(base + i0 * stride, stride, n - i0);
}

/// Counts, per lane, the set lanes of masks: the counter runs negative (a set lane adds -1), as
/// one integer add the compiler updates in place.
FEELER_ALWAYS_INLINE inline void count_lanes(simd::Int4& count, const Mask4& mask) {
  count += simd::minus_one_where(mask);
}

inline std::size_t lane_sum(const simd::Int4& count) {
  std::size_t s = 0;
  for (std::size_t j = 0; j < simd::Int4::size(); ++j) s += 0u - static_cast<std::uint32_t>(count[j]);
  return s;
}

/// The lanes of a block as plain arrays, for the per-point work after a block test.
struct BlockLanes {
  float x[4], y[4], z[4];
  explicit BlockLanes(const PointBlock& b) {
    b.x.copy_to(x, simd::stdx::element_aligned);
    b.y.copy_to(y, simd::stdx::element_aligned);
    b.z.copy_to(z, simd::stdx::element_aligned);
  }
};

}  // namespace feeler
