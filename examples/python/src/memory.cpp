// Bindings of memory/ and persistence/ (paper II.D): the robot's memory and the paper's, recall with neighbours
// and confidence, relabel, remove, leave-one-out, and the journal-backed PersistentMemory (save and load) with
// the journal reader's whole report.
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <unordered_map>

#include <feeler/memory/evaluation.hpp>
#include <feeler/memory/memory.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <feeler/persistence/reader.hpp>

#include "common.hpp"
#include "memory_methods.hpp"

namespace feeler::python {

namespace {

using RobotMemory = Memory<>;
using PaperMemoryType = PaperMemory<>;
using Persistent = PersistentMemory<>;

/// PersistentMemory with an explicit close (Python's del is not a destructor call one can rely on). Every call
/// runs with the GIL released under a lock: reads share it, changes and close() take it alone, so close() waits
/// for the calls in flight (another thread's recall_many) and a call after it raises ValueError; a change never
/// overlaps a recall either.
class PyPersistent {
 public:
  explicit PyPersistent(Persistent&& pm) : pm_(std::move(pm)) {}
  template <class F>
  auto read(F&& f) const {
    py::gil_scoped_release release;
    std::shared_lock lock(mutex_);
    return f(open_one());
  }
  template <class F>
  auto write(F&& f) {
    py::gil_scoped_release release;
    std::unique_lock lock(mutex_);
    return f(const_cast<Persistent&>(open_one()));
  }
  void close() {
    py::gil_scoped_release release;
    std::unique_lock lock(mutex_);
    pm_.reset();  // syncs what the policy left pending
  }
  bool closed() const {
    py::gil_scoped_release release;
    std::shared_lock lock(mutex_);
    return !pm_;
  }

 private:
  const Persistent& open_one() const {
    if (!pm_) throw py::value_error("PersistentMemory: the journal is closed");
    return *pm_;
  }
  mutable std::shared_mutex mutex_;
  std::optional<Persistent> pm_;
};

/// A journal path as the library takes it; a NUL byte (which the system would cut the name at) is refused here,
/// before anything is opened.
const std::string& journal_path(const std::string& path, const char* where) {
  if (path.find('\0') != std::string::npos)
    value_error(std::string(where) + ": the journal path holds a NUL byte at " + std::to_string(path.find('\0')) +
                ": the system would cut the name there");
  return path;
}

Persistent::Settings persistent_settings(const DescriptorLayout& layout, const std::string& origin, std::size_t k,
                                         std::size_t capacity, const std::string& fsync, std::size_t every_n) {
  Persistent::Settings s;
  s.memory = memory_settings<RobotMemory>(layout, k, capacity, 1024, 64, 8, 1, 1e-6f);
  s.origin = origin;
  if (fsync == "every_record")
    s.journal.fsync = FsyncPolicy::EveryRecord;
  else if (fsync == "every_n")
    s.journal.fsync = FsyncPolicy::EveryN;
  else if (fsync == "never")
    s.journal.fsync = FsyncPolicy::Never;
  else
    value_error("PersistentMemory: fsync must be 'every_record', 'every_n' or 'never', got '" + fsync + "'");
  s.journal.fsync_every_n = every_n;
  return s;
}

const char* tail_kind(JournalTail::Kind k) {
  switch (k) {
    case JournalTail::Kind::None:
      return "none";
    case JournalTail::Kind::Torn:
      return "torn";
    case JournalTail::Kind::Damaged:
      return "damaged";
  }
  return "unknown";
}

py::object optional_kind(const std::optional<JournalEvent::Kind>& k) {
  return k ? py::object(py::str(to_string(*k))) : py::object(py::none());
}

}  // namespace

void bind_memory(py::module_& m) {
  py::class_<Neighbor>(m, "Neighbor", "One of the k nearest records")
      .def_readonly("id", &Neighbor::id)
      .def_readonly("label", &Neighbor::label)
      .def_readonly("similarity", &Neighbor::similarity)
      .def_readonly("distance", &Neighbor::distance);
  py::class_<Recall>(m, "Recall", "What a recall answers (paper II.D vote)")
      .def_readonly("label", &Recall::label)
      .def_readonly("confidence", &Recall::confidence)
      .def_readonly("neighbors", &Recall::neighbors, "nearest first; equal distances by lowest id")
      .def_readonly("novelty", &Recall::novelty)
      .def_readonly("spread", &Recall::spread)
      .def_readonly("traversable_score", &Recall::traversable_score)
      .def_readonly("not_traversable_score", &Recall::not_traversable_score)
      .def_readonly("k_requested", &Recall::k_requested)
      .def_readonly("tie", &Recall::tie)
      .def_property_readonly("neighbor_ids",
                             [](const Recall& r) {
                               std::vector<RecordId> v;
                               for (const Neighbor& n : r.neighbors) v.push_back(n.id);
                               return to_numpy(std::move(v));
                             })
      .def_property_readonly("neighbor_distances", [](const Recall& r) {
        std::vector<float> v;
        for (const Neighbor& n : r.neighbors) v.push_back(n.distance);
        return to_numpy(std::move(v));
      });
  py::class_<Provenance>(m, "Provenance")
      .def_readonly("id", &Provenance::id)
      .def_readonly("timestamp_s", &Provenance::timestamp_s)
      .def_readonly("source", &Provenance::source)
      .def_readonly("relabels", &Provenance::relabels);
  py::class_<Record>(m, "Record", "A copy of one stored record")
      .def_property_readonly("descriptor", [](const Record& r) { return to_numpy(std::vector<float>(r.descriptor)); })
      .def_readonly("label", &Record::label)
      .def_readonly("provenance", &Record::provenance);
  py::class_<AddResult>(m, "AddResult")
      .def_readonly("id", &AddResult::id)
      .def_readonly("evicted", &AddResult::evicted)
      .def("__repr__", [](const AddResult& r) {
        return "AddResult(id=" + std::to_string(r.id) +
               ", evicted=" + (r.evicted ? std::to_string(*r.evicted) : std::string("None")) + ")";
      });

  py::class_<Prediction>(m, "Prediction", "One held-out record and what the memory without its group made of it")
      .def_readonly("id", &Prediction::id)
      .def_readonly("group", &Prediction::group)
      .def_readonly("truth", &Prediction::truth)
      .def_readonly("predicted", &Prediction::predicted)
      .def_readonly("confidence", &Prediction::confidence)
      .def_readonly("novelty", &Prediction::novelty);
  py::class_<LeaveOneOut>(m, "LeaveOneOut", "Grouped leave-one-out scores and every prediction")
      .def_readonly("evaluated", &LeaveOneOut::evaluated)
      .def_readonly("correct", &LeaveOneOut::correct)
      .def_readonly("accuracy", &LeaveOneOut::accuracy)
      .def_readonly("balanced_accuracy", &LeaveOneOut::balanced_accuracy)
      .def_readonly("confusion", &LeaveOneOut::confusion,
                    "confusion[truth][predicted]; rows NotTraversable, Traversable; columns also Unknown")
      .def_readonly("k", &LeaveOneOut::k)
      .def_readonly("folds", &LeaveOneOut::folds)
      .def_readonly("predictions", &LeaveOneOut::predictions);
  py::class_<Interval>(m, "Interval").def_readonly("low", &Interval::low).def_readonly("high", &Interval::high);
  m.def(
      "bootstrap_balanced_accuracy",
      [](const std::vector<Prediction>& p, std::size_t resamples, double level, std::uint64_t seed) {
        return feeler::bootstrap_balanced_accuracy(p, {resamples, level, seed});
      },
      py::arg("predictions"), py::arg("resamples") = 1000, py::arg("level") = 0.95, py::arg("seed") = 1,
      "Percentile interval of the balanced accuracy over resamples of whole groups");

  bind_memory_type<RobotMemory>(m, "Memory",
                                "The robot's memory: scaled L1 over the descriptor's blocks, similarity relative "
                                "to the memory's spread, brute-force kNN");
  bind_memory_type<PaperMemoryType>(m, "PaperMemory", "The paper's memory: weighted L1 and similarity 1 - d");

  py::class_<JournalVerdict>(m, "JournalVerdict",
                             "The journal reader's verdict, the same from every consumer of the same bytes")
      .def_property_readonly(
          "kind", [](const JournalVerdict& v) { return JournalVerdict::name(v.kind); },
          "'ok', 'torn', 'damaged' or 'refused'")
      .def_readonly("offset", &JournalVerdict::offset, "the byte where the tail begins or the problem is")
      .def_readonly("reason", &JournalVerdict::reason)
      .def_property_readonly("ok", &JournalVerdict::ok)
      .def("__str__", &JournalVerdict::text)
      .def("__repr__", [](const JournalVerdict& v) { return "JournalVerdict(" + v.text() + ")"; });
  py::class_<JournalFormat>(m, "JournalFormat", "What a journal's header names")
      .def_readonly("dimension", &JournalFormat::dimension)
      .def_readonly("layout", &JournalFormat::layout)
      .def_readonly("metric", &JournalFormat::metric)
      .def_readonly("metric_settings", &JournalFormat::metric_settings)
      .def_readonly("similarity", &JournalFormat::similarity)
      .def_readonly("similarity_settings", &JournalFormat::similarity_settings)
      .def_readonly("origin", &JournalFormat::origin);
  py::class_<EventTime>(m, "EventTime", "A hybrid logical clock reading")
      .def_readonly("wall_ns", &EventTime::wall_ns)
      .def_readonly("counter", &EventTime::counter)
      .def_readonly("origin", &EventTime::origin);
  py::class_<JournalTail>(m, "JournalTail", "What follows a journal's last valid frame, and what became of it")
      .def_property_readonly(
          "kind", [](const JournalTail& t) { return tail_kind(t.kind); }, "'none', 'torn', 'damaged'")
      .def_readonly("offset", &JournalTail::offset)
      .def_readonly("bytes", &JournalTail::bytes)
      .def_property_readonly(
          "event", [](const JournalTail& t) { return optional_kind(t.event); },
          "a damaged frame's kind as it decodes ('add', 'relabel', 'remove', 'reserve_ids', 'evidence'), or None")
      .def_readonly("id", &JournalTail::id, "a damaged frame's record id as it decodes, or None")
      .def_readonly("label", &JournalTail::label)
      .def_readonly("salvaged", &JournalTail::salvaged,
                    "the damaged frame's safe reading (a removal, a correction to NotTraversable) was applied")
      .def_readonly("quarantine_path", &JournalTail::quarantine_path, "the side file now holding the tail's bytes")
      .def_readonly("quarantine_error", &JournalTail::quarantine_error, "why they could not be set aside");
  py::class_<JournalLoad>(m, "JournalLoad", "What reading a journal found: the verdict, the frames, the tail")
      .def_readonly("verdict", &JournalLoad::verdict)
      .def_readonly("version", &JournalLoad::version)
      .def_readonly("frames", &JournalLoad::frames)
      .def_readonly("adds", &JournalLoad::adds)
      .def_readonly("relabels", &JournalLoad::relabels)
      .def_readonly("removes", &JournalLoad::removes)
      .def_readonly("evidence", &JournalLoad::evidence)
      .def_readonly("header_bytes", &JournalLoad::header_bytes)
      .def_readonly("valid_bytes", &JournalLoad::valid_bytes)
      .def_readonly("tail", &JournalLoad::tail)
      .def_readonly("written", &JournalLoad::written)
      .def_readonly("latest", &JournalLoad::latest)
      .def_readonly("original", &JournalLoad::original, "where a converted format 2 journal was kept")
      .def_property_readonly("tail_kind", [](const JournalLoad& l) { return tail_kind(l.tail.kind); })
      .def_property_readonly("tail_offset", [](const JournalLoad& l) { return l.tail.offset; });
  m.def(
      "read_journal",
      [](const std::string& path) {
        const std::string& p = journal_path(path, "read_journal");
        py::gil_scoped_release release;
        return JournalReader(p).read();
      },
      py::arg("path"),
      "The journal reader's report on the file at `path` (any layout; read-only): its verdict, frames and tail. "
      "Raises JournalError when the file cannot be read.");

  py::class_<PyPersistent> pm(m, "PersistentMemory",
                              "A Memory kept in a crash-safe journal: open() replays it, every change is written "
                              "before it is applied. Use as a context manager or call close().");
  pm.def_static(
        "open",
        [](const std::string& path, const DescriptorLayout& layout, const std::string& origin, std::size_t k,
           std::size_t capacity, const std::string& fsync, std::size_t fsync_every_n) {
          const auto s = persistent_settings(layout, origin, k, capacity, fsync, fsync_every_n);
          const std::string& p = journal_path(path, "PersistentMemory.open");
          py::gil_scoped_release release;
          return std::make_unique<PyPersistent>(Persistent::open(p, s));
        },
        py::arg("path"), py::arg("layout"), py::arg("origin") = "local", py::arg("k") = 5, py::arg("capacity") = 0,
        py::arg("fsync") = "every_record", py::arg("fsync_every_n") = 32,
        "Opens (or creates) the journal at `path` for writing and replays it")
      .def_static(
          "open_read_only",
          [](const std::string& path, const DescriptorLayout& layout, const std::string& origin, std::size_t k) {
            const auto s = persistent_settings(layout, origin, k, 0, "every_record", 32);
            const std::string& p = journal_path(path, "PersistentMemory.open_read_only");
            py::gil_scoped_release release;
            return std::make_unique<PyPersistent>(Persistent::open_read_only(p, s));
          },
          py::arg("path"), py::arg("layout"), py::arg("origin") = "local", py::arg("k") = 5,
          "Opens an existing journal for reading beside its writer; every change raises JournalError")
      .def(
          "add",
          [](PyPersistent& self, const py::handle& d, Label label, double timestamp_s, Source source) {
            const std::span<const float> values = float_vector(d, "PersistentMemory.add");
            return self.write([&](Persistent& pm) { return pm.add(values, label, timestamp_s, source); });
          },
          py::arg("descriptor"), py::arg("label"), py::arg("timestamp_s") = 0.0, py::arg("source") = Source::Probe)
      .def(
          "relabel",
          [](PyPersistent& self, RecordId id, Label label, double t, Source source) {
            self.write([&](Persistent& pm) { pm.relabel(id, label, t, source); });
          },
          py::arg("id"), py::arg("label"), py::arg("timestamp_s") = 0.0, py::arg("source") = Source::Stuck)
      .def(
          "remove",
          [](PyPersistent& self, RecordId id, double t) { self.write([&](Persistent& pm) { pm.remove(id, t); }); },
          py::arg("id"), py::arg("timestamp_s") = 0.0)
      .def("sync", [](PyPersistent& self) { self.write([](Persistent& pm) { pm.sync(); }); })
      .def(
          "compact", [](PyPersistent& self) { self.write([](Persistent& pm) { pm.compact(); }); },
          "Rewrites the journal with the live records")
      .def("close", &PyPersistent::close,
           "Syncs and closes the journal, after the calls other threads have in flight (later calls raise ValueError)")
      .def_property_readonly("closed", &PyPersistent::closed)
      .def(
          "__enter__", [](PyPersistent& self) -> PyPersistent& { return self; }, py::return_value_policy::reference)
      .def("__exit__", [](PyPersistent& self, const py::args&) { self.close(); })
      .def_property_readonly(
          "path", [](const PyPersistent& self) { return self.read([](const Persistent& p) { return p.path(); }); })
      .def_property_readonly(
          "origin", [](const PyPersistent& self) { return self.read([](const Persistent& p) { return p.origin(); }); })
      .def_property_readonly(
          "write_failure",
          [](const PyPersistent& self) { return self.read([](const Persistent& p) { return p.write_failure(); }); })
      .def_property_readonly(
          "load_report",
          [](const PyPersistent& self) { return self.read([](const Persistent& p) { return p.load_report(); }); },
          "What opening it found: the reader's verdict, the frames per kind, the tail (its event, id, side file)");
  read_methods(pm, [](const PyPersistent& self, auto&& f) {
    return self.read([&](const Persistent& p) { return f(p.memory()); });
  });
}

}  // namespace feeler::python
