#include <doctest/doctest.h>

#include <feeler/memory/detail/crc32.hpp>
#include <feeler/memory/persistent_memory.hpp>
#include <string>
#include <vector>

#include "memory/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kDim = 56;
constexpr std::size_t kHeader = 128;
constexpr std::size_t kAddFrame = 12 + 24 + 4 * kDim;  // frame overhead + fixed payload + floats

PM::Settings settings(std::size_t capacity = 0, FsyncPolicy fsync = FsyncPolicy::Never) {
  PM::Settings s;
  s.memory.capacity = capacity;
  s.journal.fsync = fsync;
  return s;
}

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
  CHECK(detail::crc32(reinterpret_cast<const unsigned char*>(s.data()), s.size()) == 0xCBF43926u);
}

TEST_CASE("journal round trip: adds, relabels, removes, provenance") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  {
    PM pm = PM::open(path, settings(0, FsyncPolicy::EveryRecord));
    CHECK(pm.size() == 0);
    CHECK_FALSE(pm.load_report().torn_tail);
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
  CHECK_FALSE(load.torn_tail);
  CHECK(pm.size() == 9);
  CHECK_FALSE(pm.memory().find(7));
  for (RecordId id : {1, 2, 3, 4, 5, 6, 8, 9, 10}) check_record(pm, id);
  CHECK(pm.memory().find(4)->label == Label::Traversable);
  CHECK(pm.memory().find(4)->provenance.relabels == 2);
  CHECK(pm.memory().find(5)->label == Label::NotTraversable);
  CHECK(pm.memory().find(6)->provenance.source == Source::External);
  CHECK(pm.memory().find(6)->provenance.timestamp_s == 9.0);
  CHECK(pm.add(test::descriptor_for(11, kDim), Label::Traversable, 0.0).id == 11);
  // The reloaded memory recalls like one built directly.
  Memory<> direct;
  for (RecordId id : {1, 2, 3, 4, 5, 6, 8, 9, 10, 11}) {
    const auto r = pm.memory().find(id);
    direct.restore(r->provenance, r->descriptor, r->label);
  }
  const auto q = test::descriptor_for(1000, kDim);
  CHECK(pm.recall(q).confidence == direct.recall(q).confidence);
  CHECK(pm.recall(q).label == direct.recall(q).label);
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

TEST_CASE("a torn final record is dropped, reported and cut off") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 6);
  auto bytes = test::read_bytes(path);
  REQUIRE(bytes.size() == kHeader + 6 * kAddFrame);
  const std::size_t last = kHeader + 5 * kAddFrame;

  SUBCASE("short write") {
    bytes.resize(bytes.size() - 7);
    test::write_bytes(path, bytes);
  }
  SUBCASE("only part of the length prefix") {
    bytes.resize(last + 3);
    test::write_bytes(path, bytes);
  }
  SUBCASE("complete length but the payload never reached the disk") {
    bytes[bytes.size() - 20] ^= 0x5A;
    test::write_bytes(path, bytes);
  }
  SUBCASE("zero-filled tail after a power cut") {
    bytes.resize(last);
    bytes.resize(last + 300, 0);
    test::write_bytes(path, bytes);
  }
  {
    PM pm = PM::open(path, settings());
    CHECK(pm.load_report().torn_tail);
    CHECK(pm.load_report().torn_offset == last);
    CHECK(pm.size() == 5);
    for (RecordId id = 1; id <= 5; ++id) check_record(pm, id);
    CHECK(test::read_bytes(path).size() == last);  // cut, so appends stay readable
    CHECK(pm.add(test::descriptor_for(6, kDim), label_for(6), 0.0).id == 6);
  }
  PM pm = PM::open(path, settings());
  CHECK_FALSE(pm.load_report().torn_tail);
  CHECK(pm.size() == 6);
  check_record(pm, 6);
}

TEST_CASE("damage before the end is an error naming the byte offset") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 6);
  const auto good = test::read_bytes(path);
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
  b[third + 8] = 9;  // the type byte (CRC recomputed below so only the semantics are wrong)
  {
    const std::uint32_t crc = detail::crc32(b.data() + third + 8, 24 + 4 * kDim);
    for (int i = 0; i < 4; ++i) b[third + 8 + 24 + 4 * kDim + i] = static_cast<unsigned char>(crc >> (8 * i));
  }
  expect_offset(b, third, "type");
  b = good;
  b[20] ^= 0x01;  // header
  expect_offset(b, 0, "header");
  // The file is left as it was: a damaged journal is never silently rewritten.
  CHECK(test::read_bytes(path) == b);
}

TEST_CASE("a journal for another layout or metric, or not a journal, is refused") {
  test::TempDir dir;
  const std::string path = make_journal(dir, 3);
  PM::Settings other = settings();
  other.memory.dim = 48;
  CHECK_THROWS_WITH_AS(PM::open(path, other), doctest::Contains("56-value descriptors"), JournalError);
  CHECK_THROWS_WITH_AS(PersistentMemory<L1>::open(path, {}), doctest::Contains("metric 'weighted_l1'"), JournalError);
  PM::Settings tagged = settings();
  tagged.layout_tag = "feeler.line-histogram.v1:metric-major:N,W,P,rho";
  CHECK_THROWS_WITH_AS(PM::open(path, tagged), doctest::Contains("tagged ''"), JournalError);
  {
    PM pm = PM::open(dir.file("tagged"), tagged);
    pm.add(test::descriptor_for(1, kDim), Label::Traversable, 0.0);
  }
  CHECK(PM::open(dir.file("tagged"), tagged).size() == 1);
  CHECK_THROWS_AS(PM::open(dir.file("tagged"), settings()), JournalError);
  test::write_bytes(dir.file("text"), std::vector<unsigned char>(200, 'x'));
  CHECK_THROWS_WITH_AS(PM::open(dir.file("text"), settings()), doctest::Contains("not a feeler memory journal"),
                       JournalError);
  test::write_bytes(dir.file("short"), std::vector<unsigned char>(10, 0));
  CHECK_THROWS_AS(PM::open(dir.file("short"), settings()), JournalError);
}

TEST_CASE("a record that cannot be applied is an error at its offset") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  const JournalFormat format{kDim, 1, "weighted_l1"};
  JournalWriter::create(path, format);
  {
    JournalWriter w(detail::File::open_existing(path), kDim, {});
    const auto d = test::descriptor_for(1, kDim);
    w.append(JournalEvent{.kind = JournalEvent::Kind::Add, .id = 1, .descriptor = d});
    w.append(JournalEvent{.kind = JournalEvent::Kind::Relabel, .id = 99, .label = Label::Traversable});
  }
  try {
    PM::open(path, settings());
    FAIL("replayed a relabel of a missing record");
  } catch (const JournalError& e) {
    CHECK(e.offset() == kHeader + kAddFrame);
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
    CHECK_FALSE(detail::file_exists(path + ".tmp"));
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
