// The point-cloud concept: anything with a size and indexable x, y, z.
// A CloudTraits specialisation adapts a type without copying it; the concept turns a wrong
// type into one readable error.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

namespace feeler {

template <class S>
using Point3 = Eigen::Matrix<S, 3, 1>;

/// The cloud type feeler's operations return: contiguous, and itself a model of PointCloud.
template <class S>
using Cloud = std::vector<Point3<S>>;

/// Specialise for a cloud type to make it a PointCloud. Required members:
///   using Scalar = float or double;
///   static std::size_t size(const T&);
///   static Point3<Scalar> point(const T&, std::size_t i);   // i < size, O(1); may return a const
///                                                           // reference or an Eigen expression
/// Optional (models ContiguousCloud, enables pointer fast paths):
///   static const Scalar* data(const T&);                    // x of point 0; y, z follow x
///   static std::size_t stride_bytes(const T&);              // from one point's x to the next
template <class T>
struct CloudTraits;

template <class T>
using cloud_traits_t = CloudTraits<std::remove_cvref_t<T>>;

template <class T>
using scalar_t = typename cloud_traits_t<T>::Scalar;

template <class T>
concept PointCloud = requires(const std::remove_cvref_t<T>& cloud, std::size_t i) {
  typename cloud_traits_t<T>::Scalar;
  requires std::floating_point<typename cloud_traits_t<T>::Scalar>;
  { cloud_traits_t<T>::size(cloud) } -> std::convertible_to<std::size_t>;
  { cloud_traits_t<T>::point(cloud, i) } -> std::convertible_to<Point3<typename cloud_traits_t<T>::Scalar>>;
};

/// A PointCloud of float points (the agent's frames: sensors deliver float).
template <class T>
concept FloatCloud = PointCloud<T> && std::same_as < scalar_t<T>,
float > ;

/// A PointCloud whose points sit in memory at a fixed stride, x, y, z adjacent.
template <class T>
concept ContiguousCloud = PointCloud<T> && requires(const std::remove_cvref_t<T>& cloud) {
  { cloud_traits_t<T>::data(cloud) } -> std::same_as<const scalar_t<T>*>;
  { cloud_traits_t<T>::stride_bytes(cloud) } -> std::convertible_to<std::size_t>;
};

template <PointCloud C>
std::size_t size(const C& cloud) {
  return cloud_traits_t<C>::size(cloud);
}

/// The i-th point: a reference or a light view where the model allows, else a value.
template <PointCloud C>
decltype(auto) point(const C& cloud, std::size_t i) {
  return cloud_traits_t<C>::point(cloud, i);
}

// ---- built-in models -------------------------------------------------------------------

template <std::floating_point S, class Alloc>
struct CloudTraits<std::vector<Point3<S>, Alloc>> {
  using Scalar = S;
  using Type = std::vector<Point3<S>, Alloc>;
  static std::size_t size(const Type& c) { return c.size(); }
  static const Point3<S>& point(const Type& c, std::size_t i) { return c[i]; }
  static const S* data(const Type& c) { return c.empty() ? nullptr : c.front().data(); }
  static constexpr std::size_t stride_bytes(const Type&) { return sizeof(Point3<S>); }
};

template <std::floating_point S, int Options, int MaxCols>
struct CloudTraits<Eigen::Matrix<S, 3, Eigen::Dynamic, Options, 3, MaxCols>> {
  using Scalar = S;
  using Type = Eigen::Matrix<S, 3, Eigen::Dynamic, Options, 3, MaxCols>;
  static std::size_t size(const Type& c) { return static_cast<std::size_t>(c.cols()); }
  static auto point(const Type& c, std::size_t i) { return c.col(static_cast<Eigen::Index>(i)); }  // a view, no copy
  // Column-major storage keeps each point's x, y, z adjacent; row-major does not.
  static const S* data(const Type& c) requires(!(Options & Eigen::RowMajor)) { return c.data(); }
  static constexpr std::size_t stride_bytes(const Type&) requires(!(Options & Eigen::RowMajor)) {
    return 3 * sizeof(S);
  }
};

template <std::floating_point S, class Alloc>
struct CloudTraits<std::vector<std::array<S, 3>, Alloc>> {
  using Scalar = S;
  using Type = std::vector<std::array<S, 3>, Alloc>;
  static std::size_t size(const Type& c) { return c.size(); }
  static Point3<S> point(const Type& c, std::size_t i) { return {c[i][0], c[i][1], c[i][2]}; }
  static const S* data(const Type& c) { return c.empty() ? nullptr : c.front().data(); }
  static constexpr std::size_t stride_bytes(const Type&) { return sizeof(std::array<S, 3>); }
};

}  // namespace feeler
