// Regression tests for the defects an outside fault-injection run found in the journal: each failed before the
// persistence component was made one (one reader, one clock, one lock) and passes since. Files are made by hand
// (test::JournalBytes) where a writer would refuse to make them.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>

#include "../../examples/memory_tool/memory_tool.hpp"
#include "persistence/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kDefectsDim = 4;

PM::Settings defects_settings(const std::string& origin = "local") {
  PM::Settings s;
  s.memory.layout = DescriptorLayout::plain(kDefectsDim);
  s.journal.fsync = FsyncPolicy::Never;
  s.origin = origin;
  return s;
}

std::string journal_with(const test::TempDir& dir, const std::string& name, std::size_t records,
                         const PM::Settings& s = defects_settings()) {
  const std::string path = dir.file(name);
  PM pm = PM::open(path, s);
  for (RecordId id = 1; id <= records; ++id)
    pm.add(test::descriptor_for(id, kDefectsDim), id % 2 ? Label::Traversable : Label::NotTraversable, 1.0 * id);
  return path;
}

// The header texts PersistentMemory<> writes for `s`, from a journal it made.
std::vector<std::string> header_texts(const test::TempDir& dir, const PM::Settings& s = defects_settings()) {
  const std::string path = journal_with(dir, "header-source.journal", 0, s);
  const JournalFormat f = read_journal_format(path);
  return {f.layout, f.metric, f.metric_settings, f.similarity, f.similarity_settings, f.origin};
}

// What each consumer says about the file at `path`: "ok", or "refused@<offset>" (any refusal with its byte).
struct Verdicts {
  std::string open, read_only, verify, merge;
};
std::string refusal(const JournalError& e) {
  return "refused@" + (e.offset() ? std::to_string(*e.offset()) : std::string("?"));
}
Verdicts verdicts_of(const std::string& path, const PM::Settings& s = defects_settings()) {
  Verdicts v;
  const auto bytes = test::read_bytes(path);
  try {
    PM::open_read_only(path, s);
    v.read_only = "ok";
  } catch (const JournalError& e) {
    v.read_only = refusal(e);
  }
  try {
    const memory_tool::VerifyReport r = memory_tool::verify_journal(path);
    v.verify = r.ok ? "ok" : "refused@" + std::to_string(*r.first_bad);
  } catch (const JournalError& e) {
    v.verify = "unreadable";
  }
  try {
    MemoryMerge m;
    m.add_journal(path);
    v.merge = "ok";
  } catch (const JournalError& e) {
    v.merge = refusal(e);
  }
  try {
    PM::open(path, s);  // last: a writer may convert or cut the file
    v.open = "ok";
  } catch (const JournalError& e) {
    v.open = refusal(e);
  }
  test::write_bytes(path, bytes);
  return v;
}

test::JournalBytes::Record add_record(RecordId id) {
  test::JournalBytes::Record r;
  r.id = r.origin_id = id;
  r.wall_ns = static_cast<std::int64_t>(id);
  r.values = test::descriptor_for(id, kDefectsDim);
  return r;
}
}  // namespace

TEST_CASE("a 255-byte origin writes journals that reopen: the frame bound counts the names' length bytes") {
  test::TempDir dir;
  const PM::Settings s = defects_settings(std::string(255, 'r'));
  const std::string path = journal_with(dir, "long-name.journal", 3, s);
  { PM::open(path, s).relabel(2, Label::Traversable, 9.0); }
  const PM pm = PM::open(path, s);
  CHECK(pm.size() == 3);
  CHECK(pm.memory().find(2)->label == Label::Traversable);
  CHECK(PM::open_read_only(path, s).size() == 3);
  CHECK(memory_tool::verify_journal(path).ok);
  MemoryMerge m;
  m.add_journal(path);
  CHECK(m.size() == 3);
  m.write_journal(dir.file("merged.journal"), s.origin);
  CHECK(PM::open_read_only(dir.file("merged.journal"), s).size() == 3);
}

TEST_CASE("a path holding a NUL byte is refused before anything is opened; the journal it would cut to is intact") {
  test::TempDir dir;
  const std::string path = journal_with(dir, "j", 10);
  const auto before = test::read_bytes(path);
  const std::string cut = path + std::string(1, '\0') + "x";  // the system would see `path`
  CHECK_THROWS_WITH_AS(PM::open(cut, defects_settings()), doctest::Contains("NUL"), InvalidArgument);
  CHECK_THROWS_AS(PM::open_read_only(cut, defects_settings()), InvalidArgument);
  CHECK_THROWS_AS(MemoryMerge().add_journal(cut), InvalidArgument);
  CHECK(test::read_bytes(path) == before);  // neither truncated nor overwritten by a lock's note
  CHECK(PM::open(path, defects_settings()).size() == 10);
}

TEST_CASE(
    "the lock follows the file, not its name: a symlink shares it, hard links are refused, compaction keeps "
    "the link") {
  test::TempDir dir;
  const PM::Settings s = defects_settings();
  const std::string path = journal_with(dir, "real.journal", 3);
  const std::string link = dir.file("link.journal");
  std::filesystem::create_symlink(path, link);
  {
    PM robot = PM::open(link, s);
    CHECK_THROWS_WITH_AS(PM::open(path, s), doctest::Contains("open for writing by another process"), JournalError);
    std::ostringstream out, err;
    CHECK(memory_tool::run({"compact", path}, out, err) == memory_tool::kFailed);  // the tool takes the same lock
    robot.add(test::descriptor_for(4, kDefectsDim), Label::Traversable, 4.0);
    robot.compact();
    CHECK(std::filesystem::is_symlink(link));  // the file the link names was compacted, the link kept
    robot.add(test::descriptor_for(5, kDefectsDim), Label::Traversable, 5.0);
  }
  CHECK(PM::open_read_only(path, s).size() == 5);  // every write through the link is in the file
  CHECK(std::filesystem::exists(path + ".lock"));
  CHECK_FALSE(std::filesystem::exists(link + ".lock"));

  const std::string hard = dir.file("hard.journal");
  std::filesystem::create_hard_link(path, hard);
  CHECK_THROWS_WITH_AS(PM::open(hard, s), doctest::Contains("hard links"), JournalError);
  CHECK_THROWS_WITH_AS(PM::open(path, s), doctest::Contains("hard links"), JournalError);
  CHECK(PM::open_read_only(hard, s).size() == 5);  // reading through either name is fine
  std::filesystem::remove(hard);
  CHECK(PM::open(path, s).size() == 5);
}

TEST_CASE("an event at {INT64_MAX, UINT32_MAX} is refused at its offset by every reader: the clock never sees it") {
  test::TempDir dir;
  const std::string path = dir.file("late.journal");
  test::JournalBytes j = test::JournalBytes::header(3, kDefectsDim, header_texts(dir));
  j.record(add_record(1));
  const std::uint64_t at = j.bytes.size();
  test::JournalBytes::Record late = add_record(2);
  late.wall_ns = std::numeric_limits<std::int64_t>::max();
  late.counter = std::numeric_limits<std::uint32_t>::max();
  j.record(late);
  test::write_bytes(path, j.bytes);
  const std::string refused = "refused@" + std::to_string(at);
  const Verdicts v = verdicts_of(path);
  CHECK(v.open == refused);
  CHECK(v.read_only == refused);
  CHECK(v.verify == refused);
  CHECK(v.merge == refused);
  // A history handed to the merge in memory, too.
  const std::vector<float> d = test::descriptor_for(1, kDefectsDim);
  const JournalEvent e{.kind = JournalEvent::Kind::Add,
                       .id = 1,
                       .origin = "peer",
                       .origin_id = 1,
                       .time = {std::numeric_limits<std::int64_t>::max(), 7, "peer"},
                       .descriptor = d};
  CHECK_THROWS_WITH_AS(MemoryMerge().add_history(read_journal_format(dir.file("header-source.journal")), {&e, 1}),
                       doctest::Contains("range"), InvalidArgument);
}

TEST_CASE("the hybrid clock stays inside its range: timestamps clamp, readings beyond are refused, no overflow") {
  HybridClock c("r");
  CHECK(c.tick(std::numeric_limits<double>::infinity()).wall_ns == kEventTimeLimitNs);
  CHECK(c.tick(1.0) == EventTime{kEventTimeLimitNs, 1, "r"});  // the counter orders what comes after
  CHECK_THROWS_AS(c.observe({std::numeric_limits<std::int64_t>::max(), 0, "p"}), InvalidArgument);
  CHECK_THROWS_AS(c.observe({-kEventTimeLimitNs - 1, 0, "p"}), InvalidArgument);
  c.observe({kEventTimeLimitNs, std::numeric_limits<std::uint32_t>::max() - 1, "p"});
  CHECK(c.tick(0.0) == EventTime{kEventTimeLimitNs, std::numeric_limits<std::uint32_t>::max(), "r"});
  CHECK_THROWS_WITH_AS(c.tick(0.0), doctest::Contains("end of its range"), InvalidArgument);
  HybridClock borrow("r");  // four billion events in one nanosecond borrow the next one
  borrow.observe({100, std::numeric_limits<std::uint32_t>::max(), "p"});
  CHECK(borrow.tick(0.0) == EventTime{101, 0, "r"});
  CHECK(HybridClock("r").tick(-std::numeric_limits<double>::infinity()).wall_ns == 0);  // the clock never runs back
}

TEST_CASE(
    "every reader gives the same verdict: NaN or 1e30 values, origin id 2^64-1, ReserveIds 2^64-1, and "
    "dimensions of 2^28 and 2^32-1") {
  test::TempDir dir;
  const std::vector<std::string> texts = header_texts(dir);
  const std::string path = dir.file("crafted.journal");
  const auto with_frame = [&](const test::JournalBytes::Record& r) {
    test::JournalBytes j = test::JournalBytes::header(3, kDefectsDim, texts);
    j.record(add_record(1));
    const std::uint64_t at = j.bytes.size();
    j.record(r);
    test::write_bytes(path, j.bytes);
    return "refused@" + std::to_string(at);
  };
  const auto all_say = [&](const std::string& want) {
    const Verdicts v = verdicts_of(path);
    CHECK(v.open == want);
    CHECK(v.read_only == want);
    CHECK(v.verify == want);
    CHECK(v.merge == want);
  };
  test::JournalBytes::Record nan = add_record(2);
  nan.values[1] = std::numeric_limits<float>::quiet_NaN();
  all_say(with_frame(nan));
  test::JournalBytes::Record huge = add_record(2);
  huge.values[3] = 1e30f;
  all_say(with_frame(huge));
  test::JournalBytes::Record last_identity = add_record(2);
  last_identity.origin_id = std::numeric_limits<std::uint64_t>::max();
  all_say(with_frame(last_identity));
  test::JournalBytes::Record reserve = add_record(0);
  reserve.kind = 4;
  reserve.id = std::numeric_limits<std::uint64_t>::max();  // every id handed out: readable, adds refused
  reserve.origin = reserve.clock_origin = "";
  reserve.values.clear();
  with_frame(reserve);
  all_say("ok");
  for (const std::uint32_t dim : {std::uint32_t{1} << 28, std::numeric_limits<std::uint32_t>::max()}) {
    CAPTURE(dim);
    test::write_bytes(path, test::JournalBytes::header(3, dim, texts).bytes);  // 100 bytes that claim gigabytes
    all_say("refused@16");
  }
}

TEST_CASE(
    "side files never follow a symlink: the lock, a compaction's and a merge's temporary, the quarantine; a "
    "merge input named OUT.tmp stays") {
  test::TempDir dir;
  const PM::Settings s = defects_settings();
  const std::string victim = dir.file("victim");
  const std::vector<unsigned char> precious = {'p', 'r', 'e', 'c', 'i', 'o', 'u', 's'};
  test::write_bytes(victim, precious);

  const std::string path = dir.file("a.journal");
  std::filesystem::create_symlink(victim, path + ".lock");
  CHECK_THROWS_WITH_AS(PM::open(path, s), doctest::Contains("symlink"), JournalError);
  CHECK(test::read_bytes(victim) == precious);
  std::filesystem::remove(path + ".lock");
  std::filesystem::create_hard_link(victim, path + ".lock");  // a lock that is another file's second name
  CHECK_THROWS_WITH_AS(PM::open(path, s), doctest::Contains("not a regular file of its own"), JournalError);
  CHECK(test::read_bytes(victim) == precious);
  std::filesystem::remove(path + ".lock");

  journal_with(dir, "a.journal", 3);
  std::filesystem::create_symlink(victim, path + ".tmp");
  { PM::open(path, s).compact(); }
  CHECK(test::read_bytes(victim) == precious);
  CHECK(PM::open_read_only(path, s).size() == 3);

  const std::string out = dir.file("out.journal");
  std::filesystem::create_symlink(victim, out + ".tmp");
  MemoryMerge m;
  m.add_journal(path);
  m.write_journal(out, "local");
  CHECK(test::read_bytes(victim) == precious);
  CHECK(PM::open_read_only(out, s).size() == 3);

  const std::string out2 = dir.file("out2.journal");
  std::filesystem::copy_file(path, out2 + ".tmp");
  const auto input = test::read_bytes(out2 + ".tmp");
  std::ostringstream o, e;
  CHECK(memory_tool::run({"merge", out2 + ".tmp", "-o", out2}, o, e) == memory_tool::kOk);
  CHECK(test::read_bytes(out2 + ".tmp") == input);  // the input is still there
  CHECK(PM::open_read_only(out2, s).size() == 3);

  auto bytes = test::read_bytes(path);
  const std::uint64_t end = bytes.size();
  bytes.resize(end + 7, 0x5A);  // a torn final frame
  test::write_bytes(path, bytes);
  const std::string side = path + ".quarantine-" + std::to_string(end);
  std::filesystem::create_symlink(victim, side);
  {
    const PM pm = PM::open(path, s);
    CHECK(pm.load_report().tail.quarantine_path == side + "-2");
    CHECK(test::read_bytes(side + "-2") == std::vector<unsigned char>(7, 0x5A));
  }
  CHECK(test::read_bytes(victim) == precious);
}

TEST_CASE(
    "a damaged final frame: a removal or a correction to NotTraversable is applied, an Add, a correction to "
    "Traversable or an Evidence is lost, and the report names each") {
  struct Case {
    const char* name;
    JournalEvent::Kind kind;
    bool salvaged;
  };
  for (const Case c :
       {Case{"remove", JournalEvent::Kind::Remove, true},
        Case{"relabel to not traversable", JournalEvent::Kind::Relabel, true},
        Case{"relabel to traversable", JournalEvent::Kind::Relabel, false}, Case{"add", JournalEvent::Kind::Add, false},
        Case{"reserve ids", JournalEvent::Kind::ReserveIds, true},
        Case{"evidence", JournalEvent::Kind::Evidence, false}}) {
    CAPTURE(c.name);
    test::TempDir dir;
    const PM::Settings s = defects_settings();
    const std::string path = journal_with(dir, "d.journal", 4);  // records 1 and 3 traversable
    std::uint64_t final_at = 0;
    {
      PM pm = PM::open(path, s);
      final_at = test::read_bytes(path).size();
      const std::string name = c.name;
      if (name == "remove") pm.remove(3, 9.0);
      if (name == "relabel to not traversable") pm.relabel(3, Label::NotTraversable, 9.0);
      if (name == "relabel to traversable") pm.relabel(2, Label::Traversable, 9.0);
      if (name == "add") pm.add(test::descriptor_for(5, kDefectsDim), Label::Traversable, 9.0);
      if (name == "evidence") pm.add_evidence(Evidence{.record = 1, .outcome = Label::Traversable}, 9.0);
    }
    if (c.kind == JournalEvent::Kind::ReserveIds) {  // only a compaction writes one: make it the final frame
      test::JournalBytes j;
      j.bytes = test::read_bytes(path);
      test::JournalBytes::Record r;
      r.kind = 4, r.id = 100, r.origin = r.clock_origin = "";
      j.record(r);
      test::write_bytes(path, j.bytes);
    }
    auto bytes = test::read_bytes(path);
    // A reserved byte no field reads (the fourth of a record event's payload, the sixth of an Evidence's): the
    // fields still decode, the CRC fails.
    bytes[final_at + 8 + (c.kind == JournalEvent::Kind::Evidence ? 5 : 3)] ^= 0x40;
    test::write_bytes(path, bytes);
    const std::uint64_t next = c.kind == JournalEvent::Kind::ReserveIds ? 100 : 5;
    const auto check = [&](const PM& pm) {
      const JournalTail& t = pm.load_report().tail;
      CHECK(t.kind == JournalTail::Kind::Damaged);
      CHECK(t.offset == final_at);
      REQUIRE(t.event.has_value());
      CHECK(*t.event == c.kind);
      CHECK(t.salvaged == c.salvaged);
      CHECK(pm.memory().find(3).has_value() == (c.kind != JournalEvent::Kind::Remove));
      if (c.kind == JournalEvent::Kind::Relabel && c.salvaged)
        CHECK(pm.memory().find(3)->label == Label::NotTraversable);
      CHECK(pm.memory().find(2)->label == Label::NotTraversable);  // never corrected to Traversable on a damaged word
      CHECK_FALSE(pm.memory().find(5).has_value());
      CHECK(pm.memory().next_id() == next);
      CHECK(pm.evidence_count() == 0);
    };
    check(PM::open_read_only(path, s));  // in memory only: the file is left as it is
    CHECK(test::read_bytes(path) == bytes);
    {
      const PM pm = PM::open(path, s);
      check(pm);
      CHECK(test::read_bytes(pm.load_report().tail.quarantine_path) ==
            std::vector<unsigned char>(bytes.begin() + static_cast<std::ptrdiff_t>(final_at), bytes.end()));
    }
    const PM again = PM::open_read_only(path, s);  // what was applied was journalled anew: it lasts
    CHECK(again.load_report().tail.kind == JournalTail::Kind::None);
    CHECK(again.memory().find(3).has_value() == (c.kind != JournalEvent::Kind::Remove));
    CHECK(again.memory().next_id() == next);
  }
}

TEST_CASE(
    "smaller defects: verify on /dev/zero, messages that repeat a layout, run to 1,000 characters or do not "
    "say which origin to use") {
  std::ostringstream out, err;
  CHECK(memory_tool::run({"verify", "/dev/zero"}, out, err) == memory_tool::kUsage);  // unreadable: not a file
  CHECK(err.str().find("not a regular file") != std::string::npos);
  test::TempDir dir;
  CHECK(memory_tool::run({"verify", dir.path}, out, err) == memory_tool::kUsage);

  // A header whose dimension is not the memory's under the same layout id: say the dimensions, not the id twice.
  std::vector<std::string> texts = header_texts(dir);
  const std::string path = dir.file("eight.journal");
  test::write_bytes(path, test::JournalBytes::header(3, 8, texts).bytes);
  try {
    PM::open_read_only(path, defects_settings());
    FAIL("opened a journal of another dimension");
  } catch (const JournalError& e) {
    const std::string what = e.what();
    CHECK(what.find("8-value") != std::string::npos);
    CHECK(what.find(texts[0]) == what.rfind(texts[0]));  // the layout at most once
  }

  // Two long layouts that differ at the end: a message of a few hundred characters that shows where.
  DescriptorLayout a{"long", "v1", 400, {}};
  for (std::size_t b = 0; b < 100; ++b) a.blocks.push_back({"block" + std::to_string(b), 4 * b, 4, 1.0f, 1.0f});
  DescriptorLayout b = a;
  b.blocks.back().weight = 2.0f;
  PM::Settings sa = defects_settings(), sb = defects_settings();
  sa.memory.layout = a, sb.memory.layout = b;
  { PM::open(dir.file("long.journal"), sa); }
  try {
    PM::open_read_only(dir.file("long.journal"), sb);
    FAIL("opened a journal of another layout");
  } catch (const JournalError& e) {
    const std::string what = e.what();
    CHECK(what.size() < 600);
    CHECK(what.find("block99=396+4*1~1") != std::string::npos);
    CHECK(what.find("block99=396+4*2~1") != std::string::npos);
  }

  // Another robot's journal: the refusal says how to read it.
  journal_with(dir, "robot-a.journal", 1, defects_settings("robot-a"));
  CHECK_THROWS_WITH_AS(PM::open_read_only(dir.file("robot-a.journal"), defects_settings("robot-b")),
                       doctest::Contains("origin = 'robot-a'"), JournalError);
}
