#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <feeler/memory/kdtree_index.hpp>
#include <feeler/persistence/crc32.hpp>
#include <feeler/persistence/migration.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <string>
#include <vector>

#include "persistence/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kDim = 56;
// frame overhead + fixed payload + the two origins ("local", 1 + 5 bytes each) + floats
constexpr std::size_t kAddFrame = 12 + 44 + 2 * 6 + 4 * kDim;

DescriptorLayout layout_of(std::size_t dim) {
  DescriptorLayout l{"journal_test", "v1", dim, {}};
  for (std::size_t b = 0; b < 4; ++b)
    l.blocks.push_back({std::string(1, 'b').append(std::to_string(b)), b * dim / 4, dim / 4, 1.0f, 0.1f});
  return l;
}

PM::Settings settings(std::size_t capacity = 0, FsyncPolicy fsync = FsyncPolicy::Never) {
  PM::Settings s;
  s.memory.layout = layout_of(kDim);
  s.memory.capacity = capacity;
  s.journal.fsync = fsync;
  return s;
}

// The header's length, from its own field (bytes 12-15).
std::size_t header_bytes(const std::vector<unsigned char>& b) { return test::get_u32(b.data() + 12); }

Label label_for(std::uint64_t id) { return id % 3 == 0 ? Label::NotTraversable : Label::Traversable; }

// Writes n adds (ids 1..n) and returns the journal path.
std::string make_journal(const test::TempDir& dir, std::size_t n) {
  const std::string path = dir.file("memory.journal");
  PM pm = PM::open(path, settings());
  for (std::size_t i = 1; i <= n; ++i) pm.add(test::descriptor_for(i, kDim), label_for(i), 0.5 * i, Source::Probe);
  return path;
}

void check_record(const PM& pm, RecordId id) {
  const auto r = pm.memory().find(id);
  REQUIRE(r.has_value());
  CHECK(r->descriptor == test::descriptor_for(id, kDim));
  CHECK(r->provenance.id == id);
}
}  // namespace

TEST_CASE("crc32 check value") {
  const std::string s = "123456789";
  CHECK(crc32(reinterpret_cast<const unsigned char*>(s.data()), s.size()) == 0xCBF43926u);
}

TEST_CASE("crc32 equals the bit-at-a-time CRC at lengths 0-80 from every alignment, split anywhere") {
  // Eight bytes a step, then the rest one at a time: every length 0-80 from every offset 0-7 (any alignment),
  // and a sum continued at every split of the bytes equals the sum in one go.
  test::SplitMix rng{20261225};
  std::vector<unsigned char> bytes(96);
  for (auto& b : bytes) b = static_cast<unsigned char>(rng.below(256));
  for (std::size_t offset = 0; offset < 8; ++offset)
    for (std::size_t n = 0; offset + n <= 88 && n <= 80; ++n) {
      CAPTURE(offset);
      CAPTURE(n);
      const unsigned char* p = bytes.data() + offset;
      const std::uint32_t whole = crc32(p, n);
      REQUIRE(whole == test::crc32_of(p, n));
      for (std::size_t split = 0; split <= n; split += 3)
        REQUIRE(crc32(p + split, n - split, crc32(p, split)) == whole);
    }
  std::vector<unsigned char> ones(4096, 0xFF);
  CHECK(crc32(ones.data(), ones.size()) == test::crc32_of(ones.data(), ones.size()));
}

TEST_CASE("journal round trip: adds, relabels, removes, provenance") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  {
    PM pm = PM::open(path, settings(0, FsyncPolicy::EveryRecord));
    CHECK(pm.size() == 0);
    CHECK(pm.load_report().tail.kind == JournalTail::Kind::None);
    for (std::uint64_t i = 1; i <= 10; ++i)
      CHECK(pm.add(test::descriptor_for(i, kDim), label_for(i), 1.5 * i, i % 2 ? Source::Probe : Source::External).id ==
            i);
    pm.relabel(4, Label::NotTraversable, 100.0);
    pm.relabel(4, Label::Traversable, 101.0);
    pm.relabel(5, Label::NotTraversable, 102.0);
    pm.remove(7, 103.0);
    CHECK_THROWS_AS(pm.relabel(7, Label::Traversable, 104.0), InvalidArgument);  // gone: nothing journalled
  }
  PM pm = PM::open(path, settings());
  const JournalLoad& load = pm.load_report();
  CHECK(load.adds == 10);
  CHECK(load.relabels == 3);
  CHECK(load.removes == 1);
  CHECK(load.tail.kind == JournalTail::Kind::None);
  CHECK(pm.size() == 9);
  CHECK_FALSE(pm.memory().find(7));
  for (RecordId id : {1, 2, 3, 4, 5, 6, 8, 9, 10}) check_record(pm, id);
  CHECK(pm.memory().find(4)->label == Label::Traversable);
  CHECK(pm.memory().find(4)->provenance.relabels == 2);
  CHECK(pm.memory().find(5)->label == Label::NotTraversable);
  CHECK(pm.memory().find(6)->provenance.source == Source::External);
  CHECK(pm.memory().find(6)->provenance.timestamp_s == 9.0);
  CHECK(pm.add(test::descriptor_for(11, kDim), Label::Traversable, 0.0).id == 11);
  // The reloaded memory recalls like one built directly from the same records (scales and spread are
  // functions of the live records, so they come back with them).
  Memory<> direct(layout_of(kDim));
  for (RecordId id : {1, 2, 3, 4, 5, 6, 8, 9, 10, 11}) {
    const auto r = pm.memory().find(id);
    direct.add(r->descriptor, r->label, 0.0);
  }
  const auto q = test::descriptor_for(1000, kDim);
  CHECK(pm.memory().spread() == direct.spread());
  CHECK(pm.recall(q).confidence == direct.recall(q).confidence);
  CHECK(pm.recall(q).label == direct.recall(q).label);
  CHECK(pm.load_report().written.origin == "local");
  CHECK(pm.load_report().written.metric == "scaled_l1");
}

TEST_CASE("a 37-value descriptor with values in [-5, 200] survives write and reopen with identical recall") {
  test::TempDir dir;
  const std::string path = dir.file("wide");
  DescriptorLayout l{"wide", "v2", 37, {{"a", 0, 10, 1.0f, 3.0f}, {"b", 10, 27, 0.5f, 20.0f}}};
  using KdPM = PersistentMemory<ScaledL1, KdTreeIndex>;
  KdPM::Settings s;
  s.memory.layout = l;
  s.journal.fsync = FsyncPolicy::Never;
  test::SplitMix g{37};
  std::vector<std::vector<float>> queries;
  std::vector<Recall> before;
  auto wide = [&] {
    std::vector<float> d(37);
    for (float& v : d) v = -5.0f + 205.0f * g.uniformf();
    return d;
  };
  {
    KdPM pm = KdPM::open(path, s);
    for (int i = 0; i < 300; ++i) pm.add(wide(), i % 3 ? Label::Traversable : Label::NotTraversable, i);
    pm.remove(7, 400);
    pm.relabel(9, Label::NotTraversable, 401);
    for (int q = 0; q < 20; ++q) queries.push_back(wide()), before.push_back(pm.recall(queries.back()));
  }
  const KdPM pm = KdPM::open(path, s);
  CHECK(pm.size() == 299);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Recall after = pm.recall(queries[q]);
    CHECK(after.label == before[q].label);
    CHECK(after.confidence == before[q].confidence);
    CHECK(after.spread == before[q].spread);
    REQUIRE(after.neighbors.size() == before[q].neighbors.size());
    for (std::size_t j = 0; j < after.neighbors.size(); ++j) CHECK(after.neighbors[j].id == before[q].neighbors[j].id);
  }
  // Another layout (or a version bump of this one) is refused, naming both.
  DescriptorLayout other = l;
  other.version = "v3";
  KdPM::Settings s2 = s;
  s2.memory.layout = other;
  CHECK_THROWS_WITH_AS(KdPM::open_read_only(path, s2), doctest::Contains("wide/v2[37]"), JournalError);
  CHECK_THROWS_WITH_AS(KdPM::open_read_only(path, s2), doctest::Contains("wide/v3[37]"), JournalError);
}

TEST_CASE("a bounded persistent memory replays its evictions and trims when the capacity shrinks") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  std::vector<RecordId> live;
  {
    PM pm = PM::open(path, settings(5));
    for (std::uint64_t i = 1; i <= 12; ++i) pm.add(test::descriptor_for(i, kDim), label_for(i), 0.0);
    for (RecordId id = 1; id <= 12; ++id)
      if (pm.memory().find(id)) live.push_back(id);
    CHECK(live.size() == 5);
  }
  {
    PM pm = PM::open(path, settings(5));
    CHECK(pm.size() == 5);
    for (RecordId id : live) check_record(pm, id);
  }
  {
    PM pm = PM::open(path, settings(3));
    CHECK(pm.size() == 3);
    CHECK(pm.memory().count(Label::Traversable) >= 1);
    CHECK(pm.memory().count(Label::NotTraversable) >= 1);
  }
  PM pm = PM::open(path, settings(0));
  CHECK(pm.size() == 3);  // the trim was journalled
}

TEST_CASE("a torn or damaged final record is set aside, reported and cut off") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 6);
  auto bytes = test::read_bytes(path);
  const std::size_t kHeader = header_bytes(bytes);
  REQUIRE(bytes.size() == kHeader + 6 * kAddFrame);
  const std::size_t last = kHeader + 5 * kAddFrame;
  auto kind = JournalTail::Kind::Torn;
  bool evidence = true;

  SUBCASE("short write") { bytes.resize(bytes.size() - 7); }
  SUBCASE("only part of the length prefix") { bytes.resize(last + 3); }
  SUBCASE("a complete final frame failing its CRC is damage, not a tear") {
    bytes[bytes.size() - 20] ^= 0x5A;
    kind = JournalTail::Kind::Damaged;
  }
  SUBCASE("zero-filled tail after a power cut: nothing to keep") {
    bytes.resize(last);
    bytes.resize(last + 300, 0);
    evidence = false;
  }
  test::write_bytes(path, bytes);
  const std::vector<unsigned char> cut(bytes.begin() + static_cast<std::ptrdiff_t>(last), bytes.end());
  {
    PM pm = PM::open(path, settings());
    const JournalTail& t = pm.load_report().tail;
    CHECK(t.kind == kind);
    CHECK(t.offset == last);
    CHECK(t.bytes == cut.size());
    if (kind == JournalTail::Kind::Damaged) {  // its fields still decode: the report says what was lost
      CHECK(t.event == JournalEvent::Kind::Add);
      CHECK(t.id == RecordId{6});
    }
    CHECK(t.quarantine_error.empty());
    if (evidence) {
      CHECK(t.quarantine_path == path + ".quarantine-" + std::to_string(last));
      CHECK(test::read_bytes(t.quarantine_path) == cut);  // the evidence is kept, byte for byte
    } else {
      CHECK(t.quarantine_path.empty());
    }
    CHECK(pm.size() == 5);
    for (RecordId id = 1; id <= 5; ++id) check_record(pm, id);
    CHECK(test::read_bytes(path).size() == last);  // cut, so appends stay readable
    CHECK(pm.add(test::descriptor_for(6, kDim), label_for(6), 0.0).id == 6);
  }
  PM pm = PM::open(path, settings());
  CHECK(pm.load_report().tail.kind == JournalTail::Kind::None);
  CHECK(pm.size() == 6);
  check_record(pm, 6);
}

TEST_CASE("a flipped bit in a final Remove is reported as that removal, not silently dropped") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 4);
  { PM::open(path, settings()).remove(2, 9.0); }
  auto bytes = test::read_bytes(path);
  bytes[bytes.size() - 5] ^= 0x01;  // inside the Remove's payload
  test::write_bytes(path, bytes);
  const PM pm = PM::open(path, settings());
  const JournalTail& t = pm.load_report().tail;
  CHECK(t.kind == JournalTail::Kind::Damaged);
  CHECK(t.event == JournalEvent::Kind::Remove);
  CHECK(t.id == RecordId{2});
  // The removal is applied (the safe reading: the worst a wrong id does is make the robot probe again), reported,
  // and journalled anew behind the cut, so it lasts; the damaged bytes are kept aside.
  CHECK_FALSE(pm.memory().find(2).has_value());
  CHECK(t.salvaged);
  CHECK_FALSE(t.quarantine_path.empty());
  CHECK(pm.size() == 3);
  const PM again = PM::open_read_only(path, settings());
  CHECK(again.load_report().tail.kind == JournalTail::Kind::None);
  CHECK(again.load_report().removes == 1);
  CHECK_FALSE(again.memory().find(2).has_value());
}

TEST_CASE("damage before the end is an error naming the byte offset") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 6);
  const auto good = test::read_bytes(path);
  const std::size_t kHeader = header_bytes(good);
  const std::size_t third = kHeader + 2 * kAddFrame;
  auto expect_offset = [&](std::vector<unsigned char> bytes, std::uint64_t offset, const std::string& what) {
    test::write_bytes(path, bytes);
    try {
      PM::open(path, settings());
      FAIL("opened a damaged journal: " << what);
    } catch (const JournalError& e) {
      REQUIRE(e.offset().has_value());
      CHECK(*e.offset() == offset);
      CHECK(std::string(e.what()).find(std::to_string(offset)) != std::string::npos);
    }
  };
  auto b = good;
  b[third + 12 + 24 + 40] ^= 0x01;  // one bit of a descriptor value
  expect_offset(b, third, "payload bit");
  b = good;
  b[third + 1] ^= 0x80;  // the length prefix
  expect_offset(b, third, "length");
  b = good;
  const std::size_t payload = kAddFrame - 12;
  auto recrc = [&](std::vector<unsigned char>& v) {  // so only the semantics are wrong
    const std::uint32_t crc = crc32(v.data() + third + 8, payload);
    for (std::size_t i = 0; i < 4; ++i) v[third + 8 + payload + i] = static_cast<unsigned char>(crc >> (8 * i));
  };
  b[third + 8] = 9;  // the type byte
  recrc(b);
  expect_offset(b, third, "type");
  b = good;
  b[third + 9] = 7;  // the label byte: out of the enum
  recrc(b);
  expect_offset(b, third, "label");
  b = good;
  b[third + 10] = 3;  // the source byte
  recrc(b);
  expect_offset(b, third, "source");
  b = good;
  b[third + 8 + 44] = 200;  // the record origin's length runs past the payload
  recrc(b);
  expect_offset(b, third, "origin length");
  b = good;
  b[20] ^= 0x01;  // header
  expect_offset(b, 0, "header");
  // The file is left as it was: a damaged journal is never silently rewritten.
  CHECK(test::read_bytes(path) == b);
}

TEST_CASE("a journal for another layout, metric, similarity or robot, or not a journal, is refused") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 3);
  PM::Settings other = settings();
  other.memory.layout = layout_of(48);
  CHECK_THROWS_WITH_AS(PM::open(path, other), doctest::Contains("journal_test/v1[56]"), JournalError);
  PersistentMemory<L1>::Settings l1;
  l1.memory.layout = layout_of(kDim);
  CHECK_THROWS_WITH_AS(PersistentMemory<L1>::open(path, l1), doctest::Contains("metric 'scaled_l1'"), JournalError);
  PersistentMemory<ScaledL1, BruteForceIndex, OneMinusDistance>::Settings paper;
  paper.memory.layout = layout_of(kDim);
  CHECK_THROWS_WITH_AS((PersistentMemory<ScaledL1, BruteForceIndex, OneMinusDistance>::open(path, paper)),
                       doctest::Contains("similarity 'exponential'"), JournalError);
  PM::Settings robot = settings();
  robot.origin = "rover-2";
  CHECK_THROWS_WITH_AS(PM::open(path, robot), doctest::Contains("robot 'local'"), JournalError);
  // Settings texts differ but are only reported: the weights a memory is opened with apply.
  PM::Settings weights = settings();
  {
    ScaledL1 tuned(weights.memory.layout, {.weights = {1, 2, 3, 4}});
    const PM pm = PM::open(path, weights, tuned);
    CHECK(pm.size() == 3);
    CHECK(pm.load_report().written.metric_settings.find("weights=0.25,0.25,0.25,0.25") == 0);
  }
  test::write_bytes(dir.file("text"), std::vector<unsigned char>(200, 'x'));
  CHECK_THROWS_WITH_AS(PM::open(dir.file("text"), settings()), doctest::Contains("not a feeler memory journal"),
                       JournalError);
  test::write_bytes(dir.file("short"), std::vector<unsigned char>(10, 0));
  CHECK_THROWS_AS(PM::open(dir.file("short"), settings()), JournalError);
}

TEST_CASE("a record that cannot be applied is an error at its offset") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  { PM::open(path, settings()); }  // a header as PersistentMemory writes it
  {
    JournalWriter w = JournalWriter::open(path, test::read_bytes(path).size(), kDim);
    const auto d = test::descriptor_for(1, kDim);
    const EventTime t{0, 0, "local"};
    w.append(JournalEvent{.kind = JournalEvent::Kind::Add, .id = 1, .origin = "local", .time = t, .descriptor = d});
    w.append(JournalEvent{
        .kind = JournalEvent::Kind::Relabel, .id = 99, .label = Label::Traversable, .origin = "local", .time = t});
  }
  try {
    PM::open(path, settings());
    FAIL("replayed a relabel of a missing record");
  } catch (const JournalError& e) {
    CHECK(e.offset() == header_bytes(test::read_bytes(path)) + kAddFrame);
    CHECK(std::string(e.what()).find("no record with id 99") != std::string::npos);
  }
}

TEST_CASE("compaction rewrites live records only and keeps ids retired") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  {
    PM pm = PM::open(path, settings(0, FsyncPolicy::EveryN));
    for (std::uint64_t i = 1; i <= 30; ++i) pm.add(test::descriptor_for(i, kDim), label_for(i), 1.0 * i);
    for (RecordId id = 1; id <= 30; id += 3) pm.relabel(id, Label::NotTraversable, 50.0);
    for (RecordId id = 20; id <= 30; ++id) pm.remove(id, 60.0);
    const auto before = test::read_bytes(path).size();
    pm.compact();
    CHECK(test::read_bytes(path).size() < before);
    CHECK(test::temporaries_beside(path).empty());
    CHECK(pm.add(test::descriptor_for(31, kDim), Label::Traversable, 70.0).id == 31);
  }
  PM pm = PM::open(path, settings());
  CHECK(pm.load_report().relabels == 0);
  CHECK(pm.size() == 20);
  for (RecordId id = 1; id <= 19; ++id) {
    check_record(pm, id);
    CHECK(pm.memory().find(id)->provenance.relabels == ((id - 1) % 3 == 0 ? 1u : 0u));
    CHECK(pm.memory().find(id)->provenance.timestamp_s == 1.0 * id);
  }
  check_record(pm, 31);
  CHECK(pm.add(test::descriptor_for(32, kDim), Label::Traversable, 0.0).id == 32);  // 20..30 never reused
}

namespace {
// Format 1 as feeler 0.x wrote it (independent of the library's code): 128-byte header, then frames of
// u32 length, u32 crc(length), payload (u8 kind, u8 label, u8 source, u8 0, u32 relabels, u64 id, f64 time,
// dim floats for an add), u32 crc(payload).
struct V1Writer {
  std::vector<unsigned char> bytes;
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  explicit V1Writer(std::size_t dim) {
    for (char c : std::string("FEELERMJ")) bytes.push_back(static_cast<unsigned char>(c));
    u32(1), u32(static_cast<std::uint32_t>(dim)), u32(1), u32(0);
    const std::string metric = "scaled_l1";
    for (std::size_t i = 0; i < 96; ++i) bytes.push_back(i < metric.size() ? static_cast<unsigned char>(metric[i]) : 0);
    u32(crc32(bytes.data(), 120)), u32(0);
  }
  void frame(unsigned kind, RecordId id, Label l, double t, const std::vector<float>& d) {
    std::vector<unsigned char> p{static_cast<unsigned char>(kind), static_cast<unsigned char>(l), 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 8; ++i) p.push_back(static_cast<unsigned char>(id >> (8 * i)));
    std::uint64_t tb;
    std::memcpy(&tb, &t, 8);
    for (int i = 0; i < 8; ++i) p.push_back(static_cast<unsigned char>(tb >> (8 * i)));
    for (float v : d) {
      std::uint32_t x;
      std::memcpy(&x, &v, 4);
      for (int i = 0; i < 4; ++i) p.push_back(static_cast<unsigned char>(x >> (8 * i)));
    }
    const std::size_t at = bytes.size();
    u32(static_cast<std::uint32_t>(p.size()));
    u32(crc32(bytes.data() + at, 4));
    bytes.insert(bytes.end(), p.begin(), p.end());
    u32(crc32(p.data(), p.size()));
  }
};
}  // namespace

TEST_CASE("a format 1 journal is refused with a clear message and converted once on request") {
  test::TempDir dir;
  const std::string path = dir.file("old.journal");
  V1Writer v1(kDim);
  for (RecordId id = 1; id <= 4; ++id) v1.frame(1, id, label_for(id), 10.0 * id, test::descriptor_for(id, kDim));
  v1.frame(2, 2, Label::NotTraversable, 50.0, {});  // relabel
  v1.frame(3, 3, Label::NotTraversable, 60.0, {});  // remove
  test::write_bytes(path, v1.bytes);
  CHECK_THROWS_WITH_AS(PM::open(path, settings()), doctest::Contains("format 1"), JournalError);
  CHECK(test::read_bytes(path) == v1.bytes);  // refused, untouched

  const JournalFormat format{kDim, layout_of(kDim).id(), "scaled_l1", "", "exponential", "", "local"};
  const JournalMigration m = migrate_journal_v1(path, format);
  CHECK(m.events == 6);
  CHECK_FALSE(m.dropped_torn_tail);
  CHECK(test::read_bytes(m.original) == v1.bytes);  // the original is kept
  const PM pm = PM::open(path, settings());
  CHECK(pm.size() == 3);
  check_record(pm, 1);
  check_record(pm, 2);
  CHECK(pm.memory().find(2)->label == Label::NotTraversable);
  CHECK(pm.memory().find(2)->provenance.relabels == 1);
  CHECK(pm.memory().find(4)->provenance.timestamp_s == 40.0);
  CHECK_FALSE(pm.memory().find(3));
  CHECK_THROWS_AS(migrate_journal_v1(path, format), JournalError);  // format 2 now: not converted twice
  JournalFormat wrong = format;
  wrong.dimension = 8;
  CHECK_THROWS_AS(migrate_journal_v1(m.original, wrong), JournalError);
}

TEST_CASE("one writer per journal: a second is refused naming the holder; read-only openings go beside it") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 3);
  PM writer = PM::open(path, settings());
  // flock locks belong to an open file description, so a second open in this process conflicts as another
  // process's would.
  const std::string holder = "open for writing by another process (pid " + std::to_string(::getpid());
  CHECK_THROWS_WITH_AS(PM::open(path, settings()), doctest::Contains(holder.c_str()), JournalError);
  const std::size_t before = test::read_bytes(path).size();
  PM reader = PM::open_read_only(path, settings());
  CHECK(reader.size() == 3);
  CHECK_FALSE(reader.write_failure().empty());
  CHECK_THROWS_WITH_AS(reader.add(test::descriptor_for(9, kDim), Label::Traversable, 0.0),
                       doctest::Contains("read-only"), JournalError);
  CHECK_THROWS_AS(reader.compact(), JournalError);
  CHECK(writer.add(test::descriptor_for(4, kDim), label_for(4), 4.0).id == 4);
  writer.compact();  // the lock is on a side file, so it outlives the rename
  CHECK_THROWS_AS(PM::open(path, settings()), JournalError);
  CHECK(test::read_bytes(path).size() != before);
  { PM moved = std::move(writer); }  // closing releases the lock
  PM next = PM::open(path, settings());
  CHECK(next.size() == 4);
  CHECK_THROWS_WITH_AS(PM::open_read_only(dir.file("absent"), settings()), doctest::Contains("no memory journal"),
                       JournalError);
}

TEST_CASE("a read-only opening leaves a torn tail as it found it") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 3);
  auto bytes = test::read_bytes(path);
  bytes.resize(bytes.size() - 5);  // a writer in the middle of a frame
  test::write_bytes(path, bytes);
  const PM reader = PM::open_read_only(path, settings());
  CHECK(reader.size() == 2);
  CHECK(reader.load_report().tail.kind == JournalTail::Kind::Torn);
  CHECK(test::read_bytes(path) == bytes);
  CHECK_FALSE(std::filesystem::exists(path + ".quarantine-" + std::to_string(reader.load_report().tail.offset)));
}

TEST_CASE("bad input changes neither the memory nor the file") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 2);
  PM pm = PM::open(path, settings());
  const auto before = test::read_bytes(path);
  const auto d = test::descriptor_for(3, kDim);
  CHECK_THROWS_AS(pm.add(d, static_cast<Label>(7), 0.0), InvalidArgument);
  CHECK_THROWS_AS(pm.add(d, Label::Unknown, 0.0), InvalidArgument);
  CHECK_THROWS_AS(pm.add(d, Label::Traversable, 0.0, static_cast<Source>(9)), InvalidArgument);
  CHECK_THROWS_AS(pm.add(d, Label::Traversable, std::nan("")), InvalidArgument);
  CHECK_THROWS_AS(pm.relabel(1, static_cast<Label>(200), 0.0), InvalidArgument);
  CHECK_THROWS_AS(pm.relabel(1, Label::Traversable, 0.0, static_cast<Source>(9)), InvalidArgument);
  CHECK_THROWS_AS(pm.remove(1, std::nan("")), InvalidArgument);
  auto bad = d;
  bad[0] = std::numeric_limits<float>::infinity();
  CHECK_THROWS_AS(pm.add(bad, Label::Traversable, 0.0), InvalidArgument);
  CHECK_THROWS_AS(pm.add(std::vector<float>(kDim - 1, 0.0f), Label::Traversable, 0.0), InvalidArgument);
  CHECK(test::read_bytes(path) == before);
  CHECK(pm.size() == 2);
  CHECK(pm.add(d, Label::Traversable, 0.0).id == 3);
}

TEST_CASE("record ids never wrap: a stored id of 2^64-1 is refused, and an exhausted memory refuses adds") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  { PM::open(path, settings()); }
  const auto d = test::descriptor_for(1, kDim);
  const EventTime t{0, 0, "local"};
  SUBCASE("an Add with the last id") {
    {
      JournalWriter w = JournalWriter::open(path, test::read_bytes(path).size(), kDim);
      w.append(JournalEvent{
          .kind = JournalEvent::Kind::Add, .id = kLastRecordId, .origin = "local", .time = t, .descriptor = d});
    }
    CHECK_THROWS_WITH_AS(PM::open(path, settings()), doctest::Contains("leaves no id for the next"), JournalError);
  }
  SUBCASE("ids reserved up to the last") {
    {
      JournalWriter w = JournalWriter::open(path, test::read_bytes(path).size(), kDim);
      w.append(JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = kLastRecordId});
    }
    PM pm = PM::open(path, settings());
    const auto before = test::read_bytes(path);
    CHECK_THROWS_WITH_AS(pm.add(d, Label::Traversable, 0.0), doctest::Contains("exhausted"), InvalidArgument);
    CHECK(test::read_bytes(path) == before);
  }
}

TEST_CASE("journal settings are validated before a file is created: origin 1 to 255 bytes, fsync_every_n >= 1") {
  test::TempDir dir;
  const std::string path = dir.file("refused.journal");
  for (const std::string& origin : {std::string(), std::string(256, 'r')}) {
    CAPTURE(origin.size());
    PM::Settings s = settings();
    s.origin = origin;
    CHECK_THROWS_WITH_AS(PM::open(path, s), doctest::Contains("origin"), InvalidArgument);
  }
  PM::Settings every_zero = settings(0, FsyncPolicy::EveryN);
  every_zero.journal.fsync_every_n = 0;
  CHECK_THROWS_WITH_AS(PM::open(path, every_zero), doctest::Contains("fsync_every_n"), InvalidArgument);
  CHECK_FALSE(std::filesystem::exists(path));  // nothing was created, not even the lock
  CHECK_FALSE(std::filesystem::exists(path + ".lock"));
  PM::Settings longest = settings();
  longest.origin = std::string(255, 'r');
  CHECK(PM::open(path, longest).load_report().written.origin == longest.origin);
}
