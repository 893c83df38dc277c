// feeler_memory's commands, as functions over streams so the tests run them in-process. The library never
// prints; this program does. Every command reads through the library's one journal reader and reports its
// verdict; the changes go through PersistentMemory (its lock, its clock, its compaction). See README.md beside it.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <feeler/core/check.hpp>
#include <feeler/memory/brute_force_index.hpp>
#include <feeler/memory/metrics.hpp>
#include <feeler/memory/similarity.hpp>
#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <feeler/persistence/reader.hpp>

namespace feeler::memory_tool {

inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;  ///< verify: the file is damaged; other commands: the change was refused or failed
inline constexpr int kUsage = 2;   ///< bad arguments, or (verify) the file could not be read

inline const char* const kUsageText =
    "usage: feeler_memory COMMAND ...\n"
    "  info FILE                          header, frames, records per label, origin and source, time span\n"
    "  verify FILE                        the journal reader's verdict (read-only): exit 0 ok, 1 torn, damaged\n"
    "                                     or refused (the first bad frame's byte offset is printed), 2 unreadable\n"
    "  dump FILE [--format csv|json]      every record with its provenance (csv by default)\n"
    "  relabel FILE ID LABEL [--time S]   journal a correction of record ID (LABEL: traversable | not_traversable)\n"
    "  forget FILE ID [--time S]          journal the removal of record ID\n"
    "  compact FILE                       rewrite without removed records and history (atomic: temp, fsync, rename)\n"
    "  merge A B... -o OUT [--origin NAME] [--keep-smallest] [--force]\n"
    "                                     merge journals into OUT (atomic; never an input; an existing OUT only\n"
    "                                     with --force); OUT belongs to NAME (default: A's robot)\n"
    "IDs are the file's local record ids (see dump). relabel, forget and compact take the file's writer lock:\n"
    "they refuse a journal a robot has open for writing.\n";

namespace detail {

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline std::string fmt_double(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
inline std::string fmt_float(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
  return b;
}
inline std::string clock_text(const EventTime& t) {
  return std::to_string(t.wall_ns) + ":" + std::to_string(t.counter) + ":" + t.origin;
}
inline const char* label_name(Label l) { return l == Label::Traversable ? "traversable" : "not_traversable"; }

inline std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  return o + "\"";
}
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

inline RecordId parse_id(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 20)
    throw Usage("'" + s + "' is not a record id");
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    throw Usage("'" + s + "' is not a record id");
  }
}
inline Label parse_label(const std::string& s) {
  if (s == "traversable" || s == "T" || s == "1") return Label::Traversable;
  if (s == "not_traversable" || s == "N" || s == "0") return Label::NotTraversable;
  throw Usage("'" + s + "' is not a label (traversable or not_traversable)");
}
inline double parse_time(const std::string& s) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(v)) throw Usage("'" + s + "' is not a time in seconds");
  return v;
}

/// One file's records, read-only, with the file's own local ids.
struct Loaded {
  JournalFormat format;
  JournalLoad load;
  MemoryMerge state;
  std::map<RecordId, const MergedRecord*> by_local_id;
};
inline Loaded load(const std::string& path) {
  Loaded l;
  l.format = read_journal_format(path);
  l.load = l.state.add_journal(path);
  for (const auto& [k, r] : l.state.records())
    if (r.has_add) l.by_local_id[r.local_id] = &r;
  return l;
}

inline std::string tail_text(const JournalTail& t) {
  if (t.kind == JournalTail::Kind::None) return "none";
  std::string s = std::string(t.kind == JournalTail::Kind::Torn ? "torn" : "damaged") + " at byte offset " +
                  std::to_string(t.offset) + " (" + std::to_string(t.bytes) + " bytes)";
  if (t.kind == JournalTail::Kind::Damaged) s += ": a complete final frame failing its CRC";
  return s;
}

}  // namespace detail

// ---- verify -----------------------------------------------------------------------------------------------

/// What verify found; the file is only read.
struct VerifyReport {
  bool ok = true;
  JournalVerdict verdict{};    ///< the reader's, as every other consumer reports it
  std::size_t frames = 0;      ///< valid frames before the first problem
  std::size_t bad_frames = 0;  ///< complete frames failing their payload CRC from the first problem on
  std::uint64_t size = 0;
  std::optional<std::uint64_t> first_bad{};  ///< byte offset of the first bad frame (or of the header)
  std::string problem{};                     ///< what is wrong there
};

/// Reads `path` (opened O_RDONLY) through the journal reader: the header, every frame's length and payload CRCs,
/// every event's rules and the history's (ids increase, relabels and removals name a live record). Past a frame
/// failing its payload CRC it counts the others whose lengths can still be trusted. Throws JournalError when
/// the file cannot be read.
inline VerifyReport verify_journal(const std::string& path) {
  const JournalReader reader(path);
  const JournalLoad l = reader.read();
  VerifyReport v;
  v.size = reader.bytes().size();
  v.verdict = l.verdict;
  v.frames = l.frames;
  v.ok = l.verdict.ok();
  if (!v.ok) {
    v.first_bad = l.verdict.offset;
    v.problem = l.verdict.reason;
    if (l.header_bytes != 0) v.bad_frames = reader.damaged_frames_from(l.verdict.offset, l.written.dimension);
  }
  return v;
}

// ---- the commands -----------------------------------------------------------------------------------------

inline int info(const std::string& path, std::ostream& out) {
  const detail::Loaded l = detail::load(path);
  const JournalFormat& f = l.format;
  out << "file: " << path << " (" << std::filesystem::file_size(path) << " bytes)\n"
      << "format: " << l.load.version << ", dimension " << f.dimension << ", layout " << f.layout << "\n"
      << "metric: " << f.metric << (f.metric_settings.empty() ? "" : " (" + f.metric_settings + ")") << "\n"
      << "similarity: " << (f.similarity.empty() ? "-" : f.similarity)
      << (f.similarity_settings.empty() ? "" : " (" + f.similarity_settings + ")") << "\n"
      << "origin: " << f.origin << "\n"
      << "frames: " << l.load.frames << " (adds " << l.load.adds << ", relabels " << l.load.relabels << ", removes "
      << l.load.removes << "), header " << l.load.header_bytes << " bytes\n"
      << "evidence: " << l.load.evidence << " events\n"
      << "tail: " << detail::tail_text(l.load.tail) << "\n";
  std::size_t live = 0, removed = 0, trav = 0;
  std::map<std::string, std::size_t> origins;
  std::size_t sources[3] = {0, 0, 0};
  std::optional<double> t0, t1;
  for (const auto& [k, r] : l.state.records()) {
    if (r.removed()) {
      ++removed;
      continue;
    }
    ++live;
    trav += r.label == Label::Traversable;
    ++origins[r.origin];
    if (is_valid(r.source)) ++sources[static_cast<unsigned>(r.source)];
    t0 = t0 ? std::min(*t0, r.timestamp_s) : r.timestamp_s;
    t1 = t1 ? std::max(*t1, r.timestamp_s) : r.timestamp_s;
  }
  out << "records: " << live << " live (traversable " << trav << ", not_traversable " << live - trav << "), " << removed
      << " removed (tombstones in the file)\n";
  out << "by origin:";
  for (const auto& [o, n] : origins) out << " " << o << " " << n << ";";
  out << (origins.empty() ? " -\n" : "\n");
  out << "by source: probe " << sources[0] << ", stuck " << sources[1] << ", external " << sources[2] << "\n";
  if (t0)
    out << "time span: " << detail::fmt_double(*t0) << " .. " << detail::fmt_double(*t1) << " s (the records' adds)\n";
  else
    out << "time span: -\n";
  out << "latest event clock: " << (l.load.frames ? detail::clock_text(l.load.latest) : std::string("-")) << "\n";
  return kOk;
}

inline int verify(const std::string& path, std::ostream& out, std::ostream& err) {
  VerifyReport v;
  try {
    v = verify_journal(path);
  } catch (const JournalError& e) {
    err << "feeler_memory verify: " << e.what() << "\n";
    return kUsage;
  }
  if (v.ok) {
    out << "ok: " << path << ": " << v.frames << " frames, " << v.size << " bytes\n";
    return kOk;
  }
  out << JournalVerdict::name(v.verdict.kind) << ": " << path << ": first bad frame at byte offset " << *v.first_bad
      << ": " << v.problem << "\n";
  if (v.bad_frames > 1) out << v.bad_frames << " frames fail their CRC\n";
  out << v.frames << " frames check out\n";
  return kFailed;
}

inline int dump(const std::string& path, const std::string& format, std::ostream& out) {
  const detail::Loaded l = detail::load(path);
  const bool json = format == "json";
  if (json)
    out << "{\"file\":" << detail::json_string(path) << ",\"origin\":" << detail::json_string(l.format.origin)
        << ",\"layout\":" << detail::json_string(l.format.layout) << ",\"records\":[";
  else {
    out << "local_id,origin,origin_id,label,removed,source,timestamp_s,relabels,clock_wall_ns,clock_counter,"
           "clock_origin";
    for (std::size_t i = 0; i < l.format.dimension; ++i) out << ",v" << i;
    out << "\n";
  }
  bool first = true;
  for (const auto& [id, rp] : l.by_local_id) {
    const MergedRecord& r = *rp;
    if (json) {
      out << (first ? "" : ",") << "\n{\"local_id\":" << id << ",\"origin\":" << detail::json_string(r.origin)
          << ",\"origin_id\":" << r.origin_id << ",\"label\":\"" << detail::label_name(r.label)
          << "\",\"removed\":" << (r.removed() ? "true" : "false") << ",\"source\":\"" << to_string(r.source)
          << "\",\"timestamp_s\":" << detail::fmt_double(r.timestamp_s) << ",\"relabels\":" << r.relabels
          << ",\"clock\":{\"wall_ns\":" << r.latest().wall_ns << ",\"counter\":" << r.latest().counter
          << ",\"origin\":" << detail::json_string(r.latest().origin) << "},\"descriptor\":[";
      for (std::size_t i = 0; i < r.descriptor.size(); ++i) out << (i ? "," : "") << detail::fmt_float(r.descriptor[i]);
      out << "]}";
    } else {
      out << id << "," << detail::csv_field(r.origin) << "," << r.origin_id << "," << detail::label_name(r.label) << ","
          << (r.removed() ? 1 : 0) << "," << to_string(r.source) << "," << detail::fmt_double(r.timestamp_s) << ","
          << r.relabels << "," << r.latest().wall_ns << "," << r.latest().counter << ","
          << detail::csv_field(r.latest().origin);
      for (float v : r.descriptor) out << "," << detail::fmt_float(v);
      out << "\n";
    }
    first = false;
  }
  if (json) out << "\n]}\n";
  return kOk;
}

namespace detail {

/// A journal opened for one change by this tool: a PersistentMemory over the header's format whatever its
/// metric (the tool never recalls), so the change takes the journal's writer lock and ticks its clock, and a
/// compaction is the library's. A journal ending in a torn or damaged tail is refused (see `verify`).
using EditMemory = PersistentMemory<L1, BruteForceIndex, OneMinusDistance>;
inline EditMemory open_for_edit(const std::string& path) {
  const JournalLoad l = JournalReader(path).read();
  if (l.verdict.kind == JournalVerdict::Kind::Refused) throw JournalError(path, l.verdict);
  if (l.tail.kind != JournalTail::Kind::None)
    throw JournalError("'" + path + "' ends in a " + tail_text(l.tail) +
                       "; see `feeler_memory verify` (PersistentMemory::open sets such a tail aside)");
  EditMemory::Settings s;
  s.memory.layout = DescriptorLayout::plain(l.written.dimension);
  s.origin = l.written.origin;
  return EditMemory::open_as_written(path, s, L1(s.memory.layout));
}

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace detail

inline int relabel(const std::string& path, RecordId id, Label label, double timestamp_s, std::ostream& out) {
  detail::EditMemory pm = detail::open_for_edit(path);
  const std::optional<Record> before = pm.memory().find(id);
  if (!before) throw JournalError("no record with id " + std::to_string(id) + " (removed, or never there)");
  pm.relabel(id, label, timestamp_s, Source::External);  // FsyncPolicy::EveryRecord: on disk when this returns
  const RecordJournalInfo r = *pm.journal_info(id);
  out << "record " << id << " (" << r.origin << " " << r.origin_id << "): " << detail::label_name(before->label)
      << " -> " << detail::label_name(label) << " at clock " << detail::clock_text(r.label_time) << "\n";
  return kOk;
}

inline int forget(const std::string& path, RecordId id, double timestamp_s, std::ostream& out) {
  detail::EditMemory pm = detail::open_for_edit(path);
  const std::optional<RecordJournalInfo> r = pm.journal_info(id);
  if (!r) throw JournalError("no record with id " + std::to_string(id) + " (removed, or never there)");
  pm.remove(id, timestamp_s);
  out << "record " << id << " (" << r->origin << " " << r->origin_id << ") removed at clock "
      << detail::clock_text(pm.clock().now()) << "\n";
  return kOk;
}

/// PersistentMemory::compact (a ReserveIds, then one Add per live record with its current label, the clock of
/// that label and its relabel count, then the evidence), keeping the header as it is. Through a symlink it
/// compacts the file the link points to.
inline int compact(const std::string& path, std::ostream& out) {
  detail::EditMemory pm = detail::open_for_edit(path);
  const auto before = std::filesystem::file_size(pm.real_path());
  const std::size_t dropped = pm.load_report().adds - pm.size();
  pm.compact();
  out << "compacted " << path << ": " << pm.size() << " records kept, " << dropped << " removed dropped, " << before
      << " -> " << std::filesystem::file_size(pm.real_path()) << " bytes\n";
  return kOk;
}

inline int merge(const std::vector<std::string>& inputs, const std::string& output, std::string origin,
                 bool keep_smallest, bool force, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (!fs::exists(in)) throw JournalError("no memory journal at '" + in + "'");
    if (fs::weakly_canonical(in, ec) == fs::weakly_canonical(output, ec) ||
        (fs::exists(output) && fs::equivalent(in, output, ec)))
      throw detail::Usage("the output '" + output + "' is the input '" + in + "': merge writes a new file");
  }
  if (fs::exists(output) && !force) throw detail::Usage("'" + output + "' exists; pass --force to replace it");
  MemoryMerge::Settings s;
  if (keep_smallest) s.on_conflict = MemoryMerge::Settings::OnConflict::KeepSmallest;
  MemoryMerge m(s);
  for (const std::string& in : inputs) {
    const JournalLoad l = m.add_journal(in);
    if (l.tail.kind != JournalTail::Kind::None)
      err << "warning: '" << in << "' ends in a " << detail::tail_text(l.tail) << ", not merged\n";
    out << "read " << in << ": " << l.frames << " frames\n";
  }
  if (origin.empty()) origin = read_journal_format(inputs.front()).origin;
  const MemoryMerge::Written w = m.write_journal(output, origin);  // under OUT's lock: not while a robot writes it
  out << "wrote " << output << " for robot " << origin << ": " << w.records - w.removed << " live records, "
      << w.removed << " removed (kept as tombstones), " << w.evidence << " evidence events";
  if (w.skipped) out << ", " << w.skipped << " known only from relabels or removals (not written)";
  out << "\n";
  for (const auto& [o, id] : m.conflicts())
    err << "warning: record (" << o << ", " << id << ") had two different Adds; kept the smaller\n";
  for (const EventTime& t : m.evidence_conflicts())
    err << "warning: two different Evidence events at clock " << detail::clock_text(t) << "; kept the smaller\n";
  if (!w.directory_error.empty()) {
    err << "warning: " << w.directory_error << " (the rename might not survive a power cut)\n";
    return kFailed;
  }
  return kOk;
}

/// The program: `args` without the program name.
inline int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    if (args.empty() || args[0] == "-h" || args[0] == "--help") {
      (args.empty() ? err : out) << kUsageText;
      return args.empty() ? kUsage : kOk;
    }
    const std::string& cmd = args[0];
    const auto need = [&](std::size_t lo, std::size_t hi) {
      if (args.size() < lo + 1 || args.size() > hi + 1) throw detail::Usage("wrong number of arguments for " + cmd);
    };
    // options "--time S" for relabel and forget
    const auto with_time = [&](std::size_t positional) -> double {
      if (args.size() == positional + 1) return detail::now_s();
      if (args.size() == positional + 3 && args[positional + 1] == "--time")
        return detail::parse_time(args[positional + 2]);
      throw detail::Usage("wrong arguments for " + cmd);
    };
    if (cmd == "verify") {
      need(1, 1);
      return verify(args[1], out, err);
    }
    if (cmd == "info") {
      need(1, 1);
      return info(args[1], out);
    }
    if (cmd == "dump") {
      std::string format = "csv";
      if (args.size() == 4 && args[2] == "--format")
        format = args[3];
      else
        need(1, 1);
      if (format != "csv" && format != "json") throw detail::Usage("--format is csv or json, not '" + format + "'");
      return dump(args[1], format, out);
    }
    if (cmd == "relabel") {
      if (args.size() < 4) throw detail::Usage("relabel needs FILE ID LABEL");
      return relabel(args[1], detail::parse_id(args[2]), detail::parse_label(args[3]), with_time(3), out);
    }
    if (cmd == "forget") {
      if (args.size() < 3) throw detail::Usage("forget needs FILE ID");
      return forget(args[1], detail::parse_id(args[2]), with_time(2), out);
    }
    if (cmd == "compact") {
      need(1, 1);
      return compact(args[1], out);
    }
    if (cmd == "merge") {
      std::vector<std::string> inputs;
      std::string output, origin;
      bool keep = false, force = false;
      for (std::size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "-o" || args[i] == "--origin") {
          if (i + 1 == args.size()) throw detail::Usage(args[i] + " needs a value");
          std::string& value = args[i] == "-o" ? output : origin;
          value = args[++i];
        } else if (args[i] == "--keep-smallest") {
          keep = true;
        } else if (args[i] == "--force") {
          force = true;
        } else if (!args[i].empty() && args[i][0] == '-') {
          throw detail::Usage("unknown option " + args[i]);
        } else {
          inputs.push_back(args[i]);
        }
      }
      if (inputs.empty() || output.empty()) throw detail::Usage("merge needs at least one input and -o OUT");
      return merge(inputs, output, origin, keep, force, out, err);
    }
    throw detail::Usage("unknown command '" + cmd + "'");
  } catch (const detail::Usage& e) {
    err << "feeler_memory: " << e.what() << "\n" << kUsageText;
    return kUsage;
  } catch (const std::exception& e) {
    err << "feeler_memory: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace feeler::memory_tool
