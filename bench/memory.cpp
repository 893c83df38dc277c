// Recall cost of the memory (paper II.D) against its size, for each index and metric, k = 1, 3, 5, next to a
// plain streaming read of the same descriptors (the bound a brute-force recall should approach); and what a
// restart costs: opening a journal of that many records.
#include <benchmark/benchmark.h>
#include <feeler/core/random.hpp>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <feeler/memory.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace feeler;
constexpr std::size_t kDim = 56;

using Rng = feeler::SplitMix64;  // seeded, portable (core/random.hpp)

// Uniform descriptors are the kd-tree's worst case; "clustered" ones (20 tight object classes) resemble a
// robot's memory of a few kinds of objects seen many times.
std::vector<float> draw(Rng& g, bool clustered) {
  std::vector<float> d(kDim);
  if (!clustered) {
    for (float& v : d) v = g.uniformf();
    return d;
  }
  Rng centre{1000 + g.next() % 20};
  for (float& v : d)
    v = std::min(1.0f, std::max(0.0f, 0.1f + 0.8f * centre.uniformf() + 0.04f * (g.uniformf() - 0.5f)));
  return d;
}

const RecordStore& store_of(std::size_t n, bool clustered) {
  static std::map<std::pair<std::size_t, bool>, std::unique_ptr<RecordStore>> cache;
  auto& slot = cache[{n, clustered}];
  if (!slot) {
    slot = std::make_unique<RecordStore>(kDim);
    Rng g{n * 2 + clustered};
    for (std::size_t i = 0; i < n; ++i)
      slot->append(draw(g, clustered), i % 2 ? Label::Traversable : Label::NotTraversable,
                   Provenance{i + 1, 0.0, Source::Probe, 0});
  }
  return *slot;
}

std::vector<std::vector<float>> queries(bool clustered) {
  Rng g{777};
  std::vector<std::vector<float>> q;
  for (int i = 0; i < 64; ++i) q.push_back(draw(g, clustered));
  return q;
}

/// This thread's CPU time: the machine is shared, so wall time would count other people's work.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The line histogram's shape: four blocks of 14 values.
DescriptorLayout layout() {
  DescriptorLayout l{"bench", "v1", kDim, {}};
  for (std::size_t b = 0; b < 4; ++b)
    l.blocks.push_back({std::string(1, 'b').append(std::to_string(b)), b * 14, 14, 0.25f, 0.1f});
  return l;
}

template <class M>
M metric() {
  return M(layout());
}

void BM_StreamRead(benchmark::State& state) {
  const RecordStore& st = store_of(static_cast<std::size_t>(state.range(0)), false);
  for (auto _ : state) benchmark::DoNotOptimize(detail::plain_sum(st.data(), st.slots() * kDim));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * st.slots() * kDim * sizeof(float)));
  state.counters["records"] = static_cast<double>(st.slots());
}

// range(0) = records, range(1) = k, range(2) = clustered (0/1).
template <class M, template <class> class Index>
void BM_Recall(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto k = static_cast<std::size_t>(state.range(1));
  const bool clustered = state.range(2) != 0;
  const RecordStore& st = store_of(n, clustered);
  // One index per (size, data set) and metric, shared by the k = 1, 3, 5 runs; the index keeps a pointer to
  // the metric, so the metric lives as long as the cache.
  static const M m = metric<M>();
  static std::map<std::pair<std::size_t, bool>, std::pair<std::unique_ptr<Index<M>>, double>> indices;
  auto& entry = indices[{n, clustered}];
  if (!entry.first) {
    const auto t0 = std::chrono::steady_clock::now();
    entry.first = std::make_unique<Index<M>>(st, m, typename Index<M>::Settings{});
    entry.second = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const Index<M>& index = *entry.first;
  const double build_s = entry.second;
  const auto qs = queries(clustered);
  std::vector<Neighbor> neighbours;
  // Each iteration also streams the descriptors once, alternating which goes first, and both are timed on
  // this thread's CPU clock: on a shared machine the ratio then compares like with like.
  double recall_s = 0.0, read_s = 0.0;
  std::size_t it = 0;
  for (auto _ : state) {
    const bool read_first = it % 2 == 0;
    double t = cpu_seconds();
    if (read_first) {
      benchmark::DoNotOptimize(detail::plain_sum(st.data(), st.slots() * kDim));
      read_s += cpu_seconds() - t;
      t = cpu_seconds();
    }
    neighbours.resize(k);
    benchmark::DoNotOptimize(index.search(qs[it++ % qs.size()].data(), neighbours));
    benchmark::DoNotOptimize(neighbours.data());
    const double recall_t = cpu_seconds() - t;
    recall_s += recall_t;
    if (!read_first) {
      t = cpu_seconds();
      benchmark::DoNotOptimize(detail::plain_sum(st.data(), st.slots() * kDim));
      read_s += cpu_seconds() - t;
    }
    state.SetIterationTime(recall_t);
  }
  const auto iters = static_cast<double>(state.iterations());
  state.counters["ns_per_record"] = recall_s / iters * 1e9 / static_cast<double>(n);
  state.counters["ratio_vs_read"] = recall_s / read_s;
  state.counters["read_us"] = read_s / iters * 1e6;
  state.counters["build_s"] = build_s;
  std::size_t extra = 0;
  if constexpr (requires { index.tree_bytes(); }) extra = index.tree_bytes();
  state.counters["bytes_per_record"] =
      static_cast<double>(st.bytes_per_record()) + static_cast<double>(extra) / static_cast<double>(n);
}

void sizes_brute(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {100, 1000, 10000, 100000, 1000000})
    for (std::int64_t k : {1, 3, 5}) b->Args({n, k, 0});
  b->Args({100000, 5, 1});
}
void sizes_tree(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {100, 1000, 10000, 100000, 1000000})
    for (std::int64_t k : {1, 3, 5}) b->Args({n, k, 0});
  for (std::int64_t n : {10000, 100000}) b->Args({n, 5, 1});
}

// The store's records as one peer's Add events (the fleet's replica, a merge).
std::vector<JournalEvent> peer_adds(const RecordStore& st) {
  std::vector<JournalEvent> events;
  for (std::size_t i = 0; i < st.slots(); ++i)
    events.push_back({.kind = JournalEvent::Kind::Add,
                      .id = st.id(i),
                      .label = st.label(i),
                      .origin = "peer",
                      .origin_id = st.id(i),
                      .time = {1'000'000'000'000 + static_cast<std::int64_t>(i), 0, "peer"},
                      .descriptor = std::span<const float>(st.descriptor(i), kDim)});
  return events;
}

// A journal of n records (the store's, appended in one write), in the temporary folder while the program runs.
struct JournalFile {
  std::filesystem::path folder;
  std::string path;
  JournalFile(const RecordStore& st, const PersistentMemory<>::Settings& s)
      : folder(std::filesystem::temp_directory_path() /
               ("feeler_bench_journal_" + std::to_string(::getpid()) + "_" + std::to_string(st.slots()))) {
    std::filesystem::create_directories(folder);
    path = (folder / "memory.journal").string();
    PersistentMemory<> pm = PersistentMemory<>::open(path, s);
    pm.append(peer_adds(st));
  }
  JournalFile(const JournalFile&) = delete;
  ~JournalFile() {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
  }
};

// A robot's restart: PersistentMemory::open reads, checks and replays every frame, then fits the memory once.
void BM_JournalOpen(benchmark::State& state) {
  const RecordStore& st = store_of(static_cast<std::size_t>(state.range(0)), false);
  PersistentMemory<>::Settings s;
  s.memory.layout = layout();
  static std::map<std::size_t, std::unique_ptr<JournalFile>> files;
  auto& file = files[st.slots()];
  if (!file) file = std::make_unique<JournalFile>(st, s);
  for (auto _ : state) {
    PersistentMemory<> pm = PersistentMemory<>::open(file->path, s);
    benchmark::DoNotOptimize(pm.size());
  }
  state.counters["s_per_record"] = benchmark::Counter(
      static_cast<double>(st.slots()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * std::filesystem::file_size(file->path)));
}

// A peer's n records appended to an empty journal in one call: checked, written, applied (the file is new
// each time, made outside the timing).
void BM_JournalAppend(benchmark::State& state) {
  const RecordStore& st = store_of(static_cast<std::size_t>(state.range(0)), false);
  PersistentMemory<>::Settings s;
  s.memory.layout = layout();
  s.journal.fsync = FsyncPolicy::Never;  // the cost of the library, not of the disk
  const std::vector<JournalEvent> events = peer_adds(st);
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("feeler_bench_append_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string path = (folder / "memory.journal").string();
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove(path);
    std::optional<PersistentMemory<>> pm(PersistentMemory<>::open(path, s));
    state.ResumeTiming();
    pm->append(events);
    state.PauseTiming();
    pm.reset();
    state.ResumeTiming();
  }
  std::error_code ignored;
  std::filesystem::remove_all(folder, ignored);
  state.counters["s_per_record"] = benchmark::Counter(
      static_cast<double>(st.slots()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_JournalAppend)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_JournalOpen)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_StreamRead)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->MinTime(0.05);
BENCHMARK(BM_Recall<WeightedL1, BruteForceIndex>)->Apply(sizes_brute)->UseManualTime()->MinTime(0.05);
BENCHMARK(BM_Recall<ScaledL1, BruteForceIndex>)->Apply(sizes_brute)->UseManualTime()->MinTime(0.05);
BENCHMARK(BM_Recall<L1, BruteForceIndex>)->Apply(sizes_brute)->UseManualTime()->MinTime(0.05);
BENCHMARK(BM_Recall<L2, BruteForceIndex>)->Apply(sizes_brute)->UseManualTime()->MinTime(0.05);
BENCHMARK(BM_Recall<WeightedL1, KdTreeIndex>)->Apply(sizes_tree)->UseManualTime()->MinTime(0.05);
BENCHMARK(BM_Recall<L1, KdTreeIndex>)->Apply(sizes_tree)->UseManualTime()->MinTime(0.05);
BENCHMARK(BM_Recall<L2, KdTreeIndex>)->Apply(sizes_tree)->UseManualTime()->MinTime(0.05);
BENCHMARK_MAIN();
