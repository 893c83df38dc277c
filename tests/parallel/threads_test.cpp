// Execution policies (core/execution.hpp): the chunked loop itself, then the frame pass, the descriptor, the
// planner and the whole assessment with two and three threads against one, bit for bit. Every parallel run goes
// through a recording policy that checks the chunks really ran on more than one thread.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/agent.hpp"
#include "feeler/cloud.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/core/random.hpp"
#include "feeler/core/thread_pool.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/io/pcd.hpp"
#include "feeler/planner.hpp"
#include "feeler/sim.hpp"
#include "planner/fixtures.hpp"
#include "support/sim_fixtures.hpp"

using namespace feeler;

namespace {

/// Threads{count}, a ThreadPool (through), or two workers whose chunks run one after the other in the caller's
/// thread (one_after_the_other), recording the threads that ran chunks, so a test knows its loop was really shared.
/// One policy type for all of them: each function under test is compiled once for them (and once for Sequential).
struct Recording {
  struct Seen {
    std::mutex mutex;
    std::set<std::thread::id> threads;
    std::size_t chunks = 0;
  };
  /// One after the other, in order or last chunk first. The frame pass's workers claim its chunks as they go and
  /// one of them adds the object's sums in frame order; with no second thread, neither may wait for the other.
  /// Every chunk goes to worker 1, which the concept allows (a worker runs its chunks one after the other): the
  /// pass must tell its tasks by the chunk, not by the worker.
  enum class InTurn { No, InOrder, LastFirst };
  Threads threads;
  std::shared_ptr<Seen> seen = std::make_shared<Seen>();
  const ThreadPool* pool = nullptr;
  InTurn in_turn = InTurn::No;

  static Recording through(const ThreadPool& p) { return {Threads{1}, std::make_shared<Seen>(), &p}; }
  static Recording one_after_the_other(bool last_first = false) {
    return {Threads{1}, std::make_shared<Seen>(), nullptr, last_first ? InTurn::LastFirst : InTurn::InOrder};
  }
  std::size_t workers() const { return in_turn != InTurn::No ? 2 : pool ? pool->workers() : threads.workers(); }
  template <class F>
  void for_each_chunk(std::size_t n, std::size_t chunk, F&& f) const {
    auto recorded = [&](std::size_t b, std::size_t e, std::size_t w) {
      {
        const std::lock_guard lock(seen->mutex);
        seen->threads.insert(std::this_thread::get_id());
        ++seen->chunks;
      }
      f(b, e, w);
    };
    if (in_turn != InTurn::No) {
      FEELER_CHECK(chunk > 0, "Recording", "chunk must be > 0");
      const std::size_t chunks = n / chunk + (n % chunk != 0);
      for (std::size_t i = 0; i < chunks; ++i) {
        const std::size_t k = in_turn == InTurn::LastFirst ? chunks - 1 - i : i;
        recorded(k * chunk, std::min(n, (k + 1) * chunk), std::size_t{1});
      }
    } else if (pool) {
      pool->for_each_chunk(n, chunk, recorded);
    } else {
      threads.for_each_chunk(n, chunk, recorded);
    }
  }
  std::size_t threads_seen() const {
    const std::lock_guard lock(seen->mutex);
    return seen->threads.size();
  }
};
static_assert(ExecutionPolicy<Recording>);

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
bool same_points(const Cloud<float>& a, const Cloud<float>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i].x(), b[i].x()) || !same_bits(a[i].y(), b[i].y()) || !same_bits(a[i].z(), b[i].z()))
      return false;
  return true;
}
bool same_counts(const FilterCounts& a, const FilterCounts& b) {
  return a.input == b.input && a.kept == b.kept && a.non_finite == b.non_finite && a.outside == b.outside;
}
bool same_point(const Point3<float>& a, const Point3<float>& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same_joints(const JointTarget& a, const JointTarget& b) {
  return same_bits(a.pan_rad, b.pan_rad) && same_bits(a.tilt_rad, b.tilt_rad) &&
         same_bits(a.extension_m, b.extension_m);
}

/// Every field of two plans, floats bit for bit.
void check_same_plan(const Plan<float>& a, const Plan<float>& b) {
  REQUIRE(a.targets.size() == b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    const auto &x = a.targets[i], &y = b.targets[i];
    CAPTURE(i);
    CHECK(x.index == y.index);
    CHECK(same_point(x.surface_point_A, y.surface_point_A));
    CHECK(same_point(x.position_A, y.position_A));
    CHECK(same_joints(x.joints, y.joints));
    CHECK(same_bits(x.score, y.score));
    CHECK(same_bits(x.height_score, y.height_score));
    CHECK(same_bits(x.centroid_score, y.centroid_score));
    CHECK(same_bits(x.density_score, y.density_score));
  }
  REQUIRE(a.approach.has_value() == b.approach.has_value());
  if (a.approach) CHECK(same_joints(*a.approach, *b.approach));
  REQUIRE(a.cut.size() == b.cut.size());
  std::size_t differing_cuts = 0;
  for (std::size_t i = 0; i < a.cut.size(); ++i) {
    const auto &x = a.cut[i], &y = b.cut[i];
    differing_cuts += !(x.index == y.index && same_point(x.point_A, y.point_A) && same_bits(x.score, y.score) &&
                        x.reason == y.reason && x.reach == y.reach && x.conflict == y.conflict);
  }
  CHECK(differing_cuts == 0);
  CHECK(same_point(a.centroid_A, b.centroid_A));
  CHECK(same_bits(a.confidence, b.confidence));
  CHECK(same_bits(a.cutoff, b.cutoff));
  CHECK(same_counts(a.points, b.points));
}

/// A real Kinect frame (../shared/data/rgbd), or nothing (the caller skips with a message).
std::optional<Cloud<float>> kinect_frame(const char* name) {
  const std::string path = std::string(FEELER_SHARED_DIR) + "/data/rgbd/" + name;
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: " << path << " not found");
    return std::nullopt;
  }
  return io::read_pcd(path).points;
}

}  // namespace

TEST_CASE("for_each_chunk: fixed chunks, each once, on the threads asked for") {
  for (std::size_t n : {0u, 1u, 7u, 64u, 1000u}) {
    for (std::size_t chunk : {1u, 3u, 64u, 5000u}) {
      CAPTURE(n);
      CAPTURE(chunk);
      std::vector<std::pair<std::size_t, std::size_t>> sequential;
      Sequential{}.for_each_chunk(n, chunk, [&](std::size_t b, std::size_t e, std::size_t w) {
        CHECK(w == 0);
        sequential.emplace_back(b, e);
      });
      // The chunks tile [0, n) in order.
      std::size_t at = 0;
      for (const auto& [b, e] : sequential) {
        CHECK(b == at);
        CHECK(e > b);
        CHECK(e - b <= chunk);
        at = e;
      }
      CHECK(at == n);
      for (std::size_t threads : {2u, 3u, 8u}) {
        std::mutex m;
        std::vector<std::pair<std::size_t, std::size_t>> seen;
        std::vector<int> hits(n, 0);
        Threads{threads}.for_each_chunk(n, chunk, [&](std::size_t b, std::size_t e, std::size_t w) {
          const std::lock_guard lock(m);
          CHECK(w < threads);
          seen.emplace_back(b, e);
          for (std::size_t i = b; i < e; ++i) ++hits[i];
        });
        std::sort(seen.begin(), seen.end());
        CHECK(seen == sequential);  // the same boundaries whatever the thread count
        CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
      }
    }
  }
  CHECK_THROWS_AS(Sequential{}.for_each_chunk(10, 0, [](std::size_t, std::size_t, std::size_t) {}), InvalidArgument);
  CHECK_THROWS_AS(Threads{2}.for_each_chunk(10, 0, [](std::size_t, std::size_t, std::size_t) {}), InvalidArgument);
}

TEST_CASE("Threads runs chunk k on worker k % count, each worker on its own thread, and rethrows") {
  Recording r{Threads{3}};
  std::mutex m;
  std::vector<std::size_t> worker_of(9);
  std::set<std::thread::id> per_worker[3];
  r.for_each_chunk(9, 1, [&](std::size_t b, std::size_t, std::size_t w) {
    const std::lock_guard lock(m);
    worker_of[b] = w;
    per_worker[w].insert(std::this_thread::get_id());
  });
  for (std::size_t k = 0; k < 9; ++k) CHECK(worker_of[k] == k % 3);
  CHECK(r.threads_seen() == 3);
  for (const auto& ids : per_worker) CHECK(ids.size() == 1);
  CHECK(*per_worker[0].begin() == std::this_thread::get_id());  // worker 0 is the caller

  CHECK_THROWS_WITH_AS(Threads{2}.for_each_chunk(100, 1,
                                                 [](std::size_t b, std::size_t, std::size_t) {
                                                   if (b == 51) throw std::runtime_error("chunk 51");
                                                 }),
                       "chunk 51", std::runtime_error);
  // One thread, or one chunk: the caller's thread alone.
  Recording one{Threads{1}}, single{Threads{4}};
  one.for_each_chunk(100, 10, [](std::size_t, std::size_t, std::size_t) {});
  single.for_each_chunk(10, 10, [](std::size_t, std::size_t, std::size_t) {});
  CHECK(one.threads_seen() == 1);
  CHECK(single.threads_seen() == 1);
}

TEST_CASE("ThreadPool: Threads' chunks and workers, on threads that live as long as the pool, and rethrows") {
  CHECK_THROWS_AS(ThreadPool{0}, InvalidArgument);
  CHECK_THROWS_AS(ThreadPool{1025}, InvalidArgument);
  ThreadPool pool(3);
  CHECK(pool.workers() == 3);
  std::set<std::thread::id> workers_seen[3];
  for (int call = 0; call < 200; ++call) {  // many loops on the same threads, with the chunk count varying
    const std::size_t n = std::size_t(call % 13), chunk = 1 + std::size_t(call % 4);
    std::mutex m;
    std::vector<std::pair<std::size_t, std::size_t>> seen, threads_seen;
    std::vector<std::size_t> worker_of;
    pool.for_each_chunk(n, chunk, [&](std::size_t b, std::size_t e, std::size_t w) {
      const std::lock_guard lock(m);
      seen.emplace_back(b, e);
      worker_of.resize(std::max(worker_of.size(), b / chunk + 1));
      worker_of[b / chunk] = w;
      workers_seen[w].insert(std::this_thread::get_id());
    });
    Threads{3}.for_each_chunk(n, chunk, [&](std::size_t b, std::size_t e, std::size_t) {
      const std::lock_guard lock(m);
      threads_seen.emplace_back(b, e);
    });
    std::sort(seen.begin(), seen.end());
    std::sort(threads_seen.begin(), threads_seen.end());
    CAPTURE(call);
    CHECK(seen == threads_seen);  // each chunk once, Threads' boundaries
    const std::size_t chunks = seen.size(), used = std::min<std::size_t>(3, chunks);
    for (std::size_t k = 0; k < worker_of.size(); ++k) CHECK(worker_of[k] == k % used);
  }
  for (const auto& ids : workers_seen) CHECK(ids.size() == 1);  // worker w is always the same thread
  CHECK(*workers_seen[0].begin() == std::this_thread::get_id());
  CHECK(*workers_seen[1].begin() != *workers_seen[2].begin());

  for (std::size_t thrower : {0u, 1u, 2u}) {  // from the caller's chunks and from the pool's
    CAPTURE(thrower);
    CHECK_THROWS_WITH_AS(pool.for_each_chunk(30, 1,
                                             [&](std::size_t b, std::size_t, std::size_t w) {
                                               if (w == thrower && b >= 9) throw std::runtime_error("chunk");
                                             }),
                         "chunk", std::runtime_error);
    std::atomic<int> ran = 0;  // and the pool still works
    pool.for_each_chunk(30, 1, [&](std::size_t, std::size_t, std::size_t) { ++ran; });
    CHECK(ran == 30);
  }
  // Loops from two threads at once take turns; each runs all its chunks.
  std::atomic<int> a = 0, b = 0;
  std::thread other([&] {
    for (int i = 0; i < 50; ++i) pool.for_each_chunk(20, 1, [&](std::size_t, std::size_t, std::size_t) { ++a; });
  });
  for (int i = 0; i < 50; ++i) pool.for_each_chunk(20, 1, [&](std::size_t, std::size_t, std::size_t) { ++b; });
  other.join();
  CHECK(a == 1000);
  CHECK(b == 1000);
  ThreadPool single(1);  // one worker: the caller alone
  const Recording r = Recording::through(single);
  r.for_each_chunk(100, 10, [](std::size_t, std::size_t, std::size_t) {});
  CHECK(r.threads_seen() == 1);
}

TEST_CASE("neighbour counts and planner scores: two and three threads give one thread's, bit for bit") {
  for (std::size_t n : {300u, 5000u, 30000u}) {
    CAPTURE(n);
    const Cloud<float> bush = test::random_bush<float>(n, 7 + n);
    const NeighborCounts one = radius_neighbor_counts(bush, 0.05f);
    const PlannerSettings<float> settings;
    const GroundPlane<float> ground = level_ground_A(settings);
    const PointScores<float> scores = score_points(bush, settings, ground);
    for (std::size_t threads : {2u, 3u}) {
      CAPTURE(threads);
      const Recording r{Threads{threads}};
      const NeighborCounts many = radius_neighbor_counts(bush, 0.05f, r);
      CHECK(many.counts == one.counts);
      CHECK(many.max_count == one.max_count);
      const PointScores<float> s = score_points(bush, settings, ground, r);
      CHECK(same_bits(s.total, scores.total));
      CHECK(same_bits(s.density, scores.density));
      CHECK(s.neighbors == scores.neighbors);
      CHECK(r.threads_seen() == threads);
    }
  }
  // Against brute force, so a merge that lost or doubled a pair cannot pass by matching a broken one-thread count.
  const Cloud<float> small = test::random_bush<float>(2000, 3);
  const NeighborCounts got = radius_neighbor_counts(small, 0.05f, Threads{3});
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < small.size(); ++i) {
    std::uint32_t want = 0;
    for (const auto& q : small) {
      const float dx = small[i].x() - q.x(), dy = small[i].y() - q.y(), dz = small[i].z() - q.z();
      want += ((dx * dx + dy * dy) + dz * dz) < 0.05f * 0.05f;
    }
    wrong += got.counts[i] != want;
  }
  CHECK(wrong == 0);
}

namespace {
/// f(plan, one) on each of the planner's fixtures (seeded bushes of 500, 5,000 and 20,000 points, and one of 20,000
/// moved 0.4 m ahead, about half beyond reach; confidences 0 and 0.5): plan(exec) plans the fixture with `exec`, one
/// is its one-thread plan.
template <class F>
void for_each_planner_fixture(F&& f) {
  const HapticPlanner<float> planner;
  const Isometry3<float> T = Isometry3<float>::Identity();
  const GroundPlane<float> ground = GroundPlane<float>::level(0.3f);
  const std::pair<std::size_t, float> fixtures[] = {{500, 0.0f}, {5000, 0.0f}, {20000, 0.0f}, {20000, 0.4f}};
  for (const auto& fixture : fixtures) {
    const std::size_t n = fixture.first;  // not a structured binding: clang 14 cannot capture one (CAPTURE)
    const float ahead_m = fixture.second;
    Cloud<float> bush = test::random_bush<float>(n, 11 + n);
    for (auto& p : bush) p.z() += ahead_m;
    for (float confidence : {0.0f, 0.5f}) {
      CAPTURE(n);
      CAPTURE(ahead_m);
      CAPTURE(confidence);
      const Plan<float> one = planner.plan(bush, T, ground, confidence);
      REQUIRE(!one.targets.empty());
      // The kinematics come in several chunks, and beyond reach some candidates are cut as unreachable.
      std::size_t candidates = one.targets.size(), unreachable = 0;
      for (const auto& c : one.cut) {
        candidates += c.reason != CutReason::BelowCutoff;
        unreachable += c.reason == CutReason::Unreachable;
      }
      if (n >= 5000) REQUIRE(candidates > 2 * HapticPlanner<float>::kCandidatesPerChunk);
      REQUIRE((unreachable > 0) == (ahead_m > 0));
      f([&](const auto& exec) { return planner.plan(bush, T, ground, confidence, exec); }, one);
    }
  }
}
}  // namespace

TEST_CASE("planner: every field of the plan is the same with two and three threads, on the fixtures") {
  for_each_planner_fixture([](const auto& plan, const Plan<float>& one) {
    for (std::size_t threads : {2u, 3u}) {
      const Recording r{Threads{threads}};
      check_same_plan(plan(r), one);
      CHECK(r.threads_seen() == threads);
    }
  });
}

TEST_CASE("descriptor: LocalGeometry's values are the same with two and three threads, bit for bit") {
  const LocalGeometry descriptor;
  std::vector<Cloud<float>> objects;
  for (std::size_t n : {400u, 8000u}) objects.push_back(test::random_bush<float>(n, 5 + n));
  const auto camera = test::small_camera();
  for (auto kind : {sim::ObjectKind::Shrub, sim::ObjectKind::Rock, sim::ObjectKind::TallPlants}) {
    const sim::Scene scene = sim::make_scene(kind, 21);
    objects.push_back(camera.render(scene.world, scene.T_world_camera, 22));
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    CAPTURE(k);
    const LocalGeometry::Result one = descriptor.compute(objects[k]);
    for (std::size_t threads : {2u, 3u}) {
      CAPTURE(threads);
      const Recording r{Threads{threads}};
      const LocalGeometry::Result many = descriptor.compute(objects[k], r);
      CHECK(same_bits(many.values, one.values));
      CHECK(many.queries == one.queries);
      CHECK(many.sparse == one.sparse);
      CHECK(r.threads_seen() == threads);
      std::vector<float> out(descriptor.layout().dimension);
      descriptor.describe(objects[k], std::span<float>(out), r);
      CHECK(same_bits(out, one.values));
    }
  }
}

namespace {
void check_same_frame_pass(const Cloud<float>& frame, const ReachAboveGround<float>& region) {
  FrameVoxels<float> voxels;
  const FrameVoxelsResult<float> one = voxels.measure(frame, region);
  REQUIRE(one.object.centroids.size() > 20);
  for (std::size_t threads : {2u, 3u}) {
    CAPTURE(threads);
    const Recording r{Threads{threads}};
    FrameVoxelsResult<float> many;
    for (int twice = 0; twice < 2; ++twice) {  // the second pass reuses the workers' buffers
      voxels.measure_into(frame, region, many, r);
      CHECK(many.frame.voxels == one.frame.voxels);
      CHECK(same_counts(many.frame.counts, one.frame.counts));
      CHECK(many.frame.out_of_range == one.frame.out_of_range);
      CHECK(same_points(many.object.centroids, one.object.centroids));
      CHECK(many.object.points_per_voxel == one.object.points_per_voxel);
      CHECK(same_counts(many.object.counts, one.object.counts));
      CHECK(many.object.out_of_range == one.object.out_of_range);
    }
    CHECK(r.threads_seen() == threads);
  }
  // And against the separate one-thread passes it fuses (so both cannot be wrong alike).
  CHECK(VoxelCounter<float>().count(frame).voxels == one.frame.voxels);
  CHECK(same_points(VoxelGrid<float>().downsample(frame, region).centroids, one.object.centroids));
}
}  // namespace

namespace {
/// The reach of `check_same_frame_pass`, which throws on a point beyond x = `throw_beyond_m` (a region a user
/// wrote, failing mid-frame).
struct ThrowingReach {
  float throw_beyond_m = std::numeric_limits<float>::infinity();
  bool contains(const Point3<float>& p) const {
    if (p.x() > throw_beyond_m) throw std::runtime_error("a region that fails mid-frame");
    return p.norm() < 1.0f;
  }
};
}  // namespace

namespace {
/// Runs a descriptor call of its own on the caller's thread before the chunks (as a work-stealing policy may run
/// other work while it waits).
struct DescribesFirst {
  const LocalGeometry* descriptor;
  const Cloud<float>* other;
  std::vector<float>* nested_values;
  bool* nesting;
  static constexpr std::size_t workers() { return 2; }
  template <class F>
  void for_each_chunk(std::size_t n, std::size_t chunk, F&& f) const {
    if (!*nesting) {  // the same policy type: the nested call is the same instantiation, with the same buffers
      *nesting = true;
      *nested_values = descriptor->compute(*other, *this).values;
    }
    Sequential{}.for_each_chunk(n, chunk, f);
  }
};
}  // namespace

TEST_CASE("descriptor: the same when a policy runs its workers one after the other, or pooled, for other settings") {
  // The descriptor builds its clouds and grids as tasks that its workers claim as they come free, in a fixed
  // order: whichever worker takes which, the values are one thread's. A policy that runs its workers one after
  // the other has the first take them all, without waiting for the second. Also with settings where no radius's
  // queries are the height profile's voxels (leaf_fraction 1/4) and with three radii, one repeated.
  LocalGeometry::Settings quarter;
  quarter.leaf_fraction = 0.25f;
  LocalGeometry::Settings three;
  three.radii_m = {0.3f, 0.1f, 0.1f};
  const auto camera = test::small_camera();
  std::vector<Cloud<float>> objects{test::random_bush<float>(600, 31)};
  for (auto kind : {sim::ObjectKind::Shrub, sim::ObjectKind::Rock}) {
    const sim::Scene scene = sim::make_scene(kind, 23);
    objects.push_back(camera.render(scene.world, scene.T_world_camera, 24));
  }
  ThreadPool pool(2);
  for (const auto& settings : {LocalGeometry::Settings{}, quarter, three}) {
    const LocalGeometry descriptor(settings);
    for (std::size_t k = 0; k < objects.size(); ++k) {
      CAPTURE(k);
      const LocalGeometry::Result one = descriptor.compute(objects[k]);
      REQUIRE(one.queries.size() == settings.radii_m.size());
      const LocalGeometry::Result serial = descriptor.compute(objects[k], Recording::one_after_the_other());
      CHECK(same_bits(serial.values, one.values));
      CHECK(serial.queries == one.queries);
      CHECK(serial.sparse == one.sparse);
      for (int twice = 0; twice < 2; ++twice) {  // the second call reuses the workers' grids and the buffers
        const LocalGeometry::Result pooled = descriptor.compute(objects[k], Recording::through(pool));
        CHECK(same_bits(pooled.values, one.values));
        CHECK(pooled.queries == one.queries);
        CHECK(pooled.sparse == one.sparse);
      }
    }
  }
  // A policy that runs other work on the caller's thread before the chunks (as a work-stealing one may): a
  // descriptor call nested in another's, on the same thread, must leave the outer call's points alone.
  const LocalGeometry plain;
  std::vector<float> nested;
  bool nesting = false;
  const LocalGeometry::Result outer = plain.compute(objects[1], DescribesFirst{&plain, &objects[2], &nested, &nesting});
  CHECK(nesting);
  CHECK(same_bits(outer.values, plain.compute(objects[1]).values));
  CHECK(same_bits(nested, plain.compute(objects[2]).values));
  // The settings change the values (so the loop above compares different descriptors, not one thrice).
  CHECK_FALSE(same_bits(LocalGeometry(quarter).compute(objects[1]).values, LocalGeometry().compute(objects[1]).values));
}

TEST_CASE("frame pass: the same when a policy runs its workers one after the other, in either order, or pooled") {
  const ReachAboveGround<float> region{{Point3<float>::Zero(), 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::Shrub, 35);
  Cloud<float> frame = test::small_camera().render(scene.world, scene.T_world_camera, 36);
  for (const Cloud<float> copy = frame; frame.size() < 3 * FrameVoxels<float>::kPointsPerChunk + 1;)
    frame.insert(frame.end(), copy.begin(), copy.end());
  FrameVoxels<float> voxels;
  const FrameVoxelsResult<float> one = voxels.measure(frame, region);
  REQUIRE(one.object.centroids.size() > 20);
  const auto check = [&](const FrameVoxelsResult<float>& many) {
    CHECK(many.frame.voxels == one.frame.voxels);
    CHECK(same_counts(many.frame.counts, one.frame.counts));
    CHECK(same_points(many.object.centroids, one.object.centroids));
    CHECK(many.object.points_per_voxel == one.object.points_per_voxel);
    CHECK(same_counts(many.object.counts, one.object.counts));
  };
  for (bool last_first : {false, true}) {
    CAPTURE(last_first);
    FrameVoxelsResult<float> many;
    voxels.measure_into(frame, region, many, Recording::one_after_the_other(last_first));
    check(many);
  }
  const ThreadPool pool(2);
  for (int twice = 0; twice < 2; ++twice) {
    FrameVoxelsResult<float> many;
    voxels.measure_into(frame, region, many, Recording::through(pool));
    check(many);
  }
}

TEST_CASE("planner: the same plan when a policy runs its workers one after the other, in either order, or pooled") {
  // The greedy pass takes the candidates' inverse kinematics in chunks as the other task computes them, and
  // computes a chunk itself when nobody has claimed it: in order, it computes them all before the other task
  // starts; last first, the other task has computed them all before it starts. Neither may wait for the other.
  const ThreadPool pool(2);
  for_each_planner_fixture([&](const auto& plan, const Plan<float>& one) {
    for (bool last_first : {false, true}) {
      CAPTURE(last_first);
      check_same_plan(plan(Recording::one_after_the_other(last_first)), one);
    }
    for (int twice = 0; twice < 2; ++twice) check_same_plan(plan(Recording::through(pool)), one);
  });
}

TEST_CASE("frame pass: a region that throws mid-frame stops the pass, and the next pass is right") {
  const sim::Scene scene = sim::make_scene(sim::ObjectKind::Shrub, 37);
  Cloud<float> frame = test::small_camera().render(scene.world, scene.T_world_camera, 38);
  for (const Cloud<float> copy = frame; frame.size() < 3 * FrameVoxels<float>::kPointsPerChunk + 1;)
    frame.insert(frame.end(), copy.begin(), copy.end());
  Cloud<float> failing = frame;
  failing[2 * FrameVoxels<float>::kPointsPerChunk + 5] = Point3<float>(50, 0, 0);  // in the third chunk
  FrameVoxels<float> fresh;
  const FrameVoxelsResult<float> one = fresh.measure(frame, ThrowingReach{});
  REQUIRE(one.object.centroids.size() > 20);
  const ThrowingReach throwing{10.0f};
  const auto check = [&](const FrameVoxelsResult<float>& again) {
    CHECK(again.frame.voxels == one.frame.voxels);
    CHECK(same_points(again.object.centroids, one.object.centroids));
    CHECK(again.object.points_per_voxel == one.object.points_per_voxel);
    CHECK(same_counts(again.object.counts, one.object.counts));
  };
  {  // in order, one task after the other: the first task sums two chunks, then fails in the third's gist
    FrameVoxels<float> voxels;
    FrameVoxelsResult<float> out;
    CHECK_THROWS_AS(voxels.measure_into(failing, throwing, out, Recording::one_after_the_other()), std::runtime_error);
    voxels.measure_into(frame, throwing, out, Recording::one_after_the_other());
    check(out);
    voxels.measure_into(frame, throwing, out);  // and on one thread, after the failed pass
    check(out);
  }
  for (std::size_t threads : {2u, 3u}) {
    CAPTURE(threads);
    FrameVoxels<float> voxels;
    FrameVoxelsResult<float> out;
    CHECK_THROWS_AS(voxels.measure_into(failing, throwing, out, Recording{Threads{threads}}), std::runtime_error);
    voxels.measure_into(frame, throwing, out, Recording{Threads{threads}});
    check(out);
  }
  {  // one thread: the gist stops part-way through the frame
    FrameVoxels<float> voxels;
    FrameVoxelsResult<float> out;
    CHECK_THROWS_AS(voxels.measure_into(failing, throwing, out), std::runtime_error);
    voxels.measure_into(frame, throwing, out);
    check(out);
  }
  {  // VoxelGrid adds as it scans: its sums stop part-way through the frame
    VoxelGrid<float> grid;
    CHECK_THROWS_AS((void)grid.downsample(failing, throwing), std::runtime_error);
    const VoxelResult<float> again = grid.downsample(frame, throwing);
    CHECK(same_points(again.centroids, one.object.centroids));
    CHECK(again.points_per_voxel == one.object.points_per_voxel);
  }
}

TEST_CASE("frame pass: gist and object voxels are the same with two and three threads, on sim and Kinect frames") {
  const ReachAboveGround<float> region{{Point3<float>::Zero(), 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
  const auto camera = test::small_camera();
  for (auto kind : {sim::ObjectKind::Shrub, sim::ObjectKind::Wall}) {
    const sim::Scene scene = sim::make_scene(kind, 31);
    Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 32);
    // Larger than one chunk: the small camera's frame four times over, shifted so the voxels differ.
    const std::size_t n = frame.size();
    for (int k = 1; k < 4; ++k)
      for (std::size_t i = 0; i < n; ++i) frame.push_back(frame[i] + Point3<float>(0.013f * float(k), 0, 0));
    frame.resize(frame.size() - 3);  // a partial last block
    CAPTURE(frame.size());
    REQUIRE(frame.size() > 2 * FrameVoxels<float>::kPointsPerChunk);
    check_same_frame_pass(frame, region);
  }
  {  // A PCL-like buffer (x, y, z, pad: 16-byte records) read through a strided view: the other block loads.
    const sim::Scene scene = sim::make_scene(sim::ObjectKind::Rock, 33);
    Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, 34);
    for (const Cloud<float> copy = frame; frame.size() < 3 * FrameVoxels<float>::kPointsPerChunk + 1;)
      frame.insert(frame.end(), copy.begin(), copy.end());  // (not from frame itself: insert may reallocate)
    std::vector<float> records;
    for (const auto& p : frame) records.insert(records.end(), {p.x(), p.y(), p.z(), 0.0f});
    const StridedView<float> view(records.data(), frame.size(), 4 * sizeof(float));
    FrameVoxels<float> voxels;
    const FrameVoxelsResult<float> one = voxels.measure(frame, region);
    const Recording r{Threads{3}};
    FrameVoxelsResult<float> many;
    voxels.measure_into(view, region, many, r);
    CHECK(many.frame.voxels == one.frame.voxels);
    CHECK(same_counts(many.frame.counts, one.frame.counts));
    CHECK(same_points(many.object.centroids, one.object.centroids));
    CHECK(many.object.points_per_voxel == one.object.points_per_voxel);
    CHECK(same_counts(many.object.counts, one.object.counts));
    CHECK(r.threads_seen() == 3);
  }
  for (const char* name : {"kinect_milk_cartoon.pcd", "kinect_grabber_frame.pcd"}) {
    const auto frame = kinect_frame(name);
    if (!frame) continue;
    CAPTURE(name);
    // The table is about 1 m ahead: a reach around a point 0.8 m ahead, above a plane under the table top.
    const ReachAboveGround<float> table{{Point3<float>(0, 0, 0.8f), 1.0f}, GroundPlane<float>::level(0.5f), 0.02f};
    check_same_frame_pass(*frame, table);
  }
}

namespace {
/// Answers every move with Reached: the plan runs in full.
struct ReachingDriver {
  MoveResult move_to(const JointTarget&) { return MoveResult::reached(); }
};

void check_same_decision(const Decision<float>& a, const Decision<float>& b) {
  CHECK(a.action == b.action);
  CHECK(a.label == b.label);
  CHECK(a.reason == b.reason);
  CHECK(same_counts(a.frame, b.frame));
  CHECK(a.voxels == b.voxels);
  CHECK(same_bits(a.nearest_m, b.nearest_m));
  CHECK(same_bits(a.gist.value, b.gist.value));
  CHECK(a.gist.voxel_count == b.gist.voxel_count);
  CHECK(a.gist.point_count == b.gist.point_count);
  CHECK(a.scene.verified == b.scene.verified);
  CHECK(same_bits(a.descriptor, b.descriptor));
  CHECK(same_bits(a.recall.confidence, b.recall.confidence));
  CHECK(a.recall.label == b.recall.label);
  REQUIRE(a.recall.neighbors.size() == b.recall.neighbors.size());
  for (std::size_t i = 0; i < a.recall.neighbors.size(); ++i) {
    CHECK(a.recall.neighbors[i].id == b.recall.neighbors[i].id);
    CHECK(same_bits(a.recall.neighbors[i].distance, b.recall.neighbors[i].distance));
  }
  REQUIRE(a.plan.has_value() == b.plan.has_value());
  if (a.plan) check_same_plan(*a.plan, *b.plan);
  CHECK(a.probes() == b.probes());
  CHECK(a.learned == b.learned);
}
}  // namespace

TEST_CASE("Agent::assess: the same decisions with two and three threads as with one, in simulation") {
  const auto camera = test::small_camera();
  std::vector<Cloud<float>> frames;
  std::vector<sim::Scene> scenes;
  for (auto kind : {sim::ObjectKind::Shrub, sim::ObjectKind::Rock, sim::ObjectKind::Wall, sim::ObjectKind::Shrub,
                    sim::ObjectKind::Rock, sim::ObjectKind::SmallShrub}) {
    scenes.push_back(sim::make_scene(kind, 40 + frames.size()));
    frames.push_back(camera.render(scenes.back().world, scenes.back().T_world_camera, 50 + frames.size()));
  }
  auto run = [&](auto exec, std::size_t settings_threads) {
    AgentSettings s = sim::agent_settings();
    s.execution = Threads{settings_threads};
    Agent<> agent(s);
    std::vector<Decision<float>> out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      sim::SimAntenna antenna(scenes[i].world, scenes[i].T_world_camera);
      out.push_back(agent.assess(frames[i], antenna, double(i), exec));
    }
    return out;
  };
  const auto one = run(Sequential{}, 1);
  std::size_t planned = 0;
  for (const auto& d : one) planned += d.plan.has_value();
  CHECK(planned >= 3);
  for (std::size_t threads : {2u, 3u}) {
    CAPTURE(threads);
    const Recording r{Threads{threads}};
    const auto many = run(r, 1);
    REQUIRE(many.size() == one.size());
    for (std::size_t i = 0; i < one.size(); ++i) {
      CAPTURE(i);
      check_same_decision(many[i], one[i]);
    }
    CHECK(r.threads_seen() == threads);
    const ThreadPool pool(threads);
    const Recording p = Recording::through(pool);
    const auto pooled = run(p, 1);
    for (std::size_t i = 0; i < one.size(); ++i) {
      CAPTURE(i);
      check_same_decision(pooled[i], one[i]);
    }
    CHECK(p.threads_seen() == threads);
  }
  // Through the settings, with the three-argument assess.
  AgentSettings s = sim::agent_settings();
  s.execution = Threads{2};
  Agent<> agent(s);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    sim::SimAntenna antenna(scenes[i].world, scenes[i].T_world_camera);
    check_same_decision(agent.assess(frames[i], antenna, double(i)), one[i]);
  }
  s.execution = Threads{0};
  CHECK_THROWS_AS(Agent<>{s}, InvalidArgument);
}

TEST_CASE("Agent::assess on a real Kinect frame: planned and from memory, the same with two and three threads") {
  const auto frame = kinect_frame("kinect_milk_cartoon.pcd");
  if (!frame) return;
  // A memory of 1,000 seeded records of the default descriptor, so the recall has neighbours.
  auto make = [](bool trusting) {
    AgentSettings s;
    s.scene_check.enabled = false;  // a table top: no ground where the settings put it (the path from memory)
    s.skip_confidence = trusting ? 0.0f : 2.0f;
    s.max_novelty = std::numeric_limits<float>::infinity();
    const LocalGeometry d;
    Memory<> memory(d.layout());
    SplitMix64 rng(9);
    std::vector<float> v(d.layout().dimension);
    for (int i = 0; i < 1000; ++i) {
      for (float& x : v) x = float(rng.uniform());
      memory.add(v, i % 2 ? Label::Traversable : Label::NotTraversable, 0.0);
    }
    return FixedThresholdAgent<>(s, d, std::move(memory));
  };
  for (bool trusting : {false, true}) {
    CAPTURE(trusting);
    ReachingDriver driver;
    auto agent = make(trusting);
    const Decision<float> one = agent.assess(*frame, driver, 0.0, Sequential{});
    CHECK(one.voxels > 100);
    CHECK(one.plan.has_value() == !trusting);
    for (std::size_t threads : {2u, 3u}) {
      CAPTURE(threads);
      auto fresh = make(trusting);
      const Recording r{Threads{threads}};
      check_same_decision(fresh.assess(*frame, driver, 0.0, r), one);
      CHECK(r.threads_seen() == threads);
      const ThreadPool pool(threads);
      const Recording p = Recording::through(pool);
      auto pooled = make(trusting);
      check_same_decision(pooled.assess(*frame, driver, 0.0, p), one);
      CHECK(p.threads_seen() == threads);
    }
  }
}
