// C++ adapters over Python objects for the agent's and the mission runner's slots: an antenna driver
// (`move_to`), a base (`drive`, `stop`), a frame source (`capture`) and a clock (a callable). The agent's
// C++ work runs with the GIL released; each adapter takes it only around its Python call. A Python exception
// raised there travels through the C++ loop as py::error_already_set (it holds the exception; nothing in the
// loop catches it) and is restored unchanged when the bound call returns to Python.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <feeler/agent/robot_base.hpp>
#include <feeler/antenna/driver.hpp>
#include <feeler/cloud/strided_view.hpp>

#include "common.hpp"

namespace feeler::python {

/// A frame captured from Python: the float32 array read in place, kept alive by a reference that is dropped
/// with the GIL taken (the frame may die in C++ code that runs without it).
struct PyFrame {
  StridedView<float> view;
  std::shared_ptr<void> keep;
};

/// Reads `obj` as a frame (float32 (N, >=3)); the array must stay alive: `keep` holds it.
inline PyFrame frame_of_object(py::object obj, const char* what) {
  PyFrame f;
  f.view = with_float_cloud(obj, what, [](const StridedView<float>& v) { return v; });
  auto* held = new py::object(std::move(obj));
  f.keep = std::shared_ptr<void>(held, [](void* p) {
    py::gil_scoped_acquire gil;
    delete static_cast<py::object*>(p);
  });
  return f;
}

/// `obj.move_to(JointTarget)` -> MoveResult.
struct PyAntenna {
  py::handle obj;  // borrowed: the caller's argument outlives the call
  MoveResult move_to(const JointTarget& target) {
    py::gil_scoped_acquire gil;
    py::object r = obj.attr("move_to")(target);
    if (!py::isinstance<MoveResult>(r))
      throw py::type_error(
          "move_to must return a feeler.MoveResult (MoveResult.reached(), .blocked(extension_m) or "
          ".fault(message)), got " +
          described(r));
    return r.cast<MoveResult>();
  }
};

/// `obj.drive(distance_m)` -> BaseMotion or (commanded_m, measured_m); `obj.stop()`.
struct PyBase {
  py::handle obj;
  BaseMotion drive(double distance_m) {
    py::gil_scoped_acquire gil;
    py::object r = obj.attr("drive")(distance_m);
    if (py::isinstance<BaseMotion>(r)) return r.cast<BaseMotion>();
    if (py::isinstance<py::tuple>(r) && py::len(r) == 2) {
      const auto t = r.cast<py::tuple>();
      return {t[0].cast<double>(), t[1].cast<double>()};
    }
    throw py::type_error("drive must return a feeler.BaseMotion or a (commanded_m, measured_m) tuple, got " +
                         described(r));
  }
  void stop() {
    py::gil_scoped_acquire gil;
    obj.attr("stop")();
  }
};

/// `obj.capture()` -> float32 (N, >=3) array in the camera frame.
struct PyCamera {
  py::handle obj;
  PyFrame capture() {
    py::gil_scoped_acquire gil;
    return frame_of_object(obj.attr("capture")(), "capture()");
  }
};

/// A callable returning seconds (never decreasing), or steady_clock when none is given.
struct PyClock {
  py::object fn;  // created and destroyed with the GIL held (the runner lives in a Python object)
  double now_s() {
    if (fn.is_none()) return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    py::gil_scoped_acquire gil;
    return fn().cast<double>();
  }
};

}  // namespace feeler::python

namespace feeler {
template <>
struct CloudTraits<python::PyFrame> {
  using Scalar = float;
  static std::size_t size(const python::PyFrame& f) { return f.view.size(); }
  static Point3<float> point(const python::PyFrame& f, std::size_t i) { return f.view[i]; }
  static const float* data(const python::PyFrame& f) { return f.view.data(); }
  static std::size_t stride_bytes(const python::PyFrame& f) { return f.view.stride_bytes(); }
};
}  // namespace feeler
