// Format 3's Evidence events and the public replay and append API: journalled, read back after a restart, kept by
// compaction and by a merge (once per clock reading), absent from converted format 2 journals; events made
// elsewhere appended and checked as the reader checks them; a journal replayed into a plain Memory.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <feeler/persistence/replay.hpp>

#include "persistence/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kEvidenceDim = 6;

PM::Settings evidence_settings(const std::string& origin = "rover") {
  PM::Settings s;
  s.memory.layout = DescriptorLayout::plain(kEvidenceDim);
  s.journal.fsync = FsyncPolicy::Never;
  s.origin = origin;
  return s;
}

std::vector<Evidence> read_back(const PM& pm) {
  std::vector<Evidence> out;
  pm.replay_evidence([&](const Evidence& e) { out.push_back(e); });
  return out;
}

// A robot's journal: four records, a correction, a removal, and the evidence of three probes.
std::vector<Evidence> fill(PM& pm) {
  std::vector<Evidence> made;
  for (RecordId id = 1; id <= 4; ++id) {
    pm.add(test::descriptor_for(id, kEvidenceDim), id % 2 ? Label::Traversable : Label::NotTraversable, 1.0 * id);
    if (id % 2)
      made.push_back(pm.add_evidence({.record = id,
                                      .context = {"", "yard"},
                                      .predicted = Label::NotTraversable,
                                      .confidence = 0.25f * static_cast<float>(id),
                                      .novelty = 1.5f,
                                      .would_act_from_memory = id == 3,
                                      .outcome = Label::Traversable,
                                      .source = id == 3 ? EvidenceSource::Exploration : EvidenceSource::Probe},
                                     1.0 * id));
  }
  pm.relabel(2, Label::Traversable, 10.0);
  pm.remove(4, 11.0);
  made.push_back(pm.add_evidence(
      {.context = {"", "field"}, .outcome = Label::NotTraversable, .source = EvidenceSource::Stuck}, 12.0));
  return made;
}
}  // namespace

TEST_CASE("evidence is journalled, read back after a restart, kept by compaction, and refused when malformed") {
  test::TempDir dir;
  const std::string path = dir.file("e.journal");
  std::vector<Evidence> made;
  {
    PM pm = PM::open(path, evidence_settings());
    made = fill(pm);
    CHECK(made[0].context == ContextKey{"rover", "yard"});  // the journal's origin fills an empty one
    CHECK(made[0].time.origin == "rover");
    CHECK(made[0].time < made[1].time);
    CHECK(read_back(pm) == made);
    const auto before = test::read_bytes(path);
    CHECK_THROWS_AS(pm.add_evidence({.record = 4, .outcome = Label::Traversable}, 1.0), InvalidArgument);  // removed
    CHECK_THROWS_AS(pm.add_evidence({.context = {"other", ""}, .outcome = Label::Traversable}, 1.0), InvalidArgument);
    CHECK_THROWS_AS(pm.add_evidence({.confidence = 2.0f, .outcome = Label::Traversable}, 1.0), InvalidArgument);
    CHECK_THROWS_AS(pm.add_evidence({.novelty = -1.0f, .outcome = Label::Traversable}, 1.0), InvalidArgument);
    CHECK_THROWS_AS(pm.add_evidence({.outcome = Label::Unknown}, 1.0), InvalidArgument);
    CHECK_THROWS_AS(pm.add_evidence({.context = {"", std::string(256, 'p')}, .outcome = Label::Traversable}, 1.0),
                    InvalidArgument);
    CHECK(test::read_bytes(path) == before);  // refused before anything was written
  }
  {
    PM pm = PM::open(path, evidence_settings());
    CHECK(pm.load_report().evidence == 3);
    CHECK(read_back(pm) == made);
    pm.compact();
    CHECK(read_back(pm) == made);
  }
  const PM pm = PM::open_read_only(path, evidence_settings());
  CHECK(pm.load_report().relabels == 0);  // history dropped, evidence kept
  CHECK(pm.load_report().evidence == 3);
  CHECK(read_back(pm) == made);
  // A reliability model rebuilt without a PersistentMemory: the replay into any memory hands the evidence over.
  Memory<> plain(DescriptorLayout::plain(kEvidenceDim));
  std::vector<Evidence> seen;
  const JournalLoad l = replay_journal(path, plain, pm.format(), [&](const Evidence& e) { seen.push_back(e); });
  CHECK(seen == made);
  CHECK(l.verdict.ok());
  CHECK(plain.size() == 3);
  CHECK(plain.find(2)->label == Label::Traversable);
  CHECK(plain.next_id() == 5);  // the removed record's id stays retired
}

TEST_CASE("a merge keeps evidence once per (origin, clock), idempotently, and writes it under the output's ids") {
  test::TempDir dir;
  std::vector<Evidence> a_made, b_made;
  {
    PM a = PM::open(dir.file("a.journal"), evidence_settings("a"));
    a_made = fill(a);
    PM b = PM::open(dir.file("b.journal"), evidence_settings("b"));
    b_made = fill(b);
  }
  MemoryMerge m;
  m.add_journal(dir.file("a.journal"));
  m.add_journal(dir.file("b.journal"));
  CHECK(m.evidence().size() == 6);
  const std::string dump = m.canonical_dump();
  MemoryMerge again = m;
  again.add_journal(dir.file("a.journal"));  // a redelivery changes nothing
  CHECK(again.canonical_dump() == dump);
  MemoryMerge other;  // nor does the order
  other.add_journal(dir.file("b.journal"));
  other.add_journal(dir.file("a.journal"));
  other.add_journal(dir.file("b.journal"));
  CHECK(other.canonical_dump() == dump);

  const MemoryMerge::Written w = m.write_journal(dir.file("ab.journal"), "a");
  CHECK(w.evidence == 6);
  MemoryMerge back;
  back.add_journal(dir.file("ab.journal"));
  CHECK(back.canonical_dump() == dump);  // merged files merge on
  const PM ab = PM::open_read_only(dir.file("ab.journal"), evidence_settings("a"));
  const std::vector<Evidence> all = read_back(ab);
  REQUIRE(all.size() == 6);
  for (const Evidence& e : all) {
    if (!e.record) continue;
    // The record each names is the output's copy of the one the probe added: the same descriptor.
    const bool from_b = e.context.origin == "b";
    const std::vector<Evidence>& made = from_b ? b_made : a_made;
    const auto it = std::find_if(made.begin(), made.end(), [&](const Evidence& x) { return x.time == e.time; });
    REQUIRE(it != made.end());
    CHECK(ab.memory().find(*e.record)->descriptor == test::descriptor_for(*it->record, kEvidenceDim));
  }
  // Two different events under one clock reading: refused, or the smaller kept when asked.
  const std::vector<float> d = test::descriptor_for(1, kEvidenceDim);
  Evidence x{.context = {"c", ""}, .outcome = Label::Traversable, .time = {5, 0, "c"}};
  Evidence y = x;
  y.outcome = Label::NotTraversable;
  const JournalEvent ex = evidence_event(x), ey = evidence_event(y);
  const JournalFormat f = read_journal_format(dir.file("a.journal"));
  MemoryMerge refuse;
  refuse.add_history(f, {&ex, 1});
  CHECK_THROWS_WITH_AS(refuse.add_history(f, {&ey, 1}), doctest::Contains("two different Evidence"), InvalidArgument);
  MemoryMerge::Settings keep;
  keep.on_conflict = MemoryMerge::Settings::OnConflict::KeepSmallest;
  MemoryMerge k1(keep), k2(keep);
  k1.add_history(f, {&ex, 1}), k1.add_history(f, {&ey, 1});
  k2.add_history(f, {&ey, 1}), k2.add_history(f, {&ex, 1});
  CHECK(k1.canonical_dump() == k2.canonical_dump());
  CHECK(k1.evidence_conflicts().size() == 1);
}

TEST_CASE("a format 2 journal is read as it is, and converted to format 3 when opened for writing, the original kept") {
  test::TempDir dir;
  const std::string path = dir.file("old.journal");
  {
    PM pm = PM::open(path, evidence_settings());
    for (RecordId id = 1; id <= 3; ++id) pm.add(test::descriptor_for(id, kEvidenceDim), Label::Traversable, 1.0 * id);
    pm.relabel(1, Label::NotTraversable, 5.0);
  }
  // The same bytes behind a version 2 header: format 2's frames are format 3's record events.
  auto bytes = test::read_bytes(path);
  const std::size_t header = test::get_u32(bytes.data() + 12);
  bytes[8] = 2;
  const std::uint32_t crc = test::crc32_of(bytes.data(), header - 4);
  for (int i = 0; i < 4; ++i)
    bytes[header - 4 + static_cast<std::size_t>(i)] = static_cast<unsigned char>(crc >> (8 * i));
  test::write_bytes(path, bytes);
  {
    const PM reader = PM::open_read_only(path, evidence_settings());
    CHECK(reader.load_report().version == 2);
    CHECK(reader.size() == 3);
    CHECK(test::read_bytes(path) == bytes);  // a reader changes nothing
  }
  {
    PM pm = PM::open(path, evidence_settings());
    CHECK(pm.load_report().version == 2);
    CHECK(pm.load_report().original == path + ".v2");
    CHECK(pm.evidence_count() == 0);  // formats 1 and 2 hold no evidence
    CHECK(pm.memory().find(1)->label == Label::NotTraversable);
    pm.add_evidence({.record = 2, .outcome = Label::Traversable}, 6.0);
  }
  CHECK(test::read_bytes(path + ".v2") == bytes);
  const PM pm = PM::open_read_only(path, evidence_settings());
  CHECK(pm.load_report().version == 3);
  CHECK(pm.size() == 3);
  CHECK(pm.evidence_count() == 1);
  CHECK(pm.memory().find(1)->provenance.relabels == 1);
}

TEST_CASE("append journals events made elsewhere, checked as the reader checks them before anything is written") {
  test::TempDir dir;
  const std::string path = dir.file("r.journal");
  PM pm = PM::open(path, evidence_settings("r"));
  pm.add(test::descriptor_for(1, kEvidenceDim), Label::Traversable, 1.0);
  const std::vector<float> d = test::descriptor_for(2, kEvidenceDim);
  const JournalEvent peer_add{.kind = JournalEvent::Kind::Add,
                              .id = 2,
                              .label = Label::Traversable,
                              .origin = "peer",
                              .origin_id = 7,
                              .time = {1'000'000'000'000, 0, "peer"},
                              .descriptor = d};
  const JournalEvent peer_fix{.kind = JournalEvent::Kind::Relabel,
                              .id = 2,
                              .label = Label::NotTraversable,
                              .source = Source::Stuck,
                              .origin = "peer",
                              .origin_id = 7,
                              .time = {1'000'000'000'001, 0, "q"}};
  const auto before = test::read_bytes(path);
  const auto refused = [&](std::vector<JournalEvent> events, const char* why) {
    CAPTURE(why);
    CHECK_THROWS_WITH_AS(pm.append(events), doctest::Contains(why), InvalidArgument);
    CHECK(test::read_bytes(path) == before);
    CHECK(pm.size() == 1);
  };
  JournalEvent low = peer_add;
  low.id = 1;
  refused({low}, "below the next id");
  JournalEvent wrong_identity = peer_fix;
  wrong_identity.origin_id = 8;
  refused({peer_add, wrong_identity}, "names (peer, 8)");
  JournalEvent twice = peer_add;
  twice.id = 3;
  refused({peer_add, twice}, "added a second time");
  JournalEvent nan_value = peer_add;
  std::vector<float> bad = d;
  bad[0] = std::numeric_limits<float>::quiet_NaN();
  nan_value.descriptor = bad;
  refused({nan_value}, "finite");
  refused({peer_fix}, "not live");

  pm.append(std::vector{peer_add, peer_fix});
  CHECK(pm.size() == 2);
  CHECK(pm.memory().find(2)->label == Label::NotTraversable);
  CHECK(pm.journal_info(2)->origin == "peer");
  CHECK(pm.clock().now().wall_ns == 1'000'000'000'001);  // observed: a later event here is later than the peer's
  pm.relabel(2, Label::Traversable, 0.5);
  CHECK(peer_fix.time < pm.journal_info(2)->label_time);
  std::vector<JournalEvent::Kind> kinds;
  pm.read_events([&](const JournalEvent& e) { kinds.push_back(e.kind); });
  CHECK(kinds == std::vector{JournalEvent::Kind::Add, JournalEvent::Kind::Add, JournalEvent::Kind::Relabel,
                             JournalEvent::Kind::Relabel});
  MemoryMerge m;
  m.add_journal(path);
  CHECK(m.records().at({"peer", 7}).label == Label::Traversable);
}

TEST_CASE("append of many events: the same memory as each appended alone, and as the journal reads back") {
  // fit_sample 16: events appended one by one update the fit and the spread incrementally once the memory holds
  // 16 records; the 300 appended at once are fitted once, at the end. Both, and the journal reopened, agree.
  PM::Settings s = evidence_settings("r");
  s.memory.fit_sample = 16;
  s.memory.spread_sample = 8;
  std::vector<std::vector<float>> values;
  std::vector<JournalEvent> events;
  for (RecordId id = 1; id <= 300; ++id) values.push_back(test::descriptor_for(id, kEvidenceDim));
  for (RecordId id = 1; id <= 300; ++id)
    events.push_back({.kind = JournalEvent::Kind::Add,
                      .id = id,
                      .label = id % 3 ? Label::Traversable : Label::NotTraversable,
                      .origin = "peer",
                      .origin_id = id,
                      .time = {1'000'000'000'000 + static_cast<std::int64_t>(id), 0, "peer"},
                      .descriptor = values[id - 1]});
  for (RecordId id = 2; id <= 300; id += 7)  // corrections among them: a relabel of an earlier record
    events.push_back({.kind = JournalEvent::Kind::Relabel,
                      .id = id,
                      .label = Label::NotTraversable,
                      .source = Source::Stuck,
                      .origin = "peer",
                      .origin_id = id,
                      .time = {2'000'000'000'000 + static_cast<std::int64_t>(id), 0, "peer"}});
  test::TempDir dir;
  PM at_once = PM::open(dir.file("at_once.journal"), s);
  at_once.append(events);
  PM alone = PM::open(dir.file("alone.journal"), s);
  for (const JournalEvent& e : events) alone.append(std::span(&e, 1));
  const PM reread = PM::open_read_only(dir.file("at_once.journal"), s);
  for (const PM* other : {static_cast<const PM*>(&alone), &reread}) {
    REQUIRE(other->size() == at_once.size());
    CHECK(other->memory().spread() == at_once.memory().spread());
    const auto a = at_once.memory().metric().scales(), b = other->memory().metric().scales();
    CHECK(std::vector<float>(a.begin(), a.end()) == std::vector<float>(b.begin(), b.end()));
    for (RecordId q = 1000; q < 1040; ++q) {
      const std::vector<float> d = test::descriptor_for(q, kEvidenceDim);
      const Recall x = at_once.memory().recall(d), y = other->memory().recall(d);
      CHECK(x.label == y.label);
      CHECK(x.confidence == y.confidence);
      CHECK(x.novelty == y.novelty);
    }
  }
  CHECK(at_once.memory().spread() > 0);  // fitted: the comparisons above are of a real fit
}
