// feeler_memory's commands, as functions over streams so the tests run them in-process. The library never
// prints; this program does. See README.md beside it.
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
#include <feeler/memory/detail/crc32.hpp>
#include <feeler/memory/detail/file.hpp>
#include <feeler/memory/detail/journal_codec.hpp>
#include <feeler/memory/journal.hpp>
#include <feeler/memory/merge.hpp>

namespace feeler::memory_tool {

inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;  ///< verify: the file is damaged; other commands: the change was refused or failed
inline constexpr int kUsage = 2;   ///< bad arguments, or (verify) the file could not be read

inline const char* const kUsageText =
    "usage: feeler_memory COMMAND ...\n"
    "  info FILE                          header, frames, records per label, origin and source, time span\n"
    "  verify FILE                        check every frame's CRC and the history (read-only); exit 0 ok,\n"
    "                                     1 damaged (the first bad frame's byte offset is printed), 2 unreadable\n"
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
  std::size_t frames = 0;      ///< frames whose CRCs hold
  std::size_t bad_frames = 0;  ///< complete frames failing their payload CRC (the walk goes on past them)
  std::uint64_t size = 0;
  std::optional<std::uint64_t> first_bad{};  ///< byte offset of the first bad frame (or of the header)
  std::string problem{};                     ///< what is wrong there
};

/// Reads `path` (opened O_RDONLY) and checks the header, every frame's length and payload CRCs, and, when
/// they hold, the history (kinds, labels, increasing ids, relabels and removals of live records).
/// Throws JournalError when the file cannot be read.
inline VerifyReport verify_journal(const std::string& path) {
  using namespace feeler::detail;
  VerifyReport v;
  const std::vector<unsigned char> bytes = File<>::open_read(path).read_all();
  v.size = bytes.size();
  const auto bad = [&](std::uint64_t at, std::string what) {
    if (!v.first_bad) {
      v.first_bad = at;
      v.problem = std::move(what);
    }
    v.ok = false;
  };
  const HeaderDecode h = decode_header(bytes.data(), bytes.size());
  if (!h.fields) {
    bad(0, h.error == "unsupported version" ? "format version " + std::to_string(h.version) + " (this build reads 2)"
                                            : "header: " + h.error);
    return v;
  }
  const std::size_t dim = h.fields->dimension;
  const std::size_t max_len = kPayloadFixedBytes + 2 * kMaxOriginBytes + 4 * dim;
  std::size_t off = h.bytes;
  while (off < bytes.size()) {
    const std::size_t left = bytes.size() - off;
    const unsigned char* f = bytes.data() + off;
    if (left < 8) {
      bad(off, "torn tail: " + std::to_string(left) + " bytes, too short for a frame");
      break;
    }
    const std::uint32_t len = get_u32(f);
    if (crc32(f, 4) != get_u32(f + 4)) {
      if (all_zero(f, left))
        bad(off, "zero-filled tail of " + std::to_string(left) + " bytes (a write that never finished)");
      else
        bad(off,
            "frame length damaged (CRC mismatch); the " + std::to_string(left) + " bytes from here cannot be checked");
      break;
    }
    if (len < kPayloadFixedBytes || len > max_len) {
      bad(off, "frame has an impossible length " + std::to_string(len));
      break;
    }
    if (left < len + kFrameOverhead) {
      bad(off, "torn tail: an incomplete final frame (" + std::to_string(left) + " of " +
                   std::to_string(len + kFrameOverhead) + " bytes)");
      break;
    }
    if (crc32(f + 8, len) != get_u32(f + 8 + len)) {
      bad(off, "frame payload damaged (CRC mismatch)");
      ++v.bad_frames;
    } else {
      ++v.frames;
    }
    off += len + kFrameOverhead;
  }
  if (!v.ok) return v;
  // the CRCs hold: the decoder's checks, and a replay of the ids
  const JournalFormat f{dim,
                        h.fields->layout,
                        h.fields->metric,
                        h.fields->metric_settings,
                        h.fields->similarity,
                        h.fields->similarity_settings,
                        h.fields->origin};
  std::set<RecordId> live;
  std::optional<RecordId> last_add;
  try {
    scan_journal(path, f, [&](const JournalEvent& e) {
      switch (e.kind) {
        case JournalEvent::Kind::Add:
          if (last_add && e.id <= *last_add)
            throw JournalError("record " + std::to_string(e.id) + " added after record " + std::to_string(*last_add) +
                                   " (ids must increase)",
                               e.offset);
          if (e.id == kLastRecordId) throw JournalError("record id 2^64-1 leaves no next id", e.offset);
          last_add = e.id;
          live.insert(e.id);
          break;
        case JournalEvent::Kind::Relabel:
        case JournalEvent::Kind::Remove:
          if (!live.count(e.id))
            throw JournalError(std::string(e.kind == JournalEvent::Kind::Relabel ? "a relabel" : "a removal") +
                                   " of record " + std::to_string(e.id) + ", which is not live",
                               e.offset);
          if (e.kind == JournalEvent::Kind::Remove) live.erase(e.id);
          break;
        case JournalEvent::Kind::ReserveIds:
          break;
      }
    });
  } catch (const JournalError& e) {
    bad(e.offset().value_or(0), e.what());
  }
  return v;
}

// ---- the commands -----------------------------------------------------------------------------------------

inline int info(const std::string& path, std::ostream& out) {
  const detail::Loaded l = detail::load(path);
  const JournalFormat& f = l.format;
  out << "file: " << path << " (" << std::filesystem::file_size(path) << " bytes)\n"
      << "format: 2, dimension " << f.dimension << ", layout " << f.layout << "\n"
      << "metric: " << f.metric << (f.metric_settings.empty() ? "" : " (" + f.metric_settings + ")") << "\n"
      << "similarity: " << (f.similarity.empty() ? "-" : f.similarity)
      << (f.similarity_settings.empty() ? "" : " (" + f.similarity_settings + ")") << "\n"
      << "origin: " << f.origin << "\n"
      << "frames: " << l.load.frames << " (adds " << l.load.adds << ", relabels " << l.load.relabels << ", removes "
      << l.load.removes << "), header " << l.load.header_bytes << " bytes\n"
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
  out << "damaged: " << path << ": first bad frame at byte offset " << *v.first_bad << ": " << v.problem << "\n";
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

/// A journal opened for one change by this tool: the writer lock, its records, and its clock.
struct Edit {
  feeler::detail::WriterLock<> lock;
  Loaded l;
  EventTime clock;

  explicit Edit(const std::string& path) : lock(feeler::detail::WriterLock<>::acquire(path)), l(load(path)) {
    if (l.load.tail.kind != JournalTail::Kind::None)
      throw JournalError("'" + path + "' ends in a " + tail_text(l.load.tail) +
                         "; see `feeler_memory verify` (PersistentMemory::open sets such a tail aside)");
    clock = l.load.latest;
  }
  const MergedRecord& live(RecordId id) const {
    const auto it = l.by_local_id.find(id);
    if (it == l.by_local_id.end()) throw JournalError("no record with id " + std::to_string(id));
    if (it->second->removed()) throw JournalError("record " + std::to_string(id) + " was removed");
    return *it->second;
  }
  // The hybrid logical clock, as PersistentMemory ticks it.
  EventTime tick(double timestamp_s) {
    const std::int64_t now = feeler::detail::to_wall_ns(timestamp_s);
    if (now > clock.wall_ns) {
      clock.wall_ns = now;
      clock.counter = 0;
    } else if (++clock.counter == 0) {
      ++clock.wall_ns;
    }
    clock.origin = l.format.origin;
    return clock;
  }
  void append(const std::string& path, const JournalEvent& e) {
    JournalWriter w(feeler::detail::File<>::open_existing(path), l.load.valid_bytes, l.format.dimension, {});
    w.append(e);  // FsyncPolicy::EveryRecord: on disk when this returns
  }
};

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace detail

inline int relabel(const std::string& path, RecordId id, Label label, double timestamp_s, std::ostream& out) {
  detail::Edit ed(path);
  const MergedRecord& r = ed.live(id);
  const JournalEvent e{.kind = JournalEvent::Kind::Relabel,
                       .id = id,
                       .label = label,
                       .source = Source::External,
                       .timestamp_s = timestamp_s,
                       .origin = r.origin,
                       .origin_id = r.origin_id,
                       .time = ed.tick(timestamp_s)};
  ed.append(path, e);
  out << "record " << id << " (" << r.origin << " " << r.origin_id << "): " << detail::label_name(r.label) << " -> "
      << detail::label_name(label) << " at clock " << detail::clock_text(e.time) << "\n";
  return kOk;
}

inline int forget(const std::string& path, RecordId id, double timestamp_s, std::ostream& out) {
  detail::Edit ed(path);
  const MergedRecord& r = ed.live(id);
  const JournalEvent e{.kind = JournalEvent::Kind::Remove,
                       .id = id,
                       .timestamp_s = timestamp_s,
                       .origin = r.origin,
                       .origin_id = r.origin_id,
                       .time = ed.tick(timestamp_s)};
  ed.append(path, e);
  out << "record " << id << " (" << r.origin << " " << r.origin_id << ") removed at clock "
      << detail::clock_text(e.time) << "\n";
  return kOk;
}

/// The same rewrite as PersistentMemory::compact (a ReserveIds, then one Add per live record with its current
/// label, the clock of that label and its relabel count), keeping the header as it is.
inline int compact(const std::string& path, std::ostream& out) {
  detail::Edit ed(path);
  const auto before = std::filesystem::file_size(path);
  RecordId next = 1;
  if (const auto it = ed.l.state.next_ids().find(ed.l.format.origin); it != ed.l.state.next_ids().end())
    next = it->second;
  std::vector<JournalEvent> events{JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = next}};
  std::size_t dropped = 0;
  for (const auto& [id, r] : ed.l.by_local_id) {
    if (r->removed()) {
      ++dropped;
      continue;
    }
    events.push_back(r->add_event(id));
  }
  const auto w = JournalWriter::write_atomically(path, ed.l.format, events);
  out << "compacted " << path << ": " << events.size() - 1 << " records kept, " << dropped << " removed dropped, "
      << before << " -> " << w.end << " bytes\n";
  if (!w.directory_error.empty()) {
    out << "warning: " << w.directory_error << " (the rename might not survive a power cut)\n";
    return kFailed;
  }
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
  std::optional<feeler::detail::WriterLock<>> lock;
  if (fs::exists(output)) lock.emplace(feeler::detail::WriterLock<>::acquire(output));  // not while a robot writes it
  const MemoryMerge::Written w = m.write_journal(output, origin);
  out << "wrote " << output << " for robot " << origin << ": " << w.records - w.removed << " live records, "
      << w.removed << " removed (kept as tombstones)";
  if (w.skipped) out << ", " << w.skipped << " known only from relabels or removals (not written)";
  out << "\n";
  for (const auto& [o, id] : m.conflicts())
    err << "warning: record (" << o << ", " << id << ") had two different Adds; kept the smaller\n";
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
