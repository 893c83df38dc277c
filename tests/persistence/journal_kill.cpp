#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <feeler/persistence/persistent_memory.hpp>
#include <set>
#include <vector>

#include "persistence/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kKillDim = 56;
constexpr std::size_t kMaxAddsPerRound = 6000;  // 8 bytes each stays under the 64 KiB pipe buffer

Label kill_label_for(std::uint64_t id) { return id % 5 < 2 ? Label::NotTraversable : Label::Traversable; }

PM::Settings settings_for(int round) {
  PM::Settings s;
  s.memory.layout = DescriptorLayout::plain(kKillDim);
  s.journal.fsync = round % 4 == 0   ? FsyncPolicy::EveryRecord
                    : round % 4 == 1 ? FsyncPolicy::EveryN
                                     : FsyncPolicy::Never;
  s.journal.fsync_every_n = 8;
  return s;
}

// The child: reopen the journal (as a restarted robot would), sometimes compact, then add records and
// report each id on the pipe once `add` has returned. Never returns into the test framework.
[[noreturn]] void child(const std::string& path, int round, int out) {
  try {
    PM pm = PM::open(path, settings_for(round));
    if (round % 5 == 4) {
      pm.compact();
      const RecordId compacted = 0;  // a marker, not an id: the parent counts kills that came before it
      if (::write(out, &compacted, sizeof compacted) != sizeof compacted) _exit(4);
    }
    for (std::size_t i = 0; i < kMaxAddsPerRound; ++i) {
      const RecordId id = pm.memory().next_id();
      pm.add(test::descriptor_for(id, kKillDim), kill_label_for(id), static_cast<double>(id), Source::Probe);
      const auto* p = reinterpret_cast<const unsigned char*>(&id);
      std::size_t left = sizeof id;
      while (left > 0) {
        const ssize_t w = ::write(out, p + (sizeof id - left), left);
        if (w <= 0) _exit(4);
        left -= static_cast<std::size_t>(w);
      }
    }
  } catch (...) {
    _exit(3);  // e.g. the journal failed to load: the parent sees the exit code
  }
  _exit(0);
}
}  // namespace

// Under AddressSanitizer a fork copies the page tables of its shadow memory (0.13 s a round here), so the
// sanitizer pass, which looks for memory errors, kills 200 writers; the plain build kills all 1,000.
#if defined(__SANITIZE_ADDRESS__)  // gcc
constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
#else
constexpr bool kUnderAddressSanitizer = false;
#endif

TEST_CASE("SIGKILL at random moments never loses a record reported as written") {
  // A killed process loses nothing the kernel has, so the page cache is the medium under test: a tmpfs
  // (where fsync costs nothing) serves as well as a disk, and 1,000 rounds stay quick.
  const test::TempDir dir = test::TempDir::in_memory();
  const std::string path = dir.file("kill.journal");
  test::SplitMix rng{20261212};
  std::set<RecordId> reported;
  std::size_t torn = 0, killed = 0, before_compacted = 0;
  // Each round kills the child after a seeded number of acknowledged adds (0 too: during the open, or the
  // compaction every fifth round makes first) plus a seeded moment more, so the kills land mid-write
  // however fast the machine (or a sanitizer build) is.
  constexpr int kRounds = kUnderAddressSanitizer ? 200 : 1000;
  int round = 0;
  for (; round < kRounds; ++round) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::close(fds[0]);
      child(path, round, fds[1]);
    }
    ::close(fds[1]);
    std::vector<unsigned char> bytes;
    unsigned char buf[4096];
    const std::size_t acknowledged = rng.below(8);            // the compaction's marker counts as one
    while (bytes.size() < acknowledged * sizeof(RecordId)) {  // until the child has acknowledged that many
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;  // the child ended early: its exit status says why
      bytes.insert(bytes.end(), buf, buf + n);
    }
    ::usleep(static_cast<useconds_t>(rng.below(1500)));  // then a seeded random moment in its next writes
    ::kill(pid, SIGKILL);
    for (;;) {
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      bytes.insert(bytes.end(), buf, buf + n);
    }
    ::close(fds[0]);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    REQUIRE_MESSAGE((WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0)),
                    "child failed in round " << round << " with status " << status);
    killed += WIFSIGNALED(status);
    bool compacted = false;
    std::vector<RecordId> fresh;
    for (std::size_t i = 0; i + sizeof(RecordId) <= bytes.size(); i += sizeof(RecordId)) {
      RecordId id;
      std::memcpy(&id, bytes.data() + i, sizeof id);
      if (id == 0)
        compacted = true;
      else
        fresh.push_back(id);
    }
    reported.insert(fresh.begin(), fresh.end());
    before_compacted += round % 5 == 4 && !compacted && WIFSIGNALED(status);

    // This round's records every round, all of them every 100 rounds (the journal keeps growing).
    const PM pm = PM::open(path, settings_for(1));
    torn += pm.load_report().tail.kind != JournalTail::Kind::None;
    const bool all = round % 100 == 99;
    for (RecordId id : all ? std::vector<RecordId>(reported.begin(), reported.end()) : fresh) {
      const auto r = pm.memory().find(id);
      REQUIRE_MESSAGE(r.has_value(), "record " << id << " was reported written but is missing after round " << round);
      REQUIRE(r->descriptor == test::descriptor_for(id, kKillDim));
      REQUIRE(r->label == kill_label_for(id));
      REQUIRE(r->provenance.timestamp_s == static_cast<double>(id));
    }
  }
  MESSAGE(round << " rounds, " << killed << " killed mid-run (" << before_compacted
                << " before a compaction returned), " << reported.size() << " records reported, " << torn
                << " torn tails set aside");
  CHECK(killed >= round / 2);  // the kills really landed while the child was writing
  CHECK(before_compacted > 0);
  CHECK(reported.size() >= static_cast<std::size_t>(kRounds));
}
