// The fleet's message codec and the replica's merge, in process (no broker): seeded fleets whose messages
// arrive in random orders, twice or more, must end with the memory MemoryMerge gives for every event made.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <feeler/core/random.hpp>
#include <feeler/memory/merge.hpp>
#include <feeler/memory/persistent_memory.hpp>

#include "fleet_message.hpp"
#include "replica.hpp"

namespace fs = std::filesystem;
using namespace feeler;
using namespace feeler::fleet;

namespace {

const DescriptorLayout kLayout = DescriptorLayout::plain(4, "fleet_test");

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("feeler_fleet_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

FleetEvent add_event(const std::string& origin, RecordId id, std::int64_t wall, Label label = Label::Traversable) {
  return {JournalEvent::Kind::Add, label, Source::Probe, 0, 1.5, origin, id, {wall, 0, origin}, {0.5f, -1, 2, 3}};
}
FleetEvent relabel_event(const std::string& origin, RecordId id, const EventTime& t, Label label) {
  return {JournalEvent::Kind::Relabel, label, Source::Stuck, 0, 2.5, origin, id, t, {}};
}

JournalFormat format_of(const std::string& origin) {
  return {4, kLayout.id(), "scaled_l1", "", "exponential", "", origin};
}

double uniform(SplitMix64& r) { return double(r.next() >> 11) * 0x1.0p-53; }

}  // namespace

TEST_CASE("a message round-trips every field of its events") {
  const std::uint32_t fp = format_fingerprint(format_of("a"));
  const std::vector<FleetEvent> events = {add_event("a", 7, 100, Label::NotTraversable),
                                          relabel_event("a", 7, {200, 3, "b"}, Label::Traversable)};
  const auto bytes = encode_message(fp, events);
  const DecodedMessage d = decode_message(bytes, fp, 4);
  REQUIRE(d.error.empty());
  REQUIRE(d.events.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(d.events[i].kind == events[i].kind);
    CHECK(d.events[i].label == events[i].label);
    CHECK(d.events[i].source == events[i].source);
    CHECK(d.events[i].timestamp_s == events[i].timestamp_s);
    CHECK(d.events[i].origin == events[i].origin);
    CHECK(d.events[i].origin_id == events[i].origin_id);
    CHECK(d.events[i].time == events[i].time);
    CHECK(d.events[i].descriptor == events[i].descriptor);
  }
  // Header 8 bytes; a frame is 12 + 44 + two origins (1 + 1 bytes each here) + 4 per value.
  CHECK(bytes.size() == 8 + (12 + 44 + 4 + 16) + (12 + 44 + 4));
}

TEST_CASE("a damaged, truncated or foreign message is refused whole") {
  const JournalFormat f = format_of("a");
  const std::uint32_t fp = format_fingerprint(f);
  const std::vector<FleetEvent> events = {add_event("a", 1, 100)};
  const auto good = encode_message(fp, events);
  for (std::size_t i = 0; i < good.size(); ++i) {
    auto bad = good;
    bad[i] ^= 0x5a;
    const DecodedMessage d = decode_message(bad, fp, 4);
    CHECK_MESSAGE(!d.error.empty(), "byte " << i);
    CHECK(d.events.empty());
  }
  for (std::size_t n = 0; n < good.size(); ++n)
    CHECK_MESSAGE(!decode_message(std::span(good.data(), n), fp, 4).error.empty(), "length " << n);
  CHECK(decode_message(good, fp, 5).error.find("dimension") != std::string::npos);
  JournalFormat other = f;
  other.layout = "another";
  CHECK(decode_message(good, format_fingerprint(other), 4).error.find("another descriptor") != std::string::npos);

  FleetEvent nan = add_event("a", 1, 100);
  nan.descriptor[2] = std::numeric_limits<float>::quiet_NaN();
  CHECK(decode_message(encode_message(fp, std::vector{nan}), fp, 4).error.find("finite") != std::string::npos);
  FleetEvent remove = relabel_event("a", 1, {5, 0, "a"}, Label::Traversable);
  remove.kind = JournalEvent::Kind::Remove;
  CHECK(decode_message(encode_message(fp, std::vector{remove}), fp, 4).error.find("kind 3") != std::string::npos);
  CHECK(!decode_message(encode_message(fp, std::vector<FleetEvent>{}), fp, 4).error.empty());
}

TEST_CASE("a relabel that arrives before its record waits for it, and duplicates change nothing") {
  TempDir dir("pending");
  Replica r(dir.file("c.journal"), "c", kLayout);
  const FleetEvent add = add_event("a", 1, 100);
  const FleetEvent fix = relabel_event("a", 1, {300, 0, "b"}, Label::NotTraversable);
  CHECK(r.merge(fix).what == Replica::Merged::Pending);
  CHECK(r.merge(fix).what == Replica::Merged::Duplicate);
  CHECK(r.memory().size() == 0);
  CHECK(r.merge(add).what == Replica::Merged::Applied);
  CHECK(r.merge(add).what == Replica::Merged::Duplicate);
  CHECK(r.merge(fix).what == Replica::Merged::Duplicate);
  REQUIRE(r.memory().size() == 1);
  CHECK(r.memory().find(1)->label == Label::NotTraversable);
  CHECK(r.pending() == 0);
  // An older relabel arriving last: the file's last label event is still the winner (PersistentMemory agrees).
  CHECK(r.merge(relabel_event("a", 1, {200, 0, "a"}, Label::Traversable)).what == Replica::Merged::Applied);
  CHECK(r.memory().find(1)->label == Label::NotTraversable);
  const auto pm = PersistentMemory<>::open_read_only(r.path(), {.memory = {.layout = kLayout}, .origin = "c"});
  CHECK(pm.memory().find(1)->label == Label::NotTraversable);

  CHECK(r.merge(add_event("c", 5, 100)).what == Replica::Merged::Refused);  // its own name from outside
  FleetEvent other = add;
  other.descriptor[0] = 9;
  CHECK(r.merge(other).why.find("another Add") != std::string::npos);
}

TEST_CASE("seeded fleets converge to MemoryMerge's state whatever the order and redeliveries") {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    CAPTURE(seed);
    TempDir dir("fleet" + std::to_string(seed));
    const std::vector<std::string> names = {"r0", "r1", "r2"};
    std::vector<std::unique_ptr<Replica>> robots;
    for (const auto& n : names) robots.push_back(std::make_unique<Replica>(dir.file(n + ".journal"), n, kLayout));
    const std::uint32_t fp = robots[0]->fingerprint();
    SplitMix64 rng(seed);
    std::vector<std::vector<std::vector<unsigned char>>> inbox(names.size());
    std::vector<std::vector<unsigned char>> sent;
    std::vector<FleetEvent> made;  // every event of the fleet: the oracle's input
    const auto deliver_one = [&](std::size_t to) {
      auto& box = inbox[to];
      const std::size_t k = rng.next() % box.size();
      const DecodedMessage d = decode_message(box[k], fp, 4);
      REQUIRE(d.error.empty());
      for (const FleetEvent& e : d.events) REQUIRE(robots[to]->merge(e).what != Replica::Merged::Refused);
      box.erase(box.begin() + static_cast<std::ptrdiff_t>(k));
    };
    double clock_s = 1000;
    for (int step = 0; step < 40; ++step) {
      const std::size_t x = rng.next() % names.size();
      Replica& r = *robots[x];
      clock_s += uniform(rng) < 0.3 ? 0.0 : 0.01;  // equal times too: the counter orders them
      FleetEvent e;
      if (r.memory().size() == 0 || uniform(rng) < 0.6) {
        const std::vector<float> d = {float(uniform(rng)), float(uniform(rng)), float(step), float(x)};
        e = r.learn(d, uniform(rng) < 0.5 ? Label::Traversable : Label::NotTraversable, clock_s);
      } else {
        const RecordId local = 1 + rng.next() % (r.memory().next_id() - 1);
        e = r.correct(local, uniform(rng) < 0.5 ? Label::Traversable : Label::NotTraversable, clock_s);
      }
      made.push_back(e);
      const auto msg = encode_message(fp, r.authored().at({e.origin, e.origin_id}));
      sent.push_back(msg);
      for (std::size_t to = 0; to < names.size(); ++to)
        if (to != x)
          for (int copies = 1 + (uniform(rng) < 0.3); copies > 0; --copies) inbox[to].push_back(msg);
      for (std::size_t to = 0; to < names.size(); ++to)
        if (!inbox[to].empty() && uniform(rng) < 0.5) deliver_one(to);
    }
    for (std::size_t to = 0; to < names.size(); ++to)
      while (!inbox[to].empty()) deliver_one(to);

    MemoryMerge oracle;
    std::vector<JournalEvent> history;
    for (const FleetEvent& e : made) history.push_back(e.journal_event(e.origin_id));
    oracle.add_history(format_of("oracle"), history);
    const std::string expected = oracle.canonical_dump();
    REQUIRE(!expected.empty());
    for (std::size_t i = 0; i < names.size(); ++i) {
      CAPTURE(names[i]);
      CHECK(robots[i]->pending() == 0);
      CHECK(Replica::canonical_dump(robots[i]->path()) == expected);
      // The file's own order gives PersistentMemory the same labels.
      const auto pm =
          PersistentMemory<>::open_read_only(robots[i]->path(), {.memory = {.layout = kLayout}, .origin = names[i]});
      CHECK(pm.size() == oracle.size());
      for (RecordId local = 1; local < robots[i]->memory().next_id(); ++local) {
        const auto id = robots[i]->identity_of(local);
        REQUIRE(id.has_value());
        CHECK(pm.memory().find(local)->label == oracle.records().at(*id).label);
        CHECK(robots[i]->memory().find(local)->label == oracle.records().at(*id).label);
      }
    }
    // Reopened, each robot has the same state, and every message once more is a duplicate.
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string path = robots[i]->path();
      robots[i].reset();
      robots[i] = std::make_unique<Replica>(path, names[i], kLayout);
      const auto size = fs::file_size(path);
      for (const auto& msg : sent)
        for (const FleetEvent& e : decode_message(msg, fp, 4).events)
          if (e.time.origin != names[i]) CHECK(robots[i]->merge(e).what == Replica::Merged::Duplicate);
      CHECK(fs::file_size(path) == size);
      CHECK(Replica::canonical_dump(path) == expected);
    }
  }
}

TEST_CASE("a record forgotten in one journal stays forgotten there; its later events are ignored") {
  TempDir dir("forget");
  const std::string path = dir.file("c.journal");
  const FleetEvent add = add_event("a", 1, 100);
  {
    Replica r(path, "c", kLayout);
    REQUIRE(r.merge(add).what == Replica::Merged::Applied);
    r.learn(std::vector<float>{1, 2, 3, 4}, Label::Traversable, 5.0);
  }
  {
    auto pm = PersistentMemory<>::open(path, {.memory = {.layout = kLayout}, .origin = "c"});
    pm.remove(1, 6.0);  // what feeler_memory forget journals
  }
  Replica r(path, "c", kLayout);
  CHECK(r.memory().size() == 1);
  CHECK(!r.memory().find(1).has_value());
  CHECK(!r.identity_of(1).has_value());
  CHECK(r.merge(relabel_event("a", 1, {900, 0, "b"}, Label::NotTraversable)).what == Replica::Merged::Forgotten);
  CHECK(r.merge(add).what == Replica::Merged::Duplicate);
  CHECK_THROWS_AS(r.correct(1, Label::NotTraversable, 7.0), InvalidArgument);
  const auto pm = PersistentMemory<>::open_read_only(path, {.memory = {.layout = kLayout}, .origin = "c"});
  CHECK(pm.size() == 1);
}

TEST_CASE("merge refuses an event the journal could not hold, before writing anything") {
  TempDir dir("invalid");
  Replica r(dir.file("c.journal"), "c", kLayout);
  const auto size = fs::file_size(r.path());
  FleetEvent short_add = add_event("a", 1, 100);
  short_add.descriptor.pop_back();
  CHECK(r.merge(short_add).what == Replica::Merged::Refused);
  FleetEvent nan_add = add_event("a", 2, 100);
  nan_add.descriptor[0] = std::numeric_limits<float>::infinity();
  CHECK(r.merge(nan_add).what == Replica::Merged::Refused);
  FleetEvent unknown = relabel_event("a", 3, {5, 0, "a"}, Label::Unknown);
  CHECK(r.merge(unknown).why == "an invalid relabel");
  FleetEvent nameless = add_event("", 4, 100);
  CHECK(r.merge(nameless).why.find("origin") != std::string::npos);
  CHECK(fs::file_size(r.path()) == size);
  CHECK(r.memory().size() == 0);
}

TEST_CASE("a peer with a 255-byte name is merged and the journal reopens; an event at the clock's limit is refused") {
  TempDir dir("long_name");
  const std::string path = dir.file("c.journal");
  const std::string peer(255, 'p');
  const FleetEvent add = add_event(peer, 1, 100);
  {
    Replica r(path, "c", kLayout);
    const auto bytes = encode_message(r.fingerprint(), std::vector{add});
    const DecodedMessage d = decode_message(bytes, r.fingerprint(), 4);
    REQUIRE(d.error.empty());
    REQUIRE(r.merge(d.events[0]).what == Replica::Merged::Applied);
    CHECK(r.merge(relabel_event(peer, 1, {200, 0, peer}, Label::NotTraversable)).what == Replica::Merged::Applied);
  }
  Replica r(path, "c", kLayout);  // the restart that failed: "impossible length"
  REQUIRE(r.memory().size() == 1);
  CHECK(r.memory().find(1)->label == Label::NotTraversable);

  // {INT64_MAX, UINT32_MAX} would make the next tick overflow: the message is refused, the clock untouched.
  FleetEvent late =
      relabel_event(peer, 1, {std::numeric_limits<std::int64_t>::max(), 0xFFFFFFFFu, "d"}, Label::Traversable);
  CHECK(decode_message(encode_message(r.fingerprint(), std::vector{late}), r.fingerprint(), 4).error.find("range") !=
        std::string::npos);
  CHECK(r.merge(late).what == Replica::Merged::Refused);
  const FleetEvent mine = r.correct(1, Label::Traversable, 300.0);
  CHECK(EventTime{200, 0, peer} < mine.time);  // a correction made after the peer's label is later than it
  CHECK(r.memory().find(1)->label == Label::Traversable);
}
