// The methods every bound memory type shares (Memory, PaperMemory, KdTreeMemory, PersistentMemory's reads):
// construction from settings, add, relabel, remove, recall with neighbours, leave-one-out. Templates, so each
// translation unit that binds a memory type instantiates only its own.
#pragma once

#include <optional>
#include <unordered_map>
#include <vector>

#include <feeler/memory/evaluation.hpp>
#include <feeler/memory/memory.hpp>

#include "common.hpp"

namespace feeler::python {

template <class Mem>
typename Mem::Settings memory_settings(const DescriptorLayout& layout, std::size_t k, std::size_t capacity,
                                       std::size_t fit_sample, std::size_t spread_sample, std::size_t min_fit_records,
                                       std::uint64_t sample_seed, float min_spread) {
  typename Mem::Settings s;
  s.layout = layout;
  s.k = k;
  s.capacity = capacity;
  s.fit_sample = fit_sample;
  s.spread_sample = spread_sample;
  s.min_fit_records = min_fit_records;
  s.sample_seed = sample_seed;
  s.min_spread = min_spread;
  return s;
}

/// Live record ids, in slot order (ascending ids).
template <class Mem>
std::vector<RecordId> live_ids(const Mem& m) {
  std::vector<RecordId> ids;
  const RecordStore& st = m.store();
  for (std::size_t s = 0; s < st.slots(); ++s)
    if (st.alive(s)) ids.push_back(st.id(s));
  return ids;
}

/// Read access shared by Memory, PaperMemory and PersistentMemory. `with(self, f)` runs f(const Memory&) with the
/// GIL released (and, for a PersistentMemory, beside other calls and never beside close()) and returns its C++
/// result, which is converted after: arguments are read, and results made Python objects, with the GIL held.
template <class Py, class With>
void read_methods(Py& c, With with) {
  using Self = typename Py::type;
  c.def(
       "recall",
       [with](const Self& self, const py::handle& query, std::optional<std::size_t> k) {
         const std::span<const float> q = float_vector(query, "recall");
         return with(self, [&](const auto& m) { return m.recall(q, k.value_or(m.settings().k)); });
       },
       py::arg("query"), py::arg("k") = py::none(), "The k nearest records voted by the paper's rule")
      .def(
          "recall_many",
          [with](const Self& self, const py::handle& queries, std::optional<std::size_t> k) {
            const std::size_t dim = with(self, [](const auto& m) { return m.dim(); });
            std::size_t rows = 0;
            const std::span<const float> q = float_rows(queries, dim, "recall_many", rows);
            return with(self, [&](const auto& m) {
              FEELER_CHECK(m.dim() == dim, "recall_many", "the memory changed");
              std::vector<Recall> out(rows);
              for (std::size_t i = 0; i < rows; ++i)
                m.recall_into(q.subspan(i * dim, dim), out[i], k.value_or(m.settings().k));
              return out;
            });
          },
          py::arg("queries"), py::arg("k") = py::none(), "One Recall per row of a float32 (M, dim) array")
      .def(
          "find",
          [with](const Self& self, RecordId id) { return with(self, [&](const auto& m) { return m.find(id); }); },
          py::arg("id"))
      .def(
          "ids", [with](const Self& self) { return to_numpy(with(self, [](const auto& m) { return live_ids(m); })); },
          "uint64 ids of live records")
      .def(
          "count", [with](const Self& self, Label l) { return with(self, [&](const auto& m) { return m.count(l); }); },
          py::arg("label"))
      .def("__len__", [with](const Self& self) { return with(self, [](const auto& m) { return m.size(); }); })
      .def_property_readonly("size",
                             [with](const Self& self) { return with(self, [](const auto& m) { return m.size(); }); })
      .def_property_readonly("next_id",
                             [with](const Self& self) { return with(self, [](const auto& m) { return m.next_id(); }); })
      .def_property_readonly("spread",
                             [with](const Self& self) { return with(self, [](const auto& m) { return m.spread(); }); })
      .def_property_readonly(
          "k", [with](const Self& self) { return with(self, [](const auto& m) { return m.settings().k; }); })
      .def_property_readonly("layout",
                             [with](const Self& self) { return with(self, [](const auto& m) { return m.layout(); }); })
      .def_property_readonly(
          "metric_weights",
          [with](const Self& self) {
            return to_numpy(with(self, [](const auto& m) {
              const auto w = m.metric().per_value_weights();
              return std::vector<float>(w.begin(), w.end());
            }));
          },
          "The weight of each value's |a_i - b_i| in the current distance (block weights, scales folded in)")
      .def(
          "leave_one_out",
          [with](const Self& self, std::optional<std::size_t> k, const std::optional<py::dict>& groups) {
            std::optional<std::unordered_map<RecordId, std::uint64_t>> group_of;
            if (groups) {
              group_of.emplace();
              for (const auto& [id, g] : *groups) (*group_of)[py::cast<RecordId>(id)] = py::cast<std::uint64_t>(g);
            }
            return with(self, [&](const auto& m) {
              const std::size_t kk = k.value_or(m.settings().k);
              if (!group_of) return feeler::leave_one_out(m, kk);
              const RecordStore& st = m.store();
              for (std::size_t s = 0; s < st.slots(); ++s)
                if (st.alive(s) && !group_of->count(st.id(s)))
                  throw py::value_error("leave_one_out: groups has no entry for record " + std::to_string(st.id(s)));
              return feeler::leave_one_out(m, kk, [&](RecordId id) { return group_of->at(id); });
            });
          },
          py::arg("k") = py::none(), py::arg("groups") = py::none(),
          "Recall every record from the memory without its group (a dict id -> group; default: itself)");
}

template <class Mem>
void bind_memory_type(py::module_& m, const char* name, const char* doc) {
  py::class_<Mem> c(m, name, doc);
  c.def(py::init([](const DescriptorLayout& layout, std::size_t k, std::size_t capacity, std::size_t fit_sample,
                    std::size_t spread_sample, std::size_t min_fit_records, std::uint64_t sample_seed,
                    float min_spread) {
          return Mem(memory_settings<Mem>(layout, k, capacity, fit_sample, spread_sample, min_fit_records, sample_seed,
                                          min_spread));
        }),
        py::arg("layout"), py::arg("k") = 5, py::arg("capacity") = 0, py::arg("fit_sample") = 1024,
        py::arg("spread_sample") = 64, py::arg("min_fit_records") = 8, py::arg("sample_seed") = 1,
        py::arg("min_spread") = 1e-6f)
      .def(
          "add",
          [](Mem& self, const py::handle& d, Label label, double timestamp_s, Source source) {
            return self.add(float_vector(d, "Memory.add"), label, timestamp_s, source);
          },
          py::arg("descriptor"), py::arg("label"), py::arg("timestamp_s") = 0.0, py::arg("source") = Source::Probe)
      .def(
          "add_many",
          [](Mem& self, const py::handle& ds, const std::vector<Label>& labels, double timestamp_s, Source source) {
            std::size_t rows = 0;
            const auto values = float_rows(ds, self.dim(), "Memory.add_many", rows);
            if (rows != labels.size()) value_error("Memory.add_many: one label per descriptor row");
            return self.add_many(values, labels, timestamp_s, source);
          },
          py::arg("descriptors"), py::arg("labels"), py::arg("timestamp_s") = 0.0, py::arg("source") = Source::Probe)
      .def("relabel", &Mem::relabel, py::arg("id"), py::arg("label"), py::arg("timestamp_s") = 0.0,
           py::arg("source") = Source::Stuck)
      .def("remove", &Mem::remove, py::arg("id"));
  read_methods(c, [](const Mem& self, auto&& f) {
    py::gil_scoped_release release;
    return f(self);
  });
}

}  // namespace feeler::python
