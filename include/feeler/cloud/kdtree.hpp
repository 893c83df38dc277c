// nanoflann over any PointCloud without copying it: the dataset adaptor nanoflann asks for
// (kdtree_get_point_count, kdtree_get_pt, kdtree_get_bbox), reading through the cloud's traits.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/nanoflann.hpp"

namespace feeler {

/// Presents `cloud` (or the subset `indices` of it) to nanoflann. Holds references: the cloud
/// and the index list must outlive the adaptor and any tree built on it.
template <PointCloud C>
class NanoflannAdaptor {
 public:
  using Scalar = scalar_t<C>;
  explicit NanoflannAdaptor(const C& cloud, const std::vector<std::uint32_t>* indices = nullptr)
      : cloud_(cloud), indices_(indices) {}

  std::size_t kdtree_get_point_count() const { return indices_ ? indices_->size() : feeler::size(cloud_); }
  Scalar kdtree_get_pt(std::size_t i, std::size_t dim) const {
    const std::size_t j = indices_ ? (*indices_)[i] : i;
    if constexpr (ContiguousCloud<C>) {
      Scalar v;
      const auto* base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(cloud_));
      std::memcpy(&v, base + j * cloud_traits_t<C>::stride_bytes(cloud_) + dim * sizeof(Scalar), sizeof v);
      return v;
    } else {
      return feeler::point(cloud_, j)[static_cast<Eigen::Index>(dim)];
    }
  }
  /// Map a tree index back to the cloud's index.
  std::size_t cloud_index(std::size_t i) const { return indices_ ? (*indices_)[i] : i; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;  // let nanoflann compute it
  }

 private:
  const C& cloud_;
  const std::vector<std::uint32_t>* indices_;
};

/// A 3-D Euclidean kd-tree over a cloud (squared distances, nanoflann's L2_Simple).
template <PointCloud C>
using KdTree3 = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<scalar_t<C>, NanoflannAdaptor<C>>,
                                                    NanoflannAdaptor<C>, 3, std::uint32_t>;

}  // namespace feeler
