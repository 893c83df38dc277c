// Four-lane vectors for the hot scans (cloud/, calibration/, memory/), written once for every
// target: std::experimental::simd (libstdc++ 11+, so GCC and clang on Linux) compiles them to
// SSE2 on x86-64, NEON on ARM and plain scalar code where there is no vector unit.
//
// The Parallelism TS has no permutes and no mask-to-bits; the few helpers below that need them
// use GCC/clang's ISA-neutral vector builtins on the simd's native type where the ABI has one
// (`__builtin_shufflevector`, bit casts, libstdc++'s `__to_bitset`), and element-wise code otherwise. Each helper gives
// the same lanes either way; tests/core/simd_test.cpp runs both.
#pragma once

#if !__has_include(<experimental/simd>)
#error "feeler needs <experimental/simd> (libstdc++ 11 or later: GCC, or clang with libstdc++)"
#endif

#include <experimental/simd>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__GNUC__) || defined(__clang__)
#define FEELER_ALWAYS_INLINE __attribute__((always_inline))
#else
#define FEELER_ALWAYS_INLINE
#endif

namespace feeler::simd {

namespace stdx = std::experimental;

/// Four lanes of T in the target's own vectors where it has them (fixed_size elsewhere).
template <class T>
using Lanes4 = stdx::simd<T, stdx::simd_abi::deduce_t<T, 4>>;
using Float4 = Lanes4<float>;
using Int4 = stdx::rebind_simd_t<std::int32_t, Float4>;
using UInt4 = stdx::rebind_simd_t<std::uint32_t, Float4>;
/// Two doubles (the voxel sums add x, y and z, n as pairs) and the two floats they come from.
using Double2 = stdx::simd<double, stdx::simd_abi::deduce_t<double, 2>>;
using Float2 = stdx::simd<float, stdx::simd_abi::deduce_t<float, 2>>;

/// GCC/clang generic vectors of 16 bytes: what a native four-lane simd converts to and from.
using NativeFloat4 = float __attribute__((vector_size(16)));
using NativeInt4 = std::int32_t __attribute__((vector_size(16)));
using NativeU64x2 = std::uint64_t __attribute__((vector_size(16)));

template <class V>
using native_of = std::conditional_t<std::is_floating_point_v<typename V::value_type>, NativeFloat4, NativeInt4>;

/// Whether V (four lanes of a 4-byte T) is one 16-byte vector of the target (SSE2, NEON), which
/// then converts to and from native_of<V> by its bits. Not for fixed_size (no vector unit): it
/// takes the element-wise code. (A bit_cast, not libstdc++'s explicit conversion operator: that
/// one does not compile for NEON in libstdc++ 12.)
template <class V>
inline constexpr bool has_native = sizeof(typename V::value_type) == 4 && V::size() == 4 &&
                                   sizeof(V) == 16 && std::is_trivially_copyable_v<V> &&
                                   !std::is_same_v<typename V::abi_type, stdx::simd_abi::fixed_size<4>>;

template <class V>
FEELER_ALWAYS_INLINE inline native_of<V> to_native(const V& v) {
  return std::bit_cast<native_of<V>>(v);
}
template <class V>
FEELER_ALWAYS_INLINE inline V from_native(const native_of<V>& n) {
  return std::bit_cast<V>(n);
}

/// Bit j set for lane j set: the per-point work after a block test walks these bits.
template <class M>
FEELER_ALWAYS_INLINE inline unsigned bits(const M& m) {
  if constexpr (requires { m.__to_bitset(); }) {
    return static_cast<unsigned>(m.__to_bitset().to_ulong());  // libstdc++'s extension: one movmskps
  } else {
    unsigned r = 0;
    for (std::size_t j = 0; j < M::size(); ++j) r |= static_cast<unsigned>(static_cast<bool>(m[j])) << j;
    return r;
  }
}

/// -1 in the set lanes, 0 in the others: a counter that adds this counts set lanes (negated) in
/// one integer add (GCC compiles it to the mask itself), where `where(m, c) += 1` is a blend of
/// four instructions on SSE2.
template <class I = Int4, class M>
FEELER_ALWAYS_INLINE inline I minus_one_where(const M& m) {
  static_assert(M::size() == 4 && I::size() == 4);
  return I([&](auto j) { return m[j] ? std::int32_t{-1} : std::int32_t{0}; });
}

/// a > b ? a : b per lane; where a is NaN (unordered) the lane is b. Spelled out because
/// stdx::max is compiled with finite-math-only and promises nothing for NaN.
template <class V>
FEELER_ALWAYS_INLINE inline V max_or_second(const V& a, const V& b) {
  if constexpr (has_native<V>) {
    const NativeFloat4 na = to_native(a), nb = to_native(b);
    return from_native<V>(na > nb ? na : nb);  // maxps on x86-64: the same rule
  } else {
    return V([&](auto j) { return a[j] > b[j] ? float(a[j]) : float(b[j]); });
  }
}

/// Lanes {s[0], s[1]} and {s[2], s[3]} of four 32-bit values, each pair as one 64-bit number
/// (lane 2k in the low half): two moves out of a vector register instead of four extracts.
template <class V>
FEELER_ALWAYS_INLINE inline void pairs(const V& s, std::uint64_t& s01, std::uint64_t& s23) {
  static_assert(std::is_same_v<typename V::value_type, std::uint32_t>);
  if constexpr (has_native<V> && std::endian::native == std::endian::little) {
    const auto w = std::bit_cast<NativeU64x2>(to_native(s));
    s01 = w[0], s23 = w[1];
  } else {
    s01 = std::uint64_t{s[0]} | std::uint64_t{s[1]} << 32;
    s23 = std::uint64_t{s[2]} | std::uint64_t{s[3]} << 32;
  }
}

/// Three columns of four rows of four 4-byte values (16 bytes read at each row, which may sit at
/// any address): out[c] lane r = row r's value c. The AoS-to-SoA step of a strided block.
template <class V>
FEELER_ALWAYS_INLINE inline void columns3(const unsigned char* r0, const unsigned char* r1, const unsigned char* r2,
                                          const unsigned char* r3, V& c0, V& c1, V& c2) {
  using T = typename V::value_type;
  using N = native_of<V>;
  if constexpr (has_native<V> && __has_builtin(__builtin_shufflevector)) {
    N a, b, c, d;
    std::memcpy(&a, r0, 16), std::memcpy(&b, r1, 16), std::memcpy(&c, r2, 16), std::memcpy(&d, r3, 16);
    const N ab_lo = __builtin_shufflevector(a, b, 0, 4, 1, 5), cd_lo = __builtin_shufflevector(c, d, 0, 4, 1, 5);
    const N ab_hi = __builtin_shufflevector(a, b, 2, 6, 3, 7), cd_hi = __builtin_shufflevector(c, d, 2, 6, 3, 7);
    c0 = from_native<V>(__builtin_shufflevector(ab_lo, cd_lo, 0, 1, 4, 5));
    c1 = from_native<V>(__builtin_shufflevector(ab_lo, cd_lo, 2, 3, 6, 7));
    c2 = from_native<V>(__builtin_shufflevector(ab_hi, cd_hi, 0, 1, 4, 5));
  } else {
    const unsigned char* rows[4] = {r0, r1, r2, r3};
    auto column = [&](std::size_t k) {
      return V([&](auto r) {
        T v;
        std::memcpy(&v, rows[r] + k * sizeof(T), sizeof v);
        return v;
      });
    };
    c0 = column(0), c1 = column(1), c2 = column(2);
  }
}

/// Four packed xyz points (12 floats at p) as x, y and z lanes: three loads and six shuffles.
template <class V>
FEELER_ALWAYS_INLINE inline void deinterleave3(const float* p, V& x, V& y, V& z) {
  if constexpr (has_native<V> && __has_builtin(__builtin_shufflevector)) {
    NativeFloat4 a, b, c;  // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
    std::memcpy(&a, p, 16), std::memcpy(&b, p + 4, 16), std::memcpy(&c, p + 8, 16);
    const NativeFloat4 b2b3c0c1 = __builtin_shufflevector(b, c, 2, 3, 4, 5);
    const NativeFloat4 a1a2b0b1 = __builtin_shufflevector(a, b, 1, 2, 4, 5);
    const NativeFloat4 b3b0c1c2 = __builtin_shufflevector(b, c, 3, 0, 5, 6);
    x = from_native<V>(__builtin_shufflevector(a, b2b3c0c1, 0, 3, 4, 7));         // a0 a3 b2 c1
    y = from_native<V>(__builtin_shufflevector(a1a2b0b1, b3b0c1c2, 0, 2, 4, 7));  // a1 b0 b3 c2
    z = from_native<V>(__builtin_shufflevector(a1a2b0b1, c, 1, 3, 4, 7));         // a2 b1 c0 c3
  } else {
    x = V([&](auto j) { return p[3 * j]; });
    y = V([&](auto j) { return p[3 * j + 1]; });
    z = V([&](auto j) { return p[3 * j + 2]; });
  }
}

}  // namespace feeler::simd
