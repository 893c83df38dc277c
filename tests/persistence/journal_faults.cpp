// Fault injection in the style of SQLite's: a scripted run of a persistent memory where one file-system call
// (or every call from one on) fails, for every call of the run; after each, every acknowledged change must
// load and no unacknowledged one may appear. Then a power-loss model: what follows the last successful sync is
// cut at random, and every record acknowledged before a sync must be there.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <feeler/persistence/persistent_memory.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "persistence/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kFaultsDim = 12;

// Counts the calls that can fail (creating a file, write, fdatasync, directory fsync, ftruncate, rename) and
// fails the chosen one, or every one from it on. A failed write first writes half its bytes, as a full disk
// can; a failed fdatasync also drops what it should have synced, as Linux may. It also keeps, per file, the
// size the last successful fdatasync made durable, for the power-loss model.
struct Faults {
  std::size_t calls = 0;
  std::size_t fail_at = 0;  // 1-based; 0: nothing fails
  bool persistent = false;
  std::string only{};  // when set, fail_at counts only the calls of this kind
  std::size_t counted = 0;
  std::vector<std::string> trace;
  std::map<int, std::string> paths;      // open descriptors
  std::map<std::string, off_t> durable;  // bytes known on disk, per path
  std::size_t journal_syncs = 0;         // successful fdatasyncs of any file
};

struct FaultyFs {
  std::shared_ptr<Faults> f = std::make_shared<Faults>();

  bool fails(const char* what) {
    ++f->calls;
    f->trace.emplace_back(what);
    if (!f->only.empty() && f->only != what) return false;
    const std::size_t n = ++f->counted;
    return f->fail_at != 0 && (n == f->fail_at || (f->persistent && n > f->fail_at));
  }
  int open(const char* path, int flags, mode_t mode) {
    if ((flags & O_CREAT) && fails("create")) return errno = ENOSPC, -1;
    const int fd = ::open(path, flags, mode);
    if (fd >= 0) {
      f->paths[fd] = path;
      if (flags & O_TRUNC) f->durable[path] = 0;
    }
    return fd;
  }
  int close(int fd) {
    f->paths.erase(fd);
    return ::close(fd);
  }
  ssize_t pread(int fd, void* buf, std::size_t n, off_t at) { return ::pread(fd, buf, n, at); }
  ssize_t write(int fd, const void* data, std::size_t n) {
    if (fails("write")) {
      if (n > 1) (void)!::write(fd, data, n / 2);
      return errno = ENOSPC, -1;
    }
    return ::write(fd, data, n);
  }
  int fdatasync(int fd) {
    if (fails("fdatasync")) {
      // The unsynced pages are gone (for one fault: the rewrite must restore them; when every call fails from
      // here on, unsynced records cannot be saved, so the model leaves the file as the kernel had it).
      const auto d = f->durable.find(f->paths[fd]);
      if (!f->persistent) (void)!::ftruncate(fd, d == f->durable.end() ? 0 : d->second);
      return errno = EIO, -1;
    }
    const int rc = ::fdatasync(fd);
    if (rc == 0) {
      f->durable[f->paths[fd]] = ::lseek(fd, 0, SEEK_END);
      ++f->journal_syncs;
    }
    return rc;
  }
  int fsync(int fd) { return fails("fsync directory") ? (errno = EIO, -1) : ::fsync(fd); }
  int ftruncate(int fd, off_t size) {
    if (fails("ftruncate")) return errno = EIO, -1;
    const int rc = ::ftruncate(fd, size);
    auto d = f->durable.find(f->paths[fd]);
    if (rc == 0 && d != f->durable.end()) d->second = std::min(d->second, size);
    return rc;
  }
  int rename(const char* from, const char* to) {
    if (fails("rename")) return errno = EIO, -1;
    const int rc = ::rename(from, to);
    if (rc == 0) {
      f->durable[to] = f->durable[from];
      for (auto& [fd, p] : f->paths) {
        if (p == to)
          p = "(unlinked)";
        else if (p == from)
          p = to;
      }
    }
    return rc;
  }
  int unlink(const char* path) { return ::unlink(path); }
  int flock(int fd, int op) { return ::flock(fd, op); }
};
static_assert(FileSystem<FaultyFs>);

using FaultyPM = PersistentMemory<ScaledL1, BruteForceIndex, ExponentialSimilarity, FaultyFs>;

FaultyPM::Settings faulty_settings(FsyncPolicy policy, std::size_t capacity = 0) {
  FaultyPM::Settings s;
  s.memory.layout = DescriptorLayout::plain(kFaultsDim);
  s.memory.capacity = capacity;
  s.journal.fsync = policy;
  s.journal.fsync_every_n = 3;
  return s;
}
PM::Settings plain(const FaultyPM::Settings& s) { return {s.memory, s.journal, s.origin}; }

FaultyPM open_faulty(const std::string& path, const FaultyPM::Settings& s, const FaultyFs& fs) {
  return FaultyPM::open(path, s, ScaledL1(s.memory.layout), {}, fs);
}

Label faults_label_for(std::uint64_t id) { return id % 3 == 0 ? Label::NotTraversable : Label::Traversable; }

// What the caller was told: the live records and their labels (descriptors follow from the ids).
using Model = std::map<RecordId, Label>;

struct ScriptResult {
  Model acknowledged;
  std::optional<Model> in_doubt;  // the model had the first failed change been stored after all
  bool failed_once = false;
};

// Opens, adds (a bounded memory: some adds evict), relabels, removes, syncs, compacts and goes on, applying to
// the model only what returned normally. The first change that throws is also applied to `in_doubt`.
ScriptResult run_script(const std::string& path, const FaultyPM::Settings& s, FaultyFs fs) {
  ScriptResult r;
  std::optional<FaultyPM> pm;
  try {
    pm.emplace(open_faulty(path, s, fs));
  } catch (const JournalError&) {
    r.failed_once = true;
    return r;
  }
  auto change = [&](auto&& call, auto&& apply) {
    try {
      call();
      apply(r.acknowledged);
    } catch (const JournalError&) {
      if (!r.in_doubt) {
        r.in_doubt = r.acknowledged;
        apply(*r.in_doubt);
      }
      r.failed_once = true;
    }
  };
  auto add = [&](RecordId id) {
    const std::optional<RecordId> evicted = pm->memory().eviction_for(faults_label_for(id));
    change(
        [&] {
          const AddResult a = pm->add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
          REQUIRE(a.id == id);
          REQUIRE(a.evicted == evicted);
        },
        [&](Model& m) {
          if (evicted) m.erase(*evicted);
          m[id] = faults_label_for(id);
        });
  };
  auto relabel = [&](RecordId id, Label l) {
    if (!pm->memory().find(id)) return;
    change([&] { pm->relabel(id, l, 50.0); }, [&](Model& m) { m[id] = l; });
  };
  auto remove = [&](RecordId id) {
    if (!pm->memory().find(id)) return;
    change([&] { pm->remove(id, 60.0); }, [&](Model& m) { m.erase(id); });
  };
  auto other = [&](auto&& call) {
    try {
      call();
    } catch (const JournalError&) {
      r.failed_once = true;
    }
  };
  for (RecordId id = 1; id <= 7; ++id) add(pm->memory().next_id());
  relabel(2, Label::NotTraversable);
  remove(4);
  other([&] { pm->sync(); });
  other([&] { pm->compact(); });
  for (int i = 0; i < 3; ++i) add(pm->memory().next_id());
  relabel(pm->memory().next_id() - 1, Label::NotTraversable);
  remove(5);
  return r;
}

Model loaded(const PM& pm) {
  Model m;
  const RecordStore& st = pm.memory().store();
  for (std::size_t slot = 0; slot < st.slots(); ++slot) {
    if (!st.alive(slot)) continue;
    const RecordId id = st.provenance(slot).id;
    const auto rec = pm.memory().find(id);
    REQUIRE(rec->descriptor == test::descriptor_for(id, kFaultsDim));
    m[id] = rec->label;
  }
  return m;
}

// The message of the JournalError `f` throws ("" when it throws none).
template <class F>
std::string journal_error_of(F&& f) {
  try {
    f();
  } catch (const JournalError& e) {
    return e.what();
  }
  return {};
}

std::string describe(const Model& m) {
  std::string s;
  for (const auto& [id, l] : m) s += std::to_string(id) + (l == Label::Traversable ? "t " : "n ");
  return s;
}
}  // namespace

TEST_CASE("every file-system call of a scripted run can fail: acknowledged changes load, nothing else appears") {
  for (const FsyncPolicy policy : {FsyncPolicy::EveryRecord, FsyncPolicy::EveryN}) {
    for (const bool persistent : {false, true}) {
      const auto s = faulty_settings(policy, 6);
      std::size_t total = 0;
      {
        const test::TempDir dir = test::TempDir::in_memory();
        FaultyFs clean;
        const ScriptResult r = run_script(dir.file("j"), s, clean);
        REQUIRE_FALSE(r.failed_once);
        total = clean.f->calls;
        CHECK(r.acknowledged.size() == 6);
      }
      REQUIRE(total > 25);
      std::size_t failures_seen = 0;
      for (std::size_t at = 1; at <= total; ++at) {
        const test::TempDir dir = test::TempDir::in_memory();  // the faults are injected: no disk needed
        const std::string path = dir.file("j");
        FaultyFs fs;
        fs.f->fail_at = at;
        fs.f->persistent = persistent;
        const ScriptResult r = run_script(path, s, fs);
        failures_seen += r.failed_once;
        const std::string call = fs.f->trace.size() >= at ? fs.f->trace[at - 1] : "?";
        INFO("policy " << static_cast<int>(policy) << std::string(persistent ? ", every call from " : ", only call ")
                       << at << " (" << call << ") failing");
        if (!std::filesystem::exists(path)) {
          CHECK(r.acknowledged.empty());
          continue;
        }
        std::optional<PM> back;
        REQUIRE_NOTHROW(back.emplace(PM::open(path, plain(s))));
        const Model got = loaded(*back);
        CHECK(test::temporaries_beside(path).empty());
        if (!persistent || !r.in_doubt) {
          CHECK_MESSAGE(got == r.acknowledged,
                        "loaded " << describe(got) << "; acknowledged " << describe(r.acknowledged));
        } else {  // nothing can be cut back any more: the first failed change may or may not have landed
          CHECK_MESSAGE((got == r.acknowledged || got == *r.in_doubt),
                        "loaded " << describe(got) << "; acknowledged " << describe(r.acknowledged)
                                  << "; or with the failed change " << describe(*r.in_doubt));
        }
        // The reopened memory takes changes again.
        CHECK_NOTHROW(back->add(test::descriptor_for(1000, kFaultsDim), Label::Traversable, 0.0));
      }
      // Every injected fault surfaced as an error, except in the lock file's holder note (a courtesy) and a
      // final sync on close.
      CHECK(failures_seen + 3 >= total);
    }
  }
}

TEST_CASE("a failed fdatasync is not retried: the journal is rewritten and the same id can be stored again") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  FaultyFs fs;
  const auto s = faulty_settings(FsyncPolicy::EveryRecord);
  auto pm = open_faulty(path, s, fs);
  pm.add(test::descriptor_for(1, kFaultsDim), faults_label_for(1), 1.0);
  fs.f->fail_at = fs.f->counted + 2;  // the add's write, then its fdatasync
  const std::string error =
      journal_error_of([&] { pm.add(test::descriptor_for(2, kFaultsDim), faults_label_for(2), 2.0); });
  CHECK(error.find("record 2 was not stored") != std::string::npos);
  CHECK(error.find("rewritten") != std::string::npos);
  CHECK(fs.f->trace.back() != "fdatasync");  // after the failure came a rewrite, not a second fdatasync
  CHECK(pm.write_failure().empty());
  CHECK(pm.add(test::descriptor_for(2, kFaultsDim), faults_label_for(2), 2.0).id == 2);  // the retry writes id 2 once
  pm.add(test::descriptor_for(3, kFaultsDim), faults_label_for(3), 3.0);
  const PM back = PM::open_read_only(path, plain(s));
  CHECK(loaded(back) == Model{{1, faults_label_for(1)}, {2, faults_label_for(2)}, {3, faults_label_for(3)}});
}

TEST_CASE(
    "a failed fdatasync rewrites the journal with its evidence: acknowledged evidence is kept, the failed "
    "one is not") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  FaultyFs fs;
  const auto s = faulty_settings(FsyncPolicy::EveryRecord);
  auto pm = open_faulty(path, s, fs);
  pm.add(test::descriptor_for(1, kFaultsDim), faults_label_for(1), 1.0);
  const Evidence first = pm.add_evidence({.record = 1, .outcome = Label::Traversable}, 1.0);
  fs.f->fail_at = fs.f->counted + 2;  // the evidence's write, then its fdatasync (which drops what it had)
  const std::string error = journal_error_of(
      [&] { pm.add_evidence({.outcome = Label::NotTraversable, .source = EvidenceSource::Stuck}, 2.0); });
  CHECK(error.find("the evidence was not stored") != std::string::npos);
  CHECK(error.find("rewritten") != std::string::npos);
  const Evidence third = pm.add_evidence({.outcome = Label::Traversable}, 3.0);
  const PM back = PM::open_read_only(path, plain(s));
  std::vector<Evidence> kept;
  back.replay_evidence([&](const Evidence& e) { kept.push_back(e); });
  CHECK(kept == std::vector{first, third});
  CHECK(back.size() == 1);
}

TEST_CASE("a full disk leaves no partial frame behind: later records stay loadable") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  FaultyFs fs;
  const auto s = faulty_settings(FsyncPolicy::Never);
  auto pm = open_faulty(path, s, fs);
  pm.add(test::descriptor_for(1, kFaultsDim), faults_label_for(1), 1.0);
  const auto before = test::read_bytes(path);
  fs.f->fail_at = fs.f->counted + 1;  // the write: half of it lands, then ENOSPC
  const std::string error =
      journal_error_of([&] { pm.add(test::descriptor_for(2, kFaultsDim), faults_label_for(2), 2.0); });
  CHECK(error.find("record 2 was not stored") != std::string::npos);
  CHECK(error.find("No space") != std::string::npos);
  CHECK(test::read_bytes(path) == before);  // cut back to the last good frame
  CHECK(pm.size() == 1);
  // Space freed: appends go on behind a clean frame boundary.
  for (RecordId id = 2; id <= 4; ++id)
    CHECK(pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id).id == id);
  pm.sync();
  const PM back = PM::open_read_only(path, plain(s));
  CHECK(back.size() == 4);
  CHECK(back.load_report().tail.kind == JournalTail::Kind::None);
}

TEST_CASE("compaction failing after its rename: the writer follows the new file or refuses writes") {
  const auto s = faulty_settings(FsyncPolicy::EveryRecord);
  for (const char* failing : {"fsync directory", "rename", "fdatasync", "write", "create"}) {
    INFO("failing call: " << failing);
    test::TempDir dir;
    const std::string path = dir.file("j");
    FaultyFs fs;
    auto pm = open_faulty(path, s, fs);
    for (RecordId id = 1; id <= 5; ++id) pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
    pm.remove(3, 9.0);
    // Find the first call of that kind inside compact() by a dry run on a copy of the counters.
    FaultyFs probe;
    {
      test::TempDir d2;
      auto twin = open_faulty(d2.file("j"), s, probe);
      const std::size_t from = probe.f->calls;
      twin.compact();
      std::size_t k = from;
      while (k < probe.f->trace.size() && probe.f->trace[k] != failing) ++k;
      REQUIRE(k < probe.f->trace.size());
      fs.f->fail_at = fs.f->counted + (k - from) + 1;
    }
    CHECK_THROWS_AS(pm.compact(), JournalError);
    const bool renamed = std::string(failing) == "fsync directory";
    CHECK(pm.write_failure().empty() == !renamed);  // before the rename nothing changed; after it, writes stop
    if (renamed)
      CHECK_THROWS_WITH_AS(pm.add(test::descriptor_for(6, kFaultsDim), faults_label_for(6), 6.0),
                           doctest::Contains("refuses writes"), JournalError);
    else
      CHECK(pm.add(test::descriptor_for(6, kFaultsDim), faults_label_for(6), 6.0).id == 6);
    const PM back = PM::open_read_only(path, plain(s));
    Model want{{1, faults_label_for(1)}, {2, faults_label_for(2)}, {4, faults_label_for(4)}, {5, faults_label_for(5)}};
    if (!renamed) want[6] = faults_label_for(6);
    CHECK(loaded(back) == want);
  }
}

TEST_CASE("a tail that cannot be set aside stays in place and writes are refused") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  const auto s = faulty_settings(FsyncPolicy::EveryRecord);
  {
    PM pm = PM::open(path, plain(s));
    for (RecordId id = 1; id <= 3; ++id) pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
  }
  auto bytes = test::read_bytes(path);
  bytes.resize(bytes.size() - 9);
  test::write_bytes(path, bytes);
  FaultyFs fs;
  fs.f->only = "create";
  fs.f->fail_at = 2;  // the lock file, then the side file
  auto pm = open_faulty(path, s, fs);
  CHECK(pm.size() == 2);
  CHECK(pm.load_report().tail.kind == JournalTail::Kind::Torn);
  CHECK(pm.load_report().tail.quarantine_path.empty());
  CHECK(pm.load_report().tail.quarantine_error.find("No space") != std::string::npos);
  CHECK(pm.write_failure().find("could not be set aside") != std::string::npos);
  CHECK_THROWS_WITH_AS(pm.add(test::descriptor_for(9, kFaultsDim), Label::Traversable, 0.0),
                       doctest::Contains("refuses writes"), JournalError);
  CHECK(test::read_bytes(path) == bytes);  // nothing cut, nothing added
}

TEST_CASE("a full disk while a tail is set aside leaves no partial side file; the tail stays, writes are refused") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  const auto s = faulty_settings(FsyncPolicy::EveryRecord);
  {
    PM pm = PM::open(path, plain(s));
    for (RecordId id = 1; id <= 3; ++id) pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
  }
  auto bytes = test::read_bytes(path);
  bytes.resize(bytes.size() - 9);
  test::write_bytes(path, bytes);
  FaultyFs fs;
  fs.f->only = "write";
  fs.f->fail_at = 2;  // the lock's note, then the side file: half of it lands, then ENOSPC
  auto pm = open_faulty(path, s, fs);
  const JournalTail& t = pm.load_report().tail;
  CHECK(t.kind == JournalTail::Kind::Torn);
  CHECK(t.quarantine_path.empty());
  CHECK(t.quarantine_error.find("No space") != std::string::npos);
  CHECK(pm.write_failure().find("could not be set aside") != std::string::npos);
  std::size_t side_files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path))
    side_files += e.path().filename().string().find(".quarantine") != std::string::npos;
  CHECK(side_files == 0);                  // the partial copy was removed
  CHECK(test::read_bytes(path) == bytes);  // the evidence stays in place
}

TEST_CASE("power loss: whatever follows the last successful sync may vanish, nothing before it does") {
  test::SplitMix g{2024};
  std::size_t rounds = 0, cut_bytes = 0;
  for (const FsyncPolicy policy : {FsyncPolicy::EveryRecord, FsyncPolicy::EveryN, FsyncPolicy::Never}) {
    for (int round = 0; round < 120; ++round, ++rounds) {
      const test::TempDir dir = test::TempDir::in_memory();  // the power cut is modelled: no disk needed
      const std::string path = dir.file("j");
      FaultyFs fs;
      const auto s = faulty_settings(policy);
      std::map<RecordId, std::size_t> acked_at;  // id -> successful syncs when its add began
      {
        auto pm = open_faulty(path, s, fs);
        const std::size_t n = 3 + g.below(20);
        for (std::size_t i = 0; i < n; ++i) {
          const RecordId id = pm.memory().next_id();
          const std::size_t syncs = fs.f->journal_syncs;
          pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
          acked_at[id] = syncs;
          if (g.below(8) == 0) pm.sync();
          if (g.below(16) == 0) pm.compact();
        }
        // The power goes: the process never syncs again (the writer would on close).
        const off_t durable = fs.f->durable[path];
        const auto size = static_cast<off_t>(test::read_bytes(path).size());
        const off_t keep = durable + static_cast<off_t>(g.below(static_cast<std::uint64_t>(size - durable) + 1));
        REQUIRE(::truncate(path.c_str(), keep) == 0);
        cut_bytes += static_cast<std::size_t>(size - keep);
        fs.f->fail_at = fs.f->counted + 1;  // every later call fails: nothing more reaches the disk
        fs.f->persistent = true;
      }
      const PM back = PM::open(path, plain(s));
      const Model got = loaded(back);
      // Pairs, not structured bindings: clang 14 cannot capture those in CHECK_MESSAGE's lambda.
      for (const auto& acked : acked_at) {
        const RecordId id = acked.first;
        const bool durable = fs.f->journal_syncs > acked.second;  // a sync completed after the add began
        if (durable) CHECK_MESSAGE(got.count(id) == 1, "record " << id << " was synced but is gone");
      }
      for (const auto& record : got) {
        const RecordId id = record.first;
        CHECK_MESSAGE(acked_at.count(id) == 1, "record " << id << " never acknowledged");
      }
    }
  }
  MESSAGE(rounds << " power cuts, " << cut_bytes << " unsynced bytes dropped");
  CHECK(cut_bytes > 0);
}

TEST_CASE("a real short write (RLIMIT_FSIZE in a child): records before the limit load, the file stays clean") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  const auto s = plain(faulty_settings(FsyncPolicy::EveryRecord));
  { PM::open(path, s); }
  const auto header = test::read_bytes(path).size();
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG instead of killing
    const rlimit lim{static_cast<rlim_t>(header + 700), static_cast<rlim_t>(header + 700)};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    unsigned char stored = 0, refused = 0;
    try {
      PM pm = PM::open(path, s);
      for (RecordId id = 1; id <= 20; ++id) {
        try {
          pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
          ++stored;
        } catch (const JournalError&) {
          ++refused;
        }
      }
    } catch (...) {
      ::_exit(3);
    }
    const unsigned char out[2] = {stored, refused};
    (void)!::write(fds[1], out, 2);
    ::_exit(0);
  }
  ::close(fds[1]);
  unsigned char got[2] = {0, 0};
  REQUIRE(::read(fds[0], got, 2) == 2);
  ::close(fds[0]);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK(got[0] > 0);
  CHECK(got[1] > 0);  // the limit was reached
  const PM back = PM::open(path, s);
  CHECK(back.size() == got[0]);
  CHECK(back.load_report().tail.kind == JournalTail::Kind::None);  // every short write was cut back
  for (RecordId id = 1; id <= got[0]; ++id) CHECK(back.memory().find(id).has_value());
}

TEST_CASE("when neither the cut nor the rewrite works, writes stop until the memory is reopened") {
  test::TempDir dir;
  const std::string path = dir.file("j");
  FaultyFs fs;
  const auto s = faulty_settings(FsyncPolicy::EveryRecord);
  auto pm = open_faulty(path, s, fs);
  for (RecordId id = 1; id <= 3; ++id) pm.add(test::descriptor_for(id, kFaultsDim), faults_label_for(id), 1.0 * id);
  fs.f->fail_at = fs.f->counted + 2;  // the add's fdatasync and everything after it (the rewrite too)
  fs.f->persistent = true;
  const std::string error =
      journal_error_of([&] { pm.add(test::descriptor_for(4, kFaultsDim), faults_label_for(4), 4.0); });
  CHECK(error.find("record 4 was not stored") != std::string::npos);
  CHECK(error.find("refuses writes from now on") != std::string::npos);
  CHECK(pm.write_failure().find("rewriting the journal from the memory failed") != std::string::npos);
  const std::size_t calls = fs.f->calls;
  CHECK(journal_error_of([&] { pm.relabel(1, Label::NotTraversable, 5.0); }).find("refuses writes") !=
        std::string::npos);
  CHECK(fs.f->calls == calls);  // refused before touching the file
  CHECK(pm.size() == 3);        // recall goes on with what was acknowledged
  fs.f->fail_at = 0;            // the disk is back; a reopen re-verifies the file
  pm = FaultyPM::open_read_only(path, s, ScaledL1(s.memory.layout), {}, fs);
  const Model got = loaded(PM::open(path, plain(s)));
  CHECK((got == Model{{1, faults_label_for(1)}, {2, faults_label_for(2)}, {3, faults_label_for(3)}} ||
         got == Model{{1, faults_label_for(1)},
                      {2, faults_label_for(2)},
                      {3, faults_label_for(3)},
                      {4, faults_label_for(4)}}));
}

TEST_CASE("a real full disk (a 64 KiB tmpfs): refused records are not stored, freed space lets writes go on") {
  test::TempDir dir;
  if (::mount("tmpfs", dir.path.c_str(), "tmpfs", 0, "size=64k") != 0) {
    MESSAGE("skipped: mounting a tmpfs is not allowed here (" << std::strerror(errno) << ")");
    return;
  }
  struct Unmount {
    std::string at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{dir.path};
  const std::string path = dir.file("j");
  const auto s = plain(faulty_settings(FsyncPolicy::EveryRecord));
  test::write_bytes(dir.file("filler"), std::vector<unsigned char>(24 * 1024, 0xAB));
  std::size_t stored = 0, refused = 0;
  {
    PM pm = PM::open(path, s);
    for (RecordId id = 1; refused < 3 && id < 10000; ++id) {
      try {
        pm.add(test::descriptor_for(pm.memory().next_id(), kFaultsDim), Label::Traversable, 1.0 * id);
        ++stored;
      } catch (const JournalError& e) {
        CHECK(std::string(e.what()).find("No space") != std::string::npos);
        ++refused;
      }
    }
    REQUIRE(refused == 3);
    CHECK(stored > 10);
    std::filesystem::remove(dir.file("filler"));  // space freed: the same memory goes on
    for (int i = 0; i < 5; ++i)
      pm.add(test::descriptor_for(pm.memory().next_id(), kFaultsDim), Label::Traversable, 0.0);
    stored += 5;
  }
  const PM back = PM::open(path, s);
  CHECK(back.size() == stored);
  CHECK(back.load_report().tail.kind == JournalTail::Kind::None);
  for (RecordId id = 1; id <= stored; ++id) CHECK(back.memory().find(id).has_value());  // ids 1..stored, no gaps
}
