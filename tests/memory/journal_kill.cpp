#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <feeler/memory/persistent_memory.hpp>
#include <set>
#include <vector>

#include "memory/journal_fixtures.hpp"

using namespace feeler;
using PM = PersistentMemory<>;

namespace {
constexpr std::size_t kDim = 56;
constexpr std::size_t kMaxAddsPerRound = 6000;  // 8 bytes each stays under the 64 KiB pipe buffer

Label label_for(std::uint64_t id) { return id % 5 < 2 ? Label::NotTraversable : Label::Traversable; }

PM::Settings settings_for(int round) {
  PM::Settings s;
  s.memory.layout = DescriptorLayout::plain(kDim);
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
    if (round % 5 == 4) pm.compact();
    for (std::size_t i = 0; i < kMaxAddsPerRound; ++i) {
      const RecordId id = pm.memory().next_id();
      pm.add(test::descriptor_for(id, kDim), label_for(id), static_cast<double>(id), Source::Probe);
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

TEST_CASE("SIGKILL at random moments never loses a record reported as written") {
  test::TempDir dir;
  const std::string path = dir.file("kill.journal");
  test::SplitMix rng{20261212};
  std::set<RecordId> reported;
  std::size_t torn = 0, killed = 0;
  // Each round kills the child after a seeded number of acknowledged adds plus a seeded moment more, so the
  // kills land mid-write however fast the machine (or a sanitizer build) is.
  constexpr int kRounds = 24;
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
    const std::size_t acknowledged = 1 + rng.below(60);
    while (bytes.size() < acknowledged * sizeof(RecordId)) {  // until the child has acknowledged that many
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;  // the child ended early: its exit status says why
      bytes.insert(bytes.end(), buf, buf + n);
    }
    ::usleep(static_cast<useconds_t>(rng.below(2000)));  // then a seeded random moment in its next writes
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
    for (std::size_t i = 0; i + sizeof(RecordId) <= bytes.size(); i += sizeof(RecordId)) {
      RecordId id;
      std::memcpy(&id, bytes.data() + i, sizeof id);
      reported.insert(id);
    }

    const PM pm = PM::open(path, settings_for(1));
    torn += pm.load_report().torn_tail;
    for (RecordId id : reported) {
      const auto r = pm.memory().find(id);
      REQUIRE_MESSAGE(r.has_value(), "record " << id << " was reported written but is missing after round " << round);
      REQUIRE(r->descriptor == test::descriptor_for(id, kDim));
      REQUIRE(r->label == label_for(id));
      REQUIRE(r->provenance.timestamp_s == static_cast<double>(id));
    }
  }
  MESSAGE(round << " rounds, " << killed << " killed mid-run, " << reported.size() << " records reported, " << torn
                << " torn tails dropped");
  CHECK(killed >= round / 2);  // the kills really landed while the child was writing
  CHECK(reported.size() >= static_cast<std::size_t>(kRounds));
}
