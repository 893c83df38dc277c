// Integer voxel coordinates of a point. Each axis index is a 32-bit signed integer (exact up to
// +-2^31 leaves: +-2,147 km at 1 mm), and the key hashes to 64 bits for the voxel table.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/traits.hpp"

namespace feeler {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;

  /// 64-bit hash of the three indices: per-axis odd multipliers, then a murmur3 finaliser so
  /// every output bit depends on every input bit (the table masks the low bits).
  std::uint64_t hash() const {
    std::uint64_t h = static_cast<std::uint32_t>(x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint32_t>(y) * 0xC2B2AE3D27D4EB4Full;
    h ^= static_cast<std::uint32_t>(z) * 0x165667B19E3779F9ull;
    h ^= h >> 33;
    h *= 0xFF51AFD7ED558CCDull;
    h ^= h >> 33;
    return h;
  }
};

/// Voxel i on an axis covers [i * leaf, (i + 1) * leaf), computed as floor(x * inverse_leaf)
/// like PCL's VoxelGrid; nullopt when the point is not finite or its index leaves 32 bits.
template <class S>
std::optional<VoxelKey> voxel_key(const Point3<S>& p, S inverse_leaf) {
  const S vx = p.x() * inverse_leaf, vy = p.y() * inverse_leaf, vz = p.z() * inverse_leaf;
  // Below 2^31 and exactly representable in float; indices stay >= 127 away from the int32
  // limits, so a neighbour cell (index +-1) never overflows.
  constexpr S limit = S(2147483520);
  if (!(std::abs(vx) < limit && std::abs(vy) < limit && std::abs(vz) < limit)) return std::nullopt;
  auto floor_to_int = [](S a) {
    const auto i = static_cast<std::int32_t>(a);  // truncation toward zero, in range by the check
    return i - static_cast<std::int32_t>(a < static_cast<S>(i));
  };
  return VoxelKey{floor_to_int(vx), floor_to_int(vy), floor_to_int(vz)};
}

namespace detail {
/// voxel_key for the four lanes of a block, with the same arithmetic: the keys, and the bits of
/// the lanes whose key exists.
struct BlockKeys {
  Int4 kx, ky, kz;
  /// The lanes truncated toward zero: the key except for negative non-integers (one more), and
  /// ready one step before it, for a cache slot that needs to be quick, not exact.
  Int4 tx, ty, tz;
  std::int32_t x[4], y[4], z[4];
  unsigned valid = 0;

  FEELER_ALWAYS_INLINE BlockKeys(const PointBlock& b, float inverse_leaf) {
    Float4 vx = b.x * inverse_leaf, vy = b.y * inverse_leaf, vz = b.z * inverse_leaf;
    const Float4 limit = 2147483520.0f;
    const auto ok = simd::stdx::abs(vx) < limit && simd::stdx::abs(vy) < limit && simd::stdx::abs(vz) < limit;
    valid = bits(ok);
    // Converting NaN or a value beyond int32 is undefined (lanes outside a region bring any value): such
    // lanes, whose keys are never used, become 0 first.
    if (valid != 0xF) {
      simd::stdx::where(!ok, vx) = 0.0f;
      simd::stdx::where(!ok, vy) = 0.0f;
      simd::stdx::where(!ok, vz) = 0.0f;
    }
    tx = simd::stdx::static_simd_cast<Int4>(vx), ty = simd::stdx::static_simd_cast<Int4>(vy),
    tz = simd::stdx::static_simd_cast<Int4>(vz);
    kx = floor_to_int(vx, tx), ky = floor_to_int(vy, ty), kz = floor_to_int(vz, tz);
    kx.copy_to(x, simd::stdx::element_aligned);
    ky.copy_to(y, simd::stdx::element_aligned);
    kz.copy_to(z, simd::stdx::element_aligned);
  }
  VoxelKey key(int j) const { return {x[j], y[j], z[j]}; }

 private:
  // t: v toward zero; one less where that rounded up. Added as unsigned, so no lane can overflow.
  FEELER_ALWAYS_INLINE static Int4 floor_to_int(const Float4& v, const Int4& t) {
    using simd::UInt4, simd::stdx::static_simd_cast;
    const Int4 minus_one = simd::minus_one_where(v < static_simd_cast<Float4>(t));
    return static_simd_cast<Int4>(static_simd_cast<UInt4>(t) + static_simd_cast<UInt4>(minus_one));
  }
};
}  // namespace detail

}  // namespace feeler
