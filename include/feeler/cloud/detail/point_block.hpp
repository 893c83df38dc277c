// Four float points at a time in SSE2 registers (x, y, z lanes), for the per-frame scans: every
// x86-64 CPU has SSE2, and a 640x480 frame is read in about the time of one plain copy of it.
// Elsewhere (or with FEELER_DISABLE_SIMD) FEELER_POINT_BLOCKS is 0 and callers keep their
// scalar loops, which give the same results.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "feeler/cloud/traits.hpp"

#if (defined(__x86_64__) || defined(_M_X64)) && !defined(FEELER_DISABLE_SIMD)
#define FEELER_POINT_BLOCKS 1
#include <emmintrin.h>
#else
#define FEELER_POINT_BLOCKS 0
#endif

#if defined(__GNUC__) || defined(__clang__)
#define FEELER_ALWAYS_INLINE __attribute__((always_inline))
#else
#define FEELER_ALWAYS_INLINE
#endif

namespace feeler::detail {

/// Clouds the block scans take: contiguous float points (any stride >= 12 bytes).
template <class C>
concept BlockCloud = (FEELER_POINT_BLOCKS != 0) && ContiguousCloud<C> && std::same_as<scalar_t<C>, float>;

#if FEELER_POINT_BLOCKS

struct PointBlock {
  __m128 x, y, z;  ///< lane j holds point i0 + j
};

/// Lanes of a 4-bit mask, lowest first: for (unsigned m = mask; m; m &= m - 1) lane(m).
inline int lowest_lane(unsigned mask) { return std::countr_zero(mask); }

/// Points [i, i + 4) of 12-byte packed xyz: three loads and six shuffles (AoS to SoA).
FEELER_ALWAYS_INLINE inline PointBlock load_packed(const float* p) {
  const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4), c = _mm_loadu_ps(p + 8);
  // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
  const __m128 b2b3c0c1 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 0, 3, 2));
  const __m128 a1a2b0b1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 2, 1));
  const __m128 b3b0c1c2 = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 1, 0, 3));
  return {_mm_shuffle_ps(a, b2b3c0c1, _MM_SHUFFLE(3, 0, 3, 0)),   // a0 a3 b2 c1
          _mm_shuffle_ps(a1a2b0b1, b3b0c1c2, _MM_SHUFFLE(3, 0, 2, 0)),  // a1 b0 b3 c2
          _mm_shuffle_ps(a1a2b0b1, c, _MM_SHUFFLE(3, 0, 3, 1))};  // a2 b1 c0 c3
}

/// Four points at `stride` bytes: 16-byte loads, valid while a fifth point follows (the load's
/// last 4 bytes then fall inside it), and a 4x4 transpose.
FEELER_ALWAYS_INLINE inline PointBlock load_strided(const unsigned char* p, std::size_t stride) {
  __m128 r0 = _mm_loadu_ps(reinterpret_cast<const float*>(p));
  __m128 r1 = _mm_loadu_ps(reinterpret_cast<const float*>(p + stride));
  __m128 r2 = _mm_loadu_ps(reinterpret_cast<const float*>(p + 2 * stride));
  __m128 r3 = _mm_loadu_ps(reinterpret_cast<const float*>(p + 3 * stride));
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
  return {r0, r1, r2};
}

/// Up to four points one by one, the missing lanes NaN (no region keeps them).
inline PointBlock load_partial(const unsigned char* p, std::size_t stride, std::size_t count) {
  alignas(16) float x[4], y[4], z[4];
  for (std::size_t j = 0; j < 4; ++j) {
    float xyz[3] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::quiet_NaN()};
    if (j < count) std::memcpy(xyz, p + j * stride, sizeof xyz);
    x[j] = xyz[0], y[j] = xyz[1], z[j] = xyz[2];
  }
  return {_mm_load_ps(x), _mm_load_ps(y), _mm_load_ps(z)};
}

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
      if (!f(i, load_packed(p + 3 * i), 0xFu)) return i + 4;
      if (!f(i + 4, load_packed(p + 3 * i + 12), 0xFu)) return i + 8;
    }
    for (; i + 4 <= n; i += 4) {
      if (!f(i, load_packed(p + 3 * i), 0xFu)) return i + 4;
    }
  } else {  // 16-byte loads: a fifth point must follow
    for (; i + 4 < n; i += 4) {
      if (!f(i, load_strided(base + i * stride, stride), 0xFu)) return i + 4;
    }
  }
  if (i < n) f(i, load_partial(base + i * stride, stride, n - i), (1u << (n - i)) - 1);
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
  if (stride == 3 * sizeof(float) && i0 + 4 <= n) return load_packed(reinterpret_cast<const float*>(base) + 3 * i0);
  if (i0 + 4 < n) return load_strided(base + i0 * stride, stride);
  return load_partial(base + i0 * stride, stride, n - i0);
}

inline unsigned mask_bits(__m128 m) { return static_cast<unsigned>(_mm_movemask_ps(m)); }

/// Counts, per lane, the set lanes of masks (a set lane is all ones, i.e. -1): the counter runs
/// negative, as an add (commutative) lets the compiler update it in place.
inline void count_lanes(__m128i& count, __m128 mask) { count = _mm_add_epi32(_mm_castps_si128(mask), count); }

inline std::size_t lane_sum(__m128i count) {
  alignas(16) std::uint32_t c[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(c), _mm_sub_epi32(_mm_setzero_si128(), count));
  return std::size_t{c[0]} + c[1] + c[2] + c[3];
}

/// The lanes of a block as plain arrays, for the per-point work after a block test.
struct BlockLanes {
  alignas(16) float x[4], y[4], z[4];
  explicit BlockLanes(const PointBlock& b) {
    _mm_store_ps(x, b.x);
    _mm_store_ps(y, b.y);
    _mm_store_ps(z, b.z);
  }
  Point3<float> point(int j) const { return {x[j], y[j], z[j]}; }
};

#endif  // FEELER_POINT_BLOCKS

}  // namespace feeler::detail
