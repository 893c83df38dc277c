// MemoryMerge (persistence/merge.hpp): its properties on seeded random histories against a brute-force oracle, and
// its journal round trip.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "persistence/journal_fixtures.hpp"

using namespace feeler;

namespace {

constexpr std::size_t kMergeDim = 3;

JournalFormat test_format(const std::string& origin) {
  return {kMergeDim, DescriptorLayout::plain(kMergeDim).id(), "ScaledL1", "", "exponential", "", origin};
}

// A universe of events over a few robots, and histories that each hold a random part of it.
struct Universe {
  std::vector<std::string> robots;
  std::vector<std::vector<float>> descriptors;  // stable storage for the Adds' views
  std::vector<JournalEvent> events;
};

struct History {
  JournalFormat format;
  std::vector<JournalEvent> events;
};

EventTime random_time(SplitMix64& g, const std::vector<std::string>& robots) {
  // few walls, few counters, few robots: equal walls and full clock ties are frequent
  return {static_cast<std::int64_t>(g.below(6)) * 1000, static_cast<std::uint32_t>(g.below(3)),
          robots[g.below(robots.size())]};
}

Universe make_universe(SplitMix64& g) {
  Universe u;
  const std::size_t n_robots = 2 + g.below(3);
  for (std::size_t i = 0; i < n_robots; ++i) u.robots.push_back("r" + std::to_string(i));
  std::size_t n_records = 0;
  std::vector<std::size_t> per(n_robots);
  for (auto& p : per) n_records += (p = 1 + g.below(5));
  u.descriptors.reserve(n_records);
  for (std::size_t r = 0; r < n_robots; ++r) {
    for (RecordId k = 1; k <= per[r]; ++k) {
      u.descriptors.push_back(test::random_descriptor(g, kMergeDim));
      const std::string& origin = u.robots[r];
      const Label first = g.below(2) ? Label::Traversable : Label::NotTraversable;
      JournalEvent add{.kind = JournalEvent::Kind::Add,
                       .id = k,
                       .label = first,
                       .source = static_cast<Source>(g.below(3)),
                       .timestamp_s = static_cast<double>(g.below(100)) * 0.5,
                       .origin = origin,
                       .origin_id = k,
                       .time = random_time(g, u.robots),
                       .descriptor = u.descriptors.back()};
      u.events.push_back(add);
      std::vector<JournalEvent> labels{add};
      for (std::size_t j = g.below(4); j-- > 0;) {
        JournalEvent e{.kind = JournalEvent::Kind::Relabel,
                       .id = k + g.below(3),  // local ids differ between files: not part of the merge
                       .label = g.below(2) ? Label::Traversable : Label::NotTraversable,
                       .source = Source::Stuck,
                       .timestamp_s = 1.0,
                       .origin = origin,
                       .origin_id = k,
                       .time = random_time(g, u.robots)};
        u.events.push_back(e);
        labels.push_back(e);
      }
      for (std::size_t j = g.below(3) == 0 ? 1 + g.below(2) : 0; j-- > 0;) {
        u.events.push_back(JournalEvent{.kind = JournalEvent::Kind::Remove,
                                        .id = k,
                                        .origin = origin,
                                        .origin_id = k,
                                        .time = random_time(g, u.robots)});
      }
      // a compacted copy: an Add carrying the label and clock of one of its label events and a relabel count
      if (g.below(3) == 0) {
        const JournalEvent& from = labels[g.below(labels.size())];
        JournalEvent copy = add;
        copy.id = 100 + k;
        copy.label = from.label;
        copy.time = from.time;
        copy.relabels = static_cast<std::uint32_t>(g.below(4));
        u.events.push_back(copy);
      }
    }
  }
  return u;
}

std::vector<History> make_histories(SplitMix64& g, const Universe& u) {
  const std::size_t n = 3 + g.below(4);
  std::vector<History> hs(n);
  for (auto& h : hs) h.format = test_format(u.robots[g.below(u.robots.size())]);
  for (const JournalEvent& e : u.events) {
    bool placed = false;
    for (auto& h : hs)
      if (g.below(2) == 0) h.events.push_back(e), placed = true;
    // every original Add reaches someone, so every record can be written
    if (!placed && e.kind == JournalEvent::Kind::Add && e.id == e.origin_id) hs[g.below(n)].events.push_back(e);
  }
  for (auto& h : hs) {
    // redeliveries: some events twice, and reserved ids
    for (std::size_t j = h.events.empty() ? 0 : g.below(4); j-- > 0;)
      h.events.push_back(h.events[g.below(h.events.size())]);
    if (g.below(2)) h.events.push_back(JournalEvent{.kind = JournalEvent::Kind::ReserveIds, .id = 1 + g.below(20)});
    for (std::size_t i = h.events.size(); i > 1; --i) std::swap(h.events[i - 1], h.events[g.below(i)]);
  }
  return hs;
}

MemoryMerge merged(const std::vector<const History*>& hs) {
  MemoryMerge m;
  for (const History* h : hs) m.add_history(h->format, h->events);
  return m;
}
std::vector<const History*> all_of(const std::vector<History>& hs) {
  std::vector<const History*> p;
  for (const auto& h : hs) p.push_back(&h);
  return p;
}

// The oracle: every event of every history, per identity, by brute force.
struct Expected {
  Label label;
  EventTime label_time;
  bool removed;
  std::uint32_t relabels;
  std::vector<float> descriptor;
  bool has_add;
};

bool later(const JournalEvent& a, const JournalEvent& b) {  // a's label beats b's
  return b.time < a.time || (a.time == b.time && a.label == Label::NotTraversable && b.label == Label::Traversable);
}

std::map<std::pair<std::string, RecordId>, Expected> oracle(const std::vector<History>& hs) {
  std::map<std::pair<std::string, RecordId>, std::vector<const JournalEvent*>> by;
  for (const auto& h : hs)
    for (const auto& e : h.events)
      if (e.kind != JournalEvent::Kind::ReserveIds) by[{e.origin, e.origin_id}].push_back(&e);
  std::map<std::pair<std::string, RecordId>, Expected> out;
  for (const auto& [key, es] : by) {
    const JournalEvent* best = nullptr;
    const JournalEvent* last_remove = nullptr;
    Expected x{};
    for (const JournalEvent* e : es) {
      if (e->kind == JournalEvent::Kind::Remove) {
        if (!last_remove || last_remove->time < e->time) last_remove = e;
        continue;
      }
      if (!best || later(*e, *best)) best = e;
      if (e->kind == JournalEvent::Kind::Add)
        x.has_add = true, x.descriptor.assign(e->descriptor.begin(), e->descriptor.end());
    }
    x.label = best ? best->label : Label::NotTraversable;
    x.label_time = best ? best->time : EventTime{std::numeric_limits<std::int64_t>::min(), 0, {}};
    x.removed = last_remove && x.label_time < last_remove->time;
    // relabels: per history, the most any of its Adds implies (carried + distinct later relabels), max over histories
    x.relabels = 0;
    for (const auto& h : hs) {
      std::set<EventTime> rel;
      std::vector<const JournalEvent*> adds;
      for (const auto& e : h.events) {
        if (e.kind == JournalEvent::Kind::ReserveIds || e.origin != key.first || e.origin_id != key.second) continue;
        if (e.kind == JournalEvent::Kind::Relabel) rel.insert(e.time);
        if (e.kind == JournalEvent::Kind::Add) adds.push_back(&e);
      }
      std::size_t n = adds.empty() ? rel.size() : 0;
      for (const JournalEvent* a : adds) {
        std::size_t later_ones = 0;
        for (const EventTime& t : rel) later_ones += a->time < t;
        n = std::max(n, a->relabels + later_ones);
      }
      x.relabels = std::max<std::uint32_t>(x.relabels, static_cast<std::uint32_t>(n));
    }
    out[key] = x;
  }
  return out;
}

}  // namespace

TEST_CASE("merge: idempotent, commutative, associative and as the oracle says on 1,200 seeded histories") {
  std::size_t records = 0, removed = 0, ties = 0;
  for (std::uint64_t seed = 1; seed <= 1200; ++seed) {
    CAPTURE(seed);
    SplitMix64 g(seed);
    const Universe u = make_universe(g);
    const std::vector<History> hs = make_histories(g, u);
    const std::string all = merged(all_of(hs)).canonical_dump();

    // the oracle
    const MemoryMerge m = merged(all_of(hs));
    const auto want = oracle(hs);
    REQUIRE(m.size() == want.size());
    for (const auto& [key, r] : m.records()) {
      const Expected& x = want.at(key);
      CHECK(r.label == x.label);
      CHECK(r.label_time == x.label_time);
      CHECK(r.removed() == x.removed);
      CHECK(r.relabels == x.relabels);
      CHECK(r.has_add == x.has_add);
      CHECK(r.descriptor == x.descriptor);
      ++records;
      removed += r.removed();
    }
    // clock ties exist in the inputs (two different events at one EventTime)
    for (std::size_t i = 0; i < u.events.size(); ++i)
      for (std::size_t j = i + 1; j < u.events.size(); ++j)
        ties += u.events[i].time == u.events[j].time && u.events[i].origin_id == u.events[j].origin_id &&
                u.events[i].origin == u.events[j].origin;

    // commutative: any order of the histories, and any order of the events inside them
    std::vector<const History*> order = all_of(hs);
    std::reverse(order.begin(), order.end());
    CHECK(merged(order).canonical_dump() == all);
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[g.below(i)]);
    CHECK(merged(order).canonical_dump() == all);
    std::vector<History> shuffled = hs;
    for (auto& h : shuffled)
      for (std::size_t i = h.events.size(); i > 1; --i) std::swap(h.events[i - 1], h.events[g.below(i)]);
    CHECK(merged(all_of(shuffled)).canonical_dump() == all);

    // a = hs[0], b = hs[1], c = the rest
    MemoryMerge a, b, c;
    a.add_history(hs[0].format, hs[0].events);
    b.add_history(hs[1].format, hs[1].events);
    for (std::size_t i = 2; i < hs.size(); ++i) c.add_history(hs[i].format, hs[i].events);
    MemoryMerge ab = a, ba = b, bc = b, a_bc = a;
    ab.join(b);
    ba.join(a);
    CHECK(ab.canonical_dump() == ba.canonical_dump());  // merge(a, b) == merge(b, a)
    MemoryMerge aa = a;
    aa.join(a);
    CHECK(aa.canonical_dump() == a.canonical_dump());  // merge(a, a) == a
    bc.join(c);
    a_bc.join(bc);
    MemoryMerge ab_c = ab;
    ab_c.join(c);
    CHECK(a_bc.canonical_dump() == all);  // merge(a, merge(b, c))
    CHECK(ab_c.canonical_dump() == all);  // merge(merge(a, b), c)

    // a random partition into groups, merged in a random tree
    std::vector<MemoryMerge> parts(1 + g.below(hs.size()));
    for (const auto& h : hs) parts[g.below(parts.size())].add_history(h.format, h.events);
    while (parts.size() > 1) {
      const std::size_t i = g.below(parts.size());
      MemoryMerge x = std::move(parts[i]);
      parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(i));
      parts[g.below(parts.size())].join(x);
    }
    CHECK(parts[0].canonical_dump() == all);

    // redelivery of a whole history
    MemoryMerge again = m;
    again.add_history(hs[0].format, hs[0].events);
    CHECK(again.canonical_dump() == all);
  }
  // the generator covers what the properties are about
  CHECK(records > 10000);
  CHECK(removed > 500);
  CHECK(ties > 100);
}

TEST_CASE("merge: the written journal reads back to the same state, merges on, and PersistentMemory opens it") {
  test::TempDir dir;
  // a real header, as PersistentMemory writes it for a plain layout
  PersistentMemory<>::Settings ps;
  ps.memory.layout = DescriptorLayout::plain(kMergeDim);
  ps.journal.fsync = FsyncPolicy::Never;
  ps.origin = "r0";
  { PersistentMemory<>::open(dir.file("seed.journal"), ps); }
  const JournalFormat real = read_journal_format(dir.file("seed.journal"));
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    CAPTURE(seed);
    SplitMix64 g(seed * 977);
    const Universe u = make_universe(g);
    std::vector<History> hs = make_histories(g, u);
    for (auto& h : hs) {
      const std::string origin = h.format.origin;
      h.format = real;
      h.format.origin = origin;
    }
    const MemoryMerge m = merged(all_of(hs));
    const std::string out = dir.file("out" + std::to_string(seed));
    const MemoryMerge::Written w = m.write_journal(out, "r0");
    CHECK(w.skipped == 0);
    CHECK(w.directory_error.empty());
    MemoryMerge back;
    back.add_journal(out);
    CHECK(back.canonical_dump() == m.canonical_dump());

    // merge(read(write(merge(a, b))), c) == merge(a, b, c) when merge(a, b) holds every Add it names
    MemoryMerge ab;
    ab.add_history(hs[0].format, hs[0].events);
    ab.add_history(hs[1].format, hs[1].events);
    bool complete = true;
    for (const auto& [k, r] : ab.records()) complete = complete && r.has_add;
    if (complete) {
      ab.write_journal(out + ".ab", "r1");
      MemoryMerge via;
      via.add_journal(out + ".ab");
      for (std::size_t i = 2; i < hs.size(); ++i) via.add_history(hs[i].format, hs[i].events);
      CHECK(via.canonical_dump() == m.canonical_dump());
    }

    // the robot opens it: the live records with their labels
    auto pm = PersistentMemory<>::open_read_only(out, ps);
    std::size_t live = 0;
    for (const auto& [k, r] : m.records()) {
      if (r.removed()) continue;
      ++live;
    }
    CHECK(pm.size() == live);
    const RecordStore& st = pm.memory().store();
    std::size_t seen = 0;
    for (std::size_t s = 0; s < st.slots(); ++s) {
      if (!st.alive(s)) continue;
      ++seen;
      // find it by descriptor (unique in the universe with overwhelming probability) and compare the label
      for (const auto& [k, r] : m.records())
        if (!r.removed() && std::memcmp(r.descriptor.data(), st.descriptor(s), kMergeDim * sizeof(float)) == 0)
          CHECK(st.label(s) == r.label);
    }
    CHECK(seen == live);
  }
}

TEST_CASE("merge: inputs of another layout, metric or similarity are refused naming both") {
  MemoryMerge m;
  m.add_history(test_format("a"), {}, "a.journal");
  JournalFormat other = test_format("b");
  other.layout = DescriptorLayout::plain(kMergeDim, "other").id();
  try {
    m.add_history(other, {}, "b.journal");
    FAIL("expected a refusal");
  } catch (const JournalError& e) {
    const std::string what = e.what();
    CHECK(what.find("a.journal") != std::string::npos);
    CHECK(what.find("b.journal") != std::string::npos);
    CHECK(what.find("other/v1") != std::string::npos);
  }
  other = test_format("b");
  other.metric = "L2";
  CHECK_THROWS_AS(m.add_history(other, {}, "b.journal"), JournalError);
  other = test_format("b");
  other.similarity = "one_minus_distance";
  CHECK_THROWS_AS(m.add_history(other, {}, "b.journal"), JournalError);
  // settings texts and origins may differ
  other = test_format("b");
  other.metric_settings = "floor=0.5";
  CHECK_NOTHROW(m.add_history(other, {}, "b.journal"));
}

TEST_CASE("merge: two different Adds of one record are refused, or resolved to the smaller one") {
  const std::vector<float> d1{0.1f, 0.2f, 0.3f}, d2{0.1f, 0.2f, 0.4f};
  const auto add = [](const std::vector<float>& d) {
    return JournalEvent{
        .kind = JournalEvent::Kind::Add, .id = 1, .origin = "a", .origin_id = 1, .time = {5, 0, "a"}, .descriptor = d};
  };
  const JournalEvent e1 = add(d1), e2 = add(d2);
  MemoryMerge refuse;
  refuse.add_history(test_format("a"), std::span(&e1, 1));
  const std::string before = refuse.canonical_dump();
  const JournalEvent other{
      .kind = JournalEvent::Kind::Add, .id = 2, .origin = "b", .origin_id = 7, .time = {6, 0, "b"}, .descriptor = d1};
  const JournalEvent both[] = {other, e2};
  CHECK_THROWS_WITH_AS(refuse.add_history(test_format("b"), both), doctest::Contains("record (a, 1)"), InvalidArgument);
  CHECK(refuse.canonical_dump() == before);  // refused before anything changed
  CHECK(refuse.size() == 1);

  MemoryMerge::Settings s;
  s.on_conflict = MemoryMerge::Settings::OnConflict::KeepSmallest;
  MemoryMerge x(s), y(s);
  x.add_history(test_format("a"), std::span(&e2, 1));
  x.add_history(test_format("b"), std::span(&e1, 1));
  y.add_history(test_format("b"), std::span(&e1, 1));
  y.add_history(test_format("a"), std::span(&e2, 1));
  CHECK(x.canonical_dump() == y.canonical_dump());
  CHECK(x.records().begin()->second.descriptor == d1);
  REQUIRE(x.conflicts().size() == 1);
  CHECK(x.conflicts()[0] == MemoryMerge::Identity{"a", 1});

  MemoryMerge::Settings bad;
  bad.on_conflict = static_cast<MemoryMerge::Settings::OnConflict>(7);
  CHECK_THROWS_AS(MemoryMerge{bad}, InvalidArgument);
}

TEST_CASE("merge: a removal wins only when it is later; a later relabel revives the record") {
  const std::vector<float> d{0.5f, 0.5f, 0.5f};
  const JournalFormat f = test_format("a");
  const JournalEvent add{.kind = JournalEvent::Kind::Add,
                         .id = 1,
                         .label = Label::Traversable,
                         .origin = "a",
                         .origin_id = 1,
                         .time = {10, 0, "a"},
                         .descriptor = d};
  const JournalEvent remove{
      .kind = JournalEvent::Kind::Remove, .id = 1, .origin = "a", .origin_id = 1, .time = {20, 0, "b"}};
  const JournalEvent relabel{.kind = JournalEvent::Kind::Relabel,
                             .id = 3,
                             .label = Label::NotTraversable,
                             .origin = "a",
                             .origin_id = 1,
                             .time = {20, 1, "a"}};
  MemoryMerge m;
  const JournalEvent h1[] = {add, remove};
  m.add_history(f, h1);
  CHECK(m.records().begin()->second.removed());
  const JournalEvent h2[] = {add, relabel};
  m.add_history(test_format("c"), h2);
  const MergedRecord& r = m.records().begin()->second;
  CHECK_FALSE(r.removed());
  CHECK(r.label == Label::NotTraversable);
  CHECK(r.relabels == 1);
  CHECK(r.latest() == EventTime{20, 1, "a"});
}
