// What every translation unit of the `feeler` Python module shares: numpy clouds read in place through
// StridedView, results handed to numpy without a copy, and the bind_* entry points of each unit.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <feeler/cloud/strided_view.hpp>
#include <feeler/core/check.hpp>

namespace feeler::python {

namespace py = pybind11;

void bind_core(py::module_& m);
void bind_cloud(py::module_& m);
void bind_descriptor(py::module_& m);
void bind_memory(py::module_& m);
void bind_planner(py::module_& m);
void bind_sim(py::module_& m);
void bind_merge(py::module_& m);  // after bind_memory: the kd-tree memory and MemoryMerge
void bind_agent(py::module_& m);  // after bind_sim: it adds the simulated robot to feeler.sim

[[noreturn]] inline void value_error(const std::string& what) { throw py::value_error(what); }

/// The rules a cloud argument must follow to be read in place: a 2-D numpy array of float32 or float64 (native
/// byte order), at least 3 columns (x, y, z first; a LiDAR's (N, 4) works), the columns of a row adjacent
/// (stride of one item) and rows a positive stride apart. Anything else is refused: nothing is copied silently.
inline std::string shape_of(const py::array& a) {
  return py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))));
}

/// What was passed, for an error message: "an array of dtype float64 and shape (3, 100)", or "a list".
inline std::string described(const py::handle& obj) {
  if (!py::isinstance<py::array>(obj)) return "a " + std::string(py::str(py::type::of(obj).attr("__name__")));
  const auto a = py::reinterpret_borrow<py::array>(obj);
  return "an array of dtype " + std::string(py::str(a.dtype())) + " and shape " + shape_of(a);
}

/// (3, N) with N > 3 reads as 3 points of N values each: almost always N points stored as rows of x, y and z
/// (a transposed cloud). Refused, so no all-zero descriptor of "3 points" comes back; three points are too few
/// for any object anyway. A real 3-point cloud with extra columns passes as points[:, :3].
inline void check_cloud_layout(const py::array& a, const char* what) {
  const std::string name = what;
  if (a.ndim() != 2 || a.shape(1) < 3)
    value_error(name + ": expected an (N, 3) or (N, >=3) array of points, got an array of shape " + shape_of(a));
  if (a.shape(0) == 3 && a.shape(1) > 3)
    value_error(name + ": an array of shape " + shape_of(a) + " looks transposed (x, y and z as rows of " +
                std::to_string(a.shape(1)) + " points); pass points.T, with one point per row");
  if (a.shape(0) == 0) return;  // numpy gives an empty array any strides: nothing will be read
  if (a.strides(1) != a.itemsize())
    value_error(name + ": the x, y, z of a row must be adjacent in memory (column stride " +
                std::to_string(a.itemsize()) + " bytes, got " + std::to_string(a.strides(1)) +
                "); pass np.ascontiguousarray(points)");
  if (a.shape(0) > 1 && a.strides(0) < 3 * a.itemsize())
    value_error(name + ": rows must be at least one x, y, z triple apart in memory (row stride " +
                std::to_string(a.strides(0)) + " bytes); pass np.ascontiguousarray(points)");
}

/// Calls f(StridedView<float>) or f(StridedView<double>) over `obj`'s own buffer.
template <class F>
decltype(auto) with_cloud(const py::handle& obj, const char* what, F&& f) {
  if (!py::isinstance<py::array>(obj))
    value_error(std::string(what) + ": expected a numpy array of points, got " + described(obj));
  const auto a = py::reinterpret_borrow<py::array>(obj);
  const bool is_f32 = py::isinstance<py::array_t<float>>(obj);
  const bool is_f64 = py::isinstance<py::array_t<double>>(obj);
  if (!is_f32 && !is_f64)
    value_error(std::string(what) + ": points must be float32 or float64 (native byte order), got " + described(obj));
  check_cloud_layout(a, what);
  const auto n = static_cast<std::size_t>(a.shape(0));
  // A single row's stride is whatever numpy chose (it is never used to step): take the packed one if smaller.
  const auto packed = 3 * static_cast<std::size_t>(a.itemsize());
  const auto stride =
      a.strides(0) >= static_cast<py::ssize_t>(packed) ? static_cast<std::size_t>(a.strides(0)) : packed;
  if (is_f32) return f(StridedView<float>(static_cast<const float*>(a.data()), n, stride));
  return f(StridedView<double>(static_cast<const double*>(a.data()), n, stride));
}

/// As with_cloud, for calls the library offers for float points only (planner, gist: sensors deliver float).
template <class F>
decltype(auto) with_float_cloud(const py::handle& obj, const char* what, F&& f) {
  if (py::isinstance<py::array_t<double>>(obj))
    value_error(std::string(what) +
                ": takes float32 points (the library computes it in float); pass "
                "points.astype(np.float32)");
  return with_cloud(obj, what, [&](const auto& view) {
    if constexpr (std::same_as<typename std::remove_cvref_t<decltype(view)>::Scalar, float>)
      return f(view);
    else
      return f(StridedView<float>());  // unreachable: float64 refused above
  });
}

/// A 1-D float32 descriptor read in place (its length is checked by the library).
inline std::span<const float> float_vector(const py::handle& obj, const char* what) {
  if (!py::isinstance<py::array_t<float>>(obj) || py::reinterpret_borrow<py::array>(obj).ndim() != 1)
    value_error(std::string(what) + ": expected a 1-D float32 numpy array, got " + described(obj) +
                (py::isinstance<py::array_t<double>>(obj) ? "; pass values.astype(np.float32)" : ""));
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.shape(0) > 1 && a.strides(0) != a.itemsize())
    value_error(std::string(what) + ": the values must be contiguous; pass np.ascontiguousarray(values)");
  return {static_cast<const float*>(a.data()), static_cast<std::size_t>(a.shape(0))};
}

/// A 2-D C-contiguous float32 array of descriptors, one per row, read in place.
inline std::span<const float> float_rows(const py::handle& obj, std::size_t dimension, const char* what,
                                         std::size_t& rows) {
  if (!py::isinstance<py::array_t<float>>(obj))
    value_error(std::string(what) + ": expected a 2-D float32 numpy array, one descriptor per row, got " +
                described(obj));
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != dimension)
    value_error(std::string(what) + ": expected shape (M, " + std::to_string(dimension) + "), got " + shape_of(a));
  if (!(a.flags() & py::array::c_style)) value_error(std::string(what) + ": pass np.ascontiguousarray(descriptors)");
  rows = static_cast<std::size_t>(a.shape(0));
  return {static_cast<const float*>(a.data()), rows * dimension};
}

/// A vector handed to numpy without a copy: the array owns it through a capsule.
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, {static_cast<py::ssize_t>(sizeof(T))}, owned->data(),
                        owner);
}

/// A vector of n x cols values, row-major, as an (n, cols) array without a copy.
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v, std::size_t cols) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  const auto rows = static_cast<py::ssize_t>(cols ? owned->size() / cols : 0);
  return py::array_t<T>({rows, static_cast<py::ssize_t>(cols)},
                        {static_cast<py::ssize_t>(cols * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))},
                        owned->data(), owner);
}

/// A feeler::Cloud as an (N, 3) array without a copy (Point3 is three packed scalars).
template <class S>
py::array_t<S> to_numpy(Cloud<S>&& c) {
  static_assert(sizeof(Point3<S>) == 3 * sizeof(S), "Point3 must be packed for a zero-copy (N, 3) array");
  auto* owned = new Cloud<S>(std::move(c));
  py::capsule owner(owned, [](void* p) { delete static_cast<Cloud<S>*>(p); });
  const S* data = owned->empty() ? nullptr : owned->front().data();
  return py::array_t<S>({static_cast<py::ssize_t>(owned->size()), py::ssize_t{3}},
                        {static_cast<py::ssize_t>(sizeof(Point3<S>)), static_cast<py::ssize_t>(sizeof(S))}, data,
                        owner);
}

/// A small fixed vector (a point, a centroid) as a new 1-D array.
template <class S>
py::array_t<S> point_array(const Point3<S>& p) {
  py::array_t<S> out(3);
  auto r = out.template mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < 3; ++i) r(i) = p[i];
  return out;
}

/// A 3-vector argument (list, tuple or array of 3 numbers).
template <class S>
Point3<S> to_point(const py::handle& obj, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    value_error(std::string(what) + ": expected 3 numbers, got " + std::string(py::str(py::repr(obj))));
  return Point3<S>(static_cast<S>(a.at(0)), static_cast<S>(a.at(1)), static_cast<S>(a.at(2)));
}

}  // namespace feeler::python
