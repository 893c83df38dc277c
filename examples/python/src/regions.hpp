// The regions a Python crop takes: the library's own float types, widened for float64 clouds.
#pragma once

#include <variant>

#include <feeler/cloud/region.hpp>

#include "common.hpp"

namespace feeler::python {

/// A crop's region argument: pybind11 tries each alternative in turn (None is not one: Everywhere is the default).
using RegionArg = std::variant<Everywhere, Sphere<float>, Box<float>, ReachAboveGround<float>>;

/// The region in the cloud's scalar type (float values widen to double exactly).
template <class S>
const Everywhere& as_scalar(const Everywhere& r) {
  return r;
}
template <class S>
Sphere<S> as_scalar(const Sphere<float>& r) {
  return {r.center.cast<S>(), static_cast<S>(r.radius_m)};
}
template <class S>
Box<S> as_scalar(const Box<float>& r) {
  return {r.min.cast<S>(), r.max.cast<S>()};
}
template <class S>
ReachAboveGround<S> as_scalar(const ReachAboveGround<float>& r) {
  return {as_scalar<S>(r.reach),
          {r.ground.up.cast<S>(), static_cast<S>(r.ground.offset_m)},
          static_cast<S>(r.ground_clearance_m)};
}

void bind_regions(py::module_& m);

}  // namespace feeler::python
