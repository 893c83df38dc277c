// A non-owning view of x, y, z stored at a fixed stride in raw memory: PCL's point structs,
// a ROS PointCloud2 buffer with xyz at any offset, or any interleaved sensor buffer.
#pragma once

#include <cstddef>
#include <cstring>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"

namespace feeler {

/// `data` points at the x of the first point; y and z follow x directly (as in PCL and in
/// PointCloud2 clouds with fields x, y, z at offsets o, o+4, o+8). Reads go through memcpy, so
/// any stride is valid, aligned or not.
template <std::floating_point S>
class StridedView {
 public:
  using Scalar = S;

  StridedView() = default;
  StridedView(const S* data, std::size_t count, std::size_t stride_bytes)
      : data_(data), count_(count), stride_bytes_(stride_bytes) {
    FEELER_CHECK(stride_bytes >= 3 * sizeof(S), "StridedView", "stride_bytes is smaller than one x, y, z triple");
    FEELER_CHECK(data != nullptr || count == 0, "StridedView", "null data with a non-zero count");
  }
  /// For a buffer of bytes (PointCloud2 `data`), with xyz at `xyz_offset_bytes` in each point.
  static StridedView from_bytes(const void* bytes, std::size_t count, std::size_t stride_bytes,
                                std::size_t xyz_offset_bytes = 0) {
    const auto* base = static_cast<const unsigned char*>(bytes);
    return {reinterpret_cast<const S*>(base ? base + xyz_offset_bytes : nullptr), count, stride_bytes};
  }

  std::size_t size() const { return count_; }
  const S* data() const { return data_; }
  std::size_t stride_bytes() const { return stride_bytes_; }

  Point3<S> operator[](std::size_t i) const {
    S xyz[3];
    std::memcpy(xyz, reinterpret_cast<const unsigned char*>(data_) + i * stride_bytes_, sizeof xyz);
    return {xyz[0], xyz[1], xyz[2]};
  }

 private:
  const S* data_ = nullptr;
  std::size_t count_ = 0;
  std::size_t stride_bytes_ = 3 * sizeof(S);
};

template <std::floating_point S>
struct CloudTraits<StridedView<S>> {
  using Scalar = S;
  static std::size_t size(const StridedView<S>& c) { return c.size(); }
  static Point3<S> point(const StridedView<S>& c, std::size_t i) { return c[i]; }
  static const S* data(const StridedView<S>& c) { return c.data(); }
  static std::size_t stride_bytes(const StridedView<S>& c) { return c.stride_bytes(); }
};

/// A StridedView over any ContiguousCloud: the one loop shape every fast path uses.
template <ContiguousCloud C>
StridedView<scalar_t<C>> strided(const C& cloud) {
  return {cloud_traits_t<C>::data(cloud), feeler::size(cloud), cloud_traits_t<C>::stride_bytes(cloud)};
}

}  // namespace feeler
