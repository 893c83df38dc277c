// Fuzz target: every consumer of a memory journal gives the one reader's verdict on the same bytes. The input
// becomes a journal file (the first byte picks how: bit 0 set, the rest are frame payloads behind a valid header,
// lengths and CRCs made right; bit 1, the last frame's payload then gets one bit flipped; bit 2, the file is cut by
// up to 255 bytes), and each consumer opens it: PersistentMemory::open and open_read_only, feeler_memory's verify,
// MemoryMerge::add_journal and the fleet's Replica. Their verdicts (ok, torn, damaged or refused, at which byte,
// why) must equal the reader's: with one reader underneath, this checks that no consumer adds a rule of its own.
// A difference, a crash or an exception other than a verdict is a finding.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <feeler/persistence/crc32.hpp>
#include <feeler/persistence/merge.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <feeler/persistence/reader.hpp>

#include "fleet/replica.hpp"
#include "fuzz/fuzz_support.hpp"
#include "memory_tool/memory_tool.hpp"

namespace {
using PM = feeler::PersistentMemory<>;
constexpr std::size_t kDim = 4;

PM::Settings settings() {
  PM::Settings s;
  s.memory.layout = feeler::DescriptorLayout::plain(kDim);
  s.journal.fsync = feeler::FsyncPolicy::Never;
  return s;
}

feeler::JournalFormat format() {
  const PM::Settings s = settings();
  return {kDim,
          s.memory.layout.id(),
          std::string(feeler::ScaledL1::name),
          feeler::metric_settings_id(feeler::ScaledL1(s.memory.layout)),
          std::string(feeler::ExponentialSimilarity::name),
          feeler::ExponentialSimilarity().settings_id(),
          s.origin};
}

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

std::vector<unsigned char> file_of(const std::uint8_t* data, std::size_t size) {
  const unsigned mode = data[0];
  std::vector<unsigned char> file;
  if (!(mode & 1u)) return std::vector<unsigned char>(data + 1, data + size);
  file = feeler::encode_header(format());
  std::size_t last = file.size(), last_len = 0;
  std::size_t at = (mode & 4u) ? 2 : 1;
  for (; at < size;) {
    const std::size_t n = std::min<std::size_t>(data[at], size - at - 1);
    const unsigned char* p = data + at + 1;
    last = file.size(), last_len = n;
    put_u32(file, static_cast<std::uint32_t>(n));
    put_u32(file, feeler::crc32(file.data() + last, 4));
    file.insert(file.end(), p, p + n);
    put_u32(file, feeler::crc32(p, n));
    at += 1 + n;
  }
  if ((mode & 2u) && last_len > 0)
    file[last + 8 + (mode >> 3) % last_len] ^= static_cast<unsigned char>(1u << (mode % 8));
  if ((mode & 4u) && size > 1) file.resize(file.size() - std::min<std::size_t>(data[1], file.size()));
  return file;
}

// What a consumer said: the verdict it reported, through its load report or its JournalError.
struct Said {
  feeler::JournalVerdict verdict;
  bool refused_by_error = false;
};

template <class F>
Said said(F&& open) {
  try {
    return {open(), false};
  } catch (const feeler::JournalError& e) {
    if (!e.verdict()) std::abort();  // a failed system call on a tmpfs: not what this target looks for
    return {*e.verdict(), true};
  }
}

// `throws`: a refusal is a JournalError (an opening, a merge), not a report (verify).
void check(const char* who, const Said& got, const feeler::JournalVerdict& want, bool throws = true) {
  const bool refusal = want.kind == feeler::JournalVerdict::Kind::Refused;
  if (got.verdict == want && (!throws || got.refused_by_error == refusal)) return;
  std::fprintf(stderr, "%s: '%s', the reader: '%s'\n", who, got.verdict.text().c_str(), want.text().c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::vector<unsigned char> file = file_of(data, size);
  const std::string& path = feeler::fuzz::scratch("verdicts.journal");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const auto fresh = [&](const std::string& p) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) std::filesystem::remove(e.path());
    feeler::fuzz::write_file(p, file.data(), file.size());
    return p;
  };
  fresh(path);
  const feeler::JournalReader reader(path);
  const feeler::JournalVerdict any = reader.read().verdict;           // verify's and merge's: any format
  const feeler::JournalVerdict mine = reader.read(format()).verdict;  // the memory's and the replica's

  check("open_read_only", said([&] { return PM::open_read_only(path, settings()).load_report().verdict; }), mine);
  check("verify", said([&] { return feeler::memory_tool::verify_journal(path).verdict; }), any, false);
  check("merge", said([&] {
          feeler::MemoryMerge m;
          return m.add_journal(path).verdict;
        }),
        any);
  check("open", said([&] { return PM::open(fresh(path), settings()).load_report().verdict; }), mine);
  check("replica", said([&] {
          return feeler::fleet::Replica(fresh(path), "local", settings().memory.layout).journal().load_report().verdict;
        }),
        mine);
  // The memory's expectation only adds the header's format: the same frames, the same verdict.
  if (mine.kind != feeler::JournalVerdict::Kind::Refused || mine.offset != 0) {
    if (!(mine == any)) std::abort();
  }
  return 0;
}
