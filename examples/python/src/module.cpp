// The `feeler` Python module: labels, counts, errors and the zero-copy probe here; each component's classes in
// its own translation unit (cloud, descriptor, memory, planner and gist, sim, agent, merge).
#include <Python.h>

#include <feeler/cloud/detail/region_scan.hpp>
#include <feeler/core/label.hpp>
#include <feeler/memory/record.hpp>
#include <feeler/persistence/journal_error.hpp>
#include <feeler/version.hpp>

#include "common.hpp"

namespace feeler::python {

void bind_core(py::module_& m) {
  m.attr("__version__") = FEELER_VERSION_STRING;

  py::enum_<Label>(m, "Label", "Traversability (paper II.A): what a probe gives and the memory recalls")
      .value("NotTraversable", Label::NotTraversable)
      .value("Traversable", Label::Traversable)
      .value("Unknown", Label::Unknown);
  py::enum_<Source>(m, "Source", "Where a record's label came from")
      .value("Probe", Source::Probe)
      .value("Stuck", Source::Stuck)
      .value("External", Source::External);

  py::class_<FilterCounts>(m, "FilterCounts", "What a crop did: input == kept + non_finite + outside (+ out_of_range)")
      .def(py::init<>())
      .def_readonly("input", &FilterCounts::input)
      .def_readonly("kept", &FilterCounts::kept)
      .def_readonly("non_finite", &FilterCounts::non_finite)
      .def_readonly("outside", &FilterCounts::outside)
      .def("__repr__", [](const FilterCounts& c) {
        return "FilterCounts(input=" + std::to_string(c.input) + ", kept=" + std::to_string(c.kept) +
               ", non_finite=" + std::to_string(c.non_finite) + ", outside=" + std::to_string(c.outside) + ")";
      });

  // What C++ saw of a cloud argument: the address, count and stride of the StridedView it built.
  m.def(
      "_debug_view",
      [](const py::handle& points) {
        return with_cloud(points, "_debug_view", [](const auto& view) {
          py::dict d;
          d["data"] = reinterpret_cast<std::uintptr_t>(view.data());
          d["count"] = view.size();
          d["stride_bytes"] = view.stride_bytes();
          d["itemsize"] = sizeof(typename std::remove_cvref_t<decltype(view)>::Scalar);
          return d;
        });
      },
      py::arg("points"), "The data pointer, count and stride of the view C++ reads (for tests of the no-copy rule)");
}

}  // namespace feeler::python

namespace {
// feeler.JournalError: an OSError (and a RuntimeError, as the C++ type is a std::runtime_error) with `offset`.
PyObject* journal_error_type = nullptr;
}  // namespace

PYBIND11_MODULE(feeler, m) {
  namespace py = pybind11;
  m.doc() = "feeler: self-supervised traversability from haptic cues (Baleia, Santana and Barata)";
  py::object bases = py::make_tuple(py::handle(PyExc_OSError), py::handle(PyExc_RuntimeError));
  journal_error_type = PyErr_NewExceptionWithDoc("feeler.JournalError",
                                                 "A memory journal could not be read or written (damage, a foreign "
                                                 "layout, a failed file operation); `offset` names the damaged byte, "
                                                 "`verdict` and `reason` the journal reader's refusal.",
                                                 bases.ptr(), nullptr);
  if (!journal_error_type) throw py::error_already_set();
  m.attr("JournalError") = py::handle(journal_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const feeler::JournalError& e) {
      py::object error = py::reinterpret_borrow<py::object>(journal_error_type)(py::str(e.what()));
      error.attr("offset") = e.offset() ? py::cast(*e.offset()) : py::none();
      // The reader's verdict when the bytes were refused ('refused', with its reason); None for a failed call.
      error.attr("verdict") =
          e.verdict() ? py::object(py::str(feeler::JournalVerdict::name(e.verdict()->kind))) : py::none();
      error.attr("reason") = e.verdict() ? py::object(py::str(e.verdict()->reason)) : py::none();
      PyErr_SetObject(journal_error_type, error.ptr());
    }
  });

  feeler::python::bind_core(m);
  feeler::python::bind_cloud(m);
  feeler::python::bind_descriptor(m);
  feeler::python::bind_memory(m);
  feeler::python::bind_merge(m);
  feeler::python::bind_planner(m);
  feeler::python::bind_sim(m);
  feeler::python::bind_agent(m);
}
