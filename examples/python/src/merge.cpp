// Bindings of the kd-tree memory (memory/kdtree_index.hpp: the robot's memory with a nanoflann index, for large
// memories) and of MemoryMerge (persistence/merge.hpp: several robots' journals into one canonical state). Their
// own translation unit: nanoflann's tree and the merge compile beside the other units.
#include <feeler/memory/kdtree_index.hpp>
#include <feeler/persistence/merge.hpp>

#include "common.hpp"
#include "memory_methods.hpp"

namespace feeler::python {

void bind_merge(py::module_& m) {
  bind_memory_type<Memory<ScaledL1, KdTreeIndex>>(
      m, "KdTreeMemory",
      "The robot's memory (scaled L1, calibrated confidence) searched through a nanoflann kd-tree: the same recalls "
      "as Memory, faster for many records");

  py::class_<MergedRecord>(m, "MergedRecord", "One record of a merge, as of every event seen")
      .def_readonly("origin", &MergedRecord::origin)
      .def_readonly("origin_id", &MergedRecord::origin_id)
      .def_readonly("label", &MergedRecord::label)
      .def_readonly("source", &MergedRecord::source)
      .def_readonly("timestamp_s", &MergedRecord::timestamp_s)
      .def_readonly("relabels", &MergedRecord::relabels)
      .def_property_readonly("removed", &MergedRecord::removed)
      .def_property_readonly("descriptor",
                             [](const MergedRecord& r) { return to_numpy(std::vector<float>(r.descriptor)); });
  py::class_<MemoryMerge::Written>(m, "MergeWritten", "What write_journal wrote")
      .def_readonly("records", &MemoryMerge::Written::records)
      .def_readonly("removed", &MemoryMerge::Written::removed)
      .def_readonly("skipped", &MemoryMerge::Written::skipped)
      .def_readonly("evidence", &MemoryMerge::Written::evidence)
      .def_readonly("next_id", &MemoryMerge::Written::next_id)
      .def_readonly("directory_error", &MemoryMerge::Written::directory_error);
  using OnConflict = MemoryMerge::Settings::OnConflict;
  py::class_<MemoryMerge>(m, "MemoryMerge",
                          "Merges robots' journals into one canonical set of records: identity (origin, origin_id), "
                          "latest label by hybrid logical clock, ties to NotTraversable; idempotent, commutative, "
                          "associative. on_conflict: 'refuse' (two Adds of one record that disagree raise) or "
                          "'keep_smallest'")
      .def(py::init([](const std::string& on_conflict) {
             MemoryMerge::Settings s;
             if (on_conflict == "refuse")
               s.on_conflict = OnConflict::Refuse;
             else if (on_conflict == "keep_smallest")
               s.on_conflict = OnConflict::KeepSmallest;
             else
               value_error("MemoryMerge: on_conflict must be 'refuse' or 'keep_smallest', got '" + on_conflict + "'");
             return MemoryMerge(s);
           }),
           py::arg("on_conflict") = "refuse")
      .def("add_journal", &MemoryMerge::add_journal, py::arg("path"), py::call_guard<py::gil_scoped_release>(),
           "Adds every valid frame of the journal at `path` (read-only); returns the reader's report")
      .def("join", &MemoryMerge::join, py::arg("other"), py::call_guard<py::gil_scoped_release>())
      .def("__len__", &MemoryMerge::size)
      .def_property_readonly("records",
                             [](const MemoryMerge& mm) {
                               std::vector<MergedRecord> out;
                               for (const auto& [key, r] : mm.records()) out.push_back(r);
                               return out;
                             })
      .def_property_readonly("live",
                             [](const MemoryMerge& mm) {
                               std::size_t n = 0;
                               for (const auto& [key, r] : mm.records()) n += !r.removed();
                               return n;
                             })
      .def_property_readonly("conflicts", &MemoryMerge::conflicts)
      .def("canonical_dump", &MemoryMerge::canonical_dump, "The state as byte-exact text (sorted)")
      .def("write_journal", &MemoryMerge::write_journal, py::arg("path"), py::arg("origin"),
           py::call_guard<py::gil_scoped_release>(),
           "Writes the state atomically as the journal of robot `origin` (PersistentMemory opens it)");
}

}  // namespace feeler::python
