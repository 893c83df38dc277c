// feeler_memory's commands (examples/memory_tool/memory_tool.hpp) on real journals in a temporary directory.
#include <doctest/doctest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <csignal>

#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../../examples/memory_tool/memory_tool.hpp"
#include "persistence/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {

constexpr std::size_t kDim = 8;

PM::Settings settings(const std::string& origin, std::size_t dim = kDim) {
  PM::Settings s;
  s.memory.layout = DescriptorLayout::plain(dim);
  s.journal.fsync = FsyncPolicy::Never;
  s.origin = origin;
  return s;
}

struct Run {
  int code;
  std::string out, err;
};
Run run(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int code = memory_tool::run(args, out, err);
  return {code, out.str(), err.str()};
}

// alpha: 6 records (one relabelled, one removed); beta: 3 records.
void make_journals(const test::TempDir& dir) {
  auto a = PM::open(dir.file("alpha.journal"), settings("alpha"));
  for (std::uint64_t i = 1; i <= 6; ++i)
    a.add(test::descriptor_for(i, kDim), i % 2 ? Label::Traversable : Label::NotTraversable,
          10.0 * static_cast<double>(i));
  a.relabel(2, Label::Traversable, 70.0);
  a.remove(3, 80.0);
  a.sync();
  auto b = PM::open(dir.file("beta.journal"), settings("beta"));
  for (std::uint64_t i = 1; i <= 3; ++i)
    b.add(test::descriptor_for(100 + i, kDim), Label::NotTraversable, 5.0 * static_cast<double>(i));
  b.sync();
}

// Where each frame begins: the valid ones, then the one the reader stopped at (it checks the history too).
std::vector<std::uint64_t> frame_offsets(const std::string& path) {
  std::vector<std::uint64_t> offs;
  const JournalLoad l =
      JournalReader(path).read(std::nullopt, [&](const JournalEvent& e) { offs.push_back(e.offset); });
  if (!l.verdict.ok()) offs.push_back(l.verdict.offset);
  return offs;
}

struct timespec mtime_of(const std::string& path) {
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  return st.st_mtim;
}
bool same(const struct timespec& a, const struct timespec& b) { return a.tv_sec == b.tv_sec && a.tv_nsec == b.tv_nsec; }

std::string canonical(const std::string& path) {
  MemoryMerge m;
  m.add_journal(path);
  return m.canonical_dump();
}

}  // namespace

TEST_CASE("memory tool: usage") {
  CHECK(run({}).code == memory_tool::kUsage);
  CHECK(run({"--help"}).code == memory_tool::kOk);
  const Run r = run({"frobnicate"});
  CHECK(r.code == memory_tool::kUsage);
  CHECK(r.err.find("unknown command 'frobnicate'") != std::string::npos);
  CHECK(r.err.find("usage: feeler_memory") != std::string::npos);
  CHECK(run({"relabel", "x", "1"}).code == memory_tool::kUsage);
  CHECK(run({"relabel", "x", "one", "traversable"}).code == memory_tool::kUsage);
  CHECK(run({"relabel", "x", "1", "maybe"}).code == memory_tool::kUsage);
  CHECK(run({"forget", "x", "1", "--time", "soon"}).code == memory_tool::kUsage);
  CHECK(run({"dump", "x", "--format", "xml"}).code == memory_tool::kUsage);
  CHECK(run({"merge", "a"}).code == memory_tool::kUsage);
  CHECK(run({"merge", "-o", "x"}).code == memory_tool::kUsage);
}

TEST_CASE("memory tool: info and dump") {
  test::TempDir dir;
  make_journals(dir);
  const std::string a = dir.file("alpha.journal");
  Run r = run({"info", a});
  REQUIRE(r.code == 0);
  CHECK(r.out.find("origin: alpha") != std::string::npos);
  CHECK(r.out.find("frames: 8 (adds 6, relabels 1, removes 1)") != std::string::npos);
  CHECK(r.out.find("records: 5 live (traversable 3, not_traversable 2), 1 removed") != std::string::npos);
  CHECK(r.out.find("by origin: alpha 5;") != std::string::npos);
  CHECK(r.out.find("by source: probe 5, stuck 0, external 0") != std::string::npos);
  CHECK(r.out.find("time span: 10 .. 60 s") != std::string::npos);
  CHECK(r.out.find("tail: none") != std::string::npos);

  r = run({"dump", a});
  REQUIRE(r.code == 0);
  std::istringstream lines(r.out);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  REQUIRE(rows.size() == 7);  // header + 6 records (the removed one flagged)
  CHECK(rows[0].rfind("local_id,origin,origin_id,label,removed,source,timestamp_s,relabels,", 0) == 0);
  CHECK(rows[2].rfind("2,alpha,2,traversable,0,probe,20,1,", 0) == 0);  // relabelled
  CHECK(rows[3].rfind("3,alpha,3,traversable,1,probe,30,0,", 0) == 0);  // removed
  const std::vector<float> d1 = test::descriptor_for(1, kDim);
  CHECK(rows[1].find("," + memory_tool::detail::fmt_float(d1[0]) + ",") != std::string::npos);

  r = run({"dump", a, "--format", "json"});
  REQUIRE(r.code == 0);
  CHECK(r.out.rfind("{\"file\":", 0) == 0);
  CHECK(r.out.find("\"local_id\":2,\"origin\":\"alpha\",\"origin_id\":2,\"label\":\"traversable\",\"removed\":false") !=
        std::string::npos);
  CHECK(r.out.find("\"removed\":true") != std::string::npos);
  CHECK(r.out.find("\"relabels\":1") != std::string::npos);

  CHECK(run({"info", dir.file("missing")}).code == memory_tool::kFailed);
}

TEST_CASE("memory tool: verify finds the first bad frame and never writes") {
  test::TempDir dir;
  make_journals(dir);
  const std::string a = dir.file("alpha.journal");
  const std::vector<unsigned char> original = test::read_bytes(a);
  struct timespec old_times[2] = {{1000000000, 0}, {1000000000, 0}};
  REQUIRE(::utimensat(AT_FDCWD, a.c_str(), old_times, 0) == 0);
  const struct timespec original_mtime = mtime_of(a);
  Run r = run({"verify", a});
  CHECK(r.code == 0);
  CHECK(test::read_bytes(a) == original);
  CHECK(same(mtime_of(a), original_mtime));
  CHECK(r.out.find("ok: ") == 0);
  CHECK(r.out.find("8 frames") != std::string::npos);

  const std::vector<unsigned char> good = test::read_bytes(a);
  const std::vector<std::uint64_t> offs = frame_offsets(a);
  REQUIRE(offs.size() == 8);
  const auto check_damage = [&](std::size_t flip_at, std::uint64_t expect_offset, const std::string& what) {
    CAPTURE(flip_at);
    std::vector<unsigned char> bad = good;
    bad[flip_at] ^= 0x10;
    const std::string path = dir.file("damaged-" + std::to_string(flip_at));
    test::write_bytes(path, bad);
    // an older mtime, so a write within the same clock tick would still show
    struct timespec times[2] = {{1000000000, 0}, {1000000000, 0}};
    REQUIRE(::utimensat(AT_FDCWD, path.c_str(), times, 0) == 0);
    const struct timespec before = mtime_of(path);
    const Run v = run({"verify", path});
    CHECK(v.code == memory_tool::kFailed);
    CHECK(v.out.find("first bad frame at byte offset " + std::to_string(expect_offset) + ":") != std::string::npos);
    CHECK(v.out.find(what) != std::string::npos);
    CHECK(test::read_bytes(path) == bad);
    CHECK(same(mtime_of(path), before));
    CHECK_FALSE(std::filesystem::exists(path + ".lock"));
  };
  check_damage(offs[2] + 20, offs[2], "payload damaged");      // a payload byte of the third frame
  check_damage(offs[5] + 1, offs[5], "frame length damaged");  // its length field
  check_damage(offs[7] + 14, offs[7], "payload damaged");      // the final frame (a damaged tail)
  check_damage(30, 0, "header");

  // two bad payloads: the walk goes on past the first and counts both
  std::vector<unsigned char> two = good;
  two[offs[1] + 30] ^= 1;
  two[offs[4] + 30] ^= 1;
  test::write_bytes(dir.file("two"), two);
  r = run({"verify", dir.file("two")});
  CHECK(r.code == 1);
  CHECK(r.out.find("byte offset " + std::to_string(offs[1]) + ":") != std::string::npos);
  CHECK(r.out.find("2 frames fail their CRC") != std::string::npos);

  // a torn final frame and a zero-filled tail are reported too
  std::vector<unsigned char> torn(good.begin(), good.end() - 5);
  test::write_bytes(dir.file("torn"), torn);
  r = run({"verify", dir.file("torn")});
  CHECK(r.code == 1);
  CHECK(r.out.find("byte offset " + std::to_string(offs[7]) + ": torn tail") != std::string::npos);
  std::vector<unsigned char> zeros = good;
  zeros.resize(good.size() + 100, 0);
  test::write_bytes(dir.file("zeros"), zeros);
  r = run({"verify", dir.file("zeros")});
  CHECK(r.code == 1);
  CHECK(r.out.find("byte offset " + std::to_string(good.size()) + ": zero-filled tail") != std::string::npos);

  // unreadable: exit 2
  CHECK(run({"verify", dir.file("missing")}).code == memory_tool::kUsage);
}

TEST_CASE("memory tool: verify checks the history behind valid CRCs") {
  test::TempDir dir;
  const std::string path = dir.file("h.journal");
  const JournalFormat f = {kDim, DescriptorLayout::plain(kDim).id(), "ScaledL1", "", "exponential", "", "h"};
  const std::vector<float> d(kDim, 0.5f);
  const JournalEvent events[] = {
      {.kind = JournalEvent::Kind::Add, .id = 1, .origin = "h", .origin_id = 1, .time = {1, 0, "h"}, .descriptor = d},
      {.kind = JournalEvent::Kind::Relabel, .id = 9, .origin = "h", .origin_id = 9, .time = {2, 0, "h"}}};
  JournalWriter::write_atomically(path, f, events);
  const std::vector<std::uint64_t> offs = frame_offsets(path);
  const Run r = run({"verify", path});
  CHECK(r.code == 1);
  CHECK(r.out.find("byte offset " + std::to_string(offs[1]) + ":") != std::string::npos);
  CHECK(r.out.find("not live") != std::string::npos);
}

TEST_CASE("memory tool: relabel, forget and compact") {
  test::TempDir dir;
  make_journals(dir);
  const std::string a = dir.file("alpha.journal");
  Run r = run({"relabel", a, "1", "not_traversable", "--time", "90"});
  REQUIRE(r.code == 0);
  CHECK(r.out.find("record 1 (alpha 1): traversable -> not_traversable") != std::string::npos);
  r = run({"forget", a, "4", "--time", "91"});
  REQUIRE(r.code == 0);
  {
    auto pm = PM::open_read_only(a, settings("alpha"));
    CHECK(pm.size() == 4);
    CHECK(pm.memory().find(1)->label == Label::NotTraversable);
    CHECK(pm.memory().find(1)->provenance.relabels == 1);
    CHECK_FALSE(pm.memory().find(4).has_value());
  }
  CHECK(run({"relabel", a, "3", "traversable"}).code == memory_tool::kFailed);  // removed
  r = run({"forget", a, "77"});
  CHECK(r.code == memory_tool::kFailed);
  CHECK(r.err.find("no record with id 77") != std::string::npos);
  {
    auto pm = PM::open(a, settings("alpha"));  // a robot writes it: the tool refuses to
    r = run({"relabel", a, "1", "traversable"});
    CHECK(r.code == memory_tool::kFailed);
    CHECK(r.err.find("open for writing by another process") != std::string::npos);
    CHECK(run({"compact", a}).code == memory_tool::kFailed);
  }
  CHECK(run({"verify", a}).code == 0);

  const std::string before = canonical(a);
  const auto size_before = std::filesystem::file_size(a);
  r = run({"compact", a});
  REQUIRE(r.code == 0);
  CHECK(r.out.find("4 records kept, 2 removed dropped") != std::string::npos);
  CHECK(std::filesystem::file_size(a) < size_before);
  CHECK(test::temporaries_beside(a).empty());
  CHECK(run({"verify", a}).code == 0);
  // the live records keep their labels, clocks, relabel counts and ids; the removed ones are gone
  MemoryMerge kept;
  kept.add_journal(a);
  {
    MemoryMerge m;
    m.add_journal(a);
    CHECK(m.size() == 4);
  }
  std::size_t live_before = 0;
  std::istringstream in(before);
  for (std::string line; std::getline(in, line);)
    if (line.find(" live ") != std::string::npos) {
      ++live_before;
      CHECK(kept.canonical_dump().find(line) != std::string::npos);
    }
  CHECK(live_before == 4);
  auto pm = PM::open(a, settings("alpha"));  // the robot opens it and goes on with fresh ids
  CHECK(pm.size() == 4);
  CHECK(pm.add(test::descriptor_for(50, kDim), Label::Traversable, 100.0).id == 7);
}

TEST_CASE("memory tool: merge") {
  test::TempDir dir;
  make_journals(dir);
  const std::string a = dir.file("alpha.journal"), b = dir.file("beta.journal");
  const std::string ab = dir.file("ab.journal"), ba = dir.file("ba.journal");
  Run r = run({"merge", a, b, "-o", ab});
  REQUIRE(r.code == 0);
  CHECK(r.out.find("wrote " + ab + " for robot alpha: 8 live records, 1 removed") != std::string::npos);
  r = run({"merge", b, a, "-o", ba, "--origin", "alpha"});
  REQUIRE(r.code == 0);
  CHECK(test::read_bytes(ab) == test::read_bytes(ba));  // commutative, to the byte
  CHECK(run({"verify", ab}).code == 0);

  MemoryMerge direct;
  direct.add_journal(a);
  direct.add_journal(b);
  CHECK(canonical(ab) == direct.canonical_dump());
  {
    auto pm = PM::open_read_only(ab, settings("alpha"));  // alpha's robot opens the merge
    CHECK(pm.size() == 8);
    CHECK(pm.memory().find(2)->label == Label::Traversable);  // alpha's ids kept
    CHECK(pm.memory().find(2)->provenance.relabels == 1);
  }
  // idempotent: merging a part again changes nothing
  const std::string again = dir.file("again.journal");
  REQUIRE(run({"merge", ab, a, b, "-o", again}).code == 0);
  CHECK(canonical(again) == canonical(ab));

  // a later correction on beta's side wins over the merged copy
  REQUIRE(run({"relabel", b, "1", "traversable", "--time", "500"}).code == 0);
  const std::string next = dir.file("next.journal");
  REQUIRE(run({"merge", ab, b, "-o", next}).code == 0);
  {
    MemoryMerge m;
    m.add_journal(next);
    CHECK(m.records().at({"beta", 1}).label == Label::Traversable);
  }

  // refusals: an input as output, an existing output without --force, another layout
  r = run({"merge", a, ab, "-o", ab, "--force"});
  CHECK(r.code == memory_tool::kUsage);
  CHECK(r.err.find("is the input") != std::string::npos);
  r = run({"merge", a, b, "-o", dir.path + "/./ab.journal", "--force"});
  CHECK(r.code == 0);  // not an input: replaced
  const auto ab_bytes = test::read_bytes(ab);
  r = run({"merge", a, b, "-o", ab});
  CHECK(r.code == memory_tool::kUsage);
  CHECK(r.err.find("pass --force") != std::string::npos);
  CHECK(test::read_bytes(ab) == ab_bytes);
  { PM::open(dir.file("wide.journal"), settings("gamma", 12)); }
  r = run({"merge", a, dir.file("wide.journal"), "-o", dir.file("bad.journal")});
  CHECK(r.code == memory_tool::kFailed);
  CHECK(r.err.find("alpha.journal") != std::string::npos);
  CHECK(r.err.find("wide.journal") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("bad.journal")));
}

// Files may not grow past `bytes` while it lives (a write beyond fails with EFBIG instead of raising SIGXFSZ): a
// full disk that no name on it can dodge, for the whole test process.
struct FileSizeLimit {
  rlimit old{};
  void (*old_handler)(int) = nullptr;
  explicit FileSizeLimit(rlim_t bytes) {
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
    old_handler = std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{bytes, old.rlim_max};
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &lim) == 0);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, old_handler);
  }
};

TEST_CASE("memory tool: a compaction or merge that cannot finish leaves every file as it was") {
  test::TempDir dir;
  make_journals(dir);
  const std::string a = dir.file("alpha.journal"), b = dir.file("beta.journal");
  const auto a_bytes = test::read_bytes(a);
  // the temporary file cannot be written whole: nothing is renamed over the journal, the temporary is removed
  Run r;
  {
    FileSizeLimit full(100);
    r = run({"compact", a});
  }
  CHECK(r.code == memory_tool::kFailed);
  CHECK(r.err.find("cannot write") != std::string::npos);
  CHECK(test::read_bytes(a) == a_bytes);
  CHECK(test::temporaries_beside(a).empty());
  CHECK(run({"verify", a}).code == 0);

  const std::string out = dir.file("out.journal");
  {
    FileSizeLimit full(100);
    r = run({"merge", a, b, "-o", out});
  }
  CHECK(r.code == memory_tool::kFailed);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(test::temporaries_beside(out).empty());
  CHECK(test::read_bytes(a) == a_bytes);
  REQUIRE(run({"merge", a, b, "-o", out}).code == 0);
  const auto out_bytes = test::read_bytes(out);
  {
    FileSizeLimit full(100);
    CHECK(run({"merge", b, "-o", out, "--force"}).code == memory_tool::kFailed);
  }
  CHECK(test::read_bytes(out) == out_bytes);  // the old OUT survives
}
