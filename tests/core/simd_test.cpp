// core/simd.hpp's helpers: the native path (SSE2 here, NEON on ARM) and the element-wise path a
// target without a vector unit takes (std::experimental's fixed_size ABI) give the same lanes,
// both checked against plain per-lane expectations.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/core/simd.hpp"

namespace {

namespace stdx = std::experimental;
using Fixed4f = stdx::fixed_size_simd<float, 4>;
using Fixed4i = stdx::fixed_size_simd<std::int32_t, 4>;
using Fixed4u = stdx::fixed_size_simd<std::uint32_t, 4>;

}  // namespace

TEST_CASE("the lane types are four lanes wide, and native where the target has vectors") {
  static_assert(feeler::simd::Float4::size() == 4 && feeler::simd::Int4::size() == 4 &&
                feeler::simd::UInt4::size() == 4);
  static_assert(feeler::simd::Double2::size() == 2 && feeler::simd::Float2::size() == 2);
  static_assert(!feeler::simd::has_native<Fixed4f> && !feeler::simd::has_native<Fixed4i>,
                "the fallback is really taken");
#if defined(__x86_64__) || defined(__aarch64__)
  static_assert(feeler::simd::has_native<feeler::simd::Float4> && feeler::simd::has_native<feeler::simd::Int4>);
#endif
}

TEST_CASE_TEMPLATE("bits and minus_one_where agree with the lanes for all 16 masks", V, feeler::simd::Float4, Fixed4f) {
  using I = std::experimental::rebind_simd_t<std::int32_t, V>;
  for (unsigned pattern = 0; pattern < 16; ++pattern) {
    CAPTURE(pattern);
    const V v([&](auto j) { return (pattern >> j) & 1 ? 1.0f : -1.0f; });
    const auto m = v > 0.0f;
    CHECK(feeler::simd::bits(m) == pattern);
    const I ones = feeler::simd::minus_one_where<I>(m);
    for (unsigned j = 0; j < 4; ++j) CHECK(std::int32_t(ones[j]) == ((pattern >> j) & 1 ? -1 : 0));
    CHECK(feeler::simd::bits(ones == -1) == pattern);  // an integer mask too
  }
}

TEST_CASE_TEMPLATE("max_or_second keeps the second operand where the first is NaN", V, feeler::simd::Float4, Fixed4f) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const V a([&](auto j) { return j == 0 ? nan : j == 1 ? 5.0f : j == 2 ? -inf : inf; });
  const V b([&](auto j) { return j == 0 ? 2.0f : j == 1 ? 3.0f : j == 2 ? 1.0f : nan; });
  const V r = feeler::simd::max_or_second(a, b);
  CHECK(float(r[0]) == 2.0f);
  CHECK(float(r[1]) == 5.0f);
  CHECK(float(r[2]) == 1.0f);
  CHECK(std::isnan(float(r[3])));  // inf > NaN is false: the second, NaN
}

TEST_CASE_TEMPLATE("pairs packs lanes 0-1 and 2-3 as 64-bit numbers, lane 2k low", V, feeler::simd::UInt4, Fixed4u) {
  const V s([](auto j) { return std::uint32_t{0x10000001u} * static_cast<std::uint32_t>(j + 1); });
  std::uint64_t s01 = 0, s23 = 0;
  feeler::simd::pairs(s, s01, s23);
  CHECK(s01 == (std::uint64_t{s[0]} | std::uint64_t{s[1]} << 32));
  CHECK(s23 == (std::uint64_t{s[2]} | std::uint64_t{s[3]} << 32));
}

TEST_CASE_TEMPLATE("deinterleave3 splits four packed points into x, y, z at any float offset", V, feeler::simd::Float4,
                   Fixed4f) {
  std::vector<float> buffer(20);
  for (std::size_t k = 0; k < buffer.size(); ++k) buffer[k] = static_cast<float>(k) + 0.5f;
  for (std::size_t offset = 0; offset + 12 <= buffer.size(); ++offset) {
    V x, y, z;
    feeler::simd::deinterleave3(buffer.data() + offset, x, y, z);
    for (std::size_t j = 0; j < 4; ++j) {
      CHECK(float(x[j]) == buffer[offset + 3 * j]);
      CHECK(float(y[j]) == buffer[offset + 3 * j + 1]);
      CHECK(float(z[j]) == buffer[offset + 3 * j + 2]);
    }
  }
}

TEST_CASE_TEMPLATE("columns3 transposes four 16-byte rows at unaligned addresses", V, feeler::simd::Float4, Fixed4f,
                   feeler::simd::Int4, Fixed4i) {
  using T = typename V::value_type;
  std::vector<unsigned char> bytes(4 * 23 + 32);
  for (std::size_t stride : {16u, 20u, 23u}) {
    for (std::size_t k = 0; k < bytes.size(); ++k) bytes[k] = static_cast<unsigned char>(k * 7 + stride);
    const unsigned char* base = bytes.data() + 1;  // misaligned on purpose
    V c0, c1, c2;
    feeler::simd::columns3(base, base + stride, base + 2 * stride, base + 3 * stride, c0, c1, c2);
    for (std::size_t r = 0; r < 4; ++r) {
      T want[3];
      std::memcpy(want, base + r * stride, sizeof want);
      if constexpr (std::is_floating_point_v<T>) {  // bytes may form NaNs: compare bits
        const T got[3] = {T(c0[r]), T(c1[r]), T(c2[r])};
        CHECK(std::memcmp(got, want, sizeof want) == 0);
      } else {
        CHECK(T(c0[r]) == want[0]);
        CHECK(T(c1[r]) == want[1]);
        CHECK(T(c2[r]) == want[2]);
      }
    }
  }
}
