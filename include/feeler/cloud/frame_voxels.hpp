// One read of a frame for the two things the agent takes from it (paper II.C and II.G): the voxel
// count of the whole finite frame (the gist) and the voxel centroids of the points inside a region
// (the object within reach). The frame is read once; only the blocks holding object points are read
// again, from cache, for their sums. The results are those of VoxelCounter::count(frame) and
// VoxelGrid::downsample(frame, region), bit for bit.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "feeler/cloud/detail/centroid_sums.hpp"
#include "feeler/cloud/detail/voxel_bits.hpp"
#include "feeler/cloud/filter.hpp"
#include "feeler/cloud/point_block.hpp"
#include "feeler/cloud/voxel_count.hpp"
#include "feeler/cloud/voxel_grid.hpp"
#include "feeler/cloud/voxel_key.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/execution.hpp"

namespace feeler {

template <class S>
struct FrameVoxelsResult {
  VoxelCount frame;       ///< every finite point's voxels: VoxelCounter::count(frame)
  VoxelResult<S> object;  ///< the region's centroids: VoxelGrid::downsample(frame, region)
};

/// Both passes in one. Keep one per pipeline so its buffers are reused frame to frame.
template <std::floating_point S = float>
class FrameVoxels {
 public:
  struct Settings {
    S leaf_size_m = S(0.01);  ///< paper II.C: 1 cm, for the gist and the object alike
  };

  FrameVoxels() : FrameVoxels(Settings{}) {}
  explicit FrameVoxels(const Settings& settings) : settings_(settings) {
    FEELER_CHECK(std::isfinite(settings.leaf_size_m) && settings.leaf_size_m > 0, "FrameVoxels::Settings",
                 "leaf_size_m must be finite and > 0");
    inverse_leaf_ = S(1) / settings.leaf_size_m;
  }

  const Settings& settings() const { return settings_; }

  template <PointCloud C, class R>
  requires std::same_as<scalar_t<C>, S> && Region<R, S> FrameVoxelsResult<S> measure(const C& frame, const R& region) {
    FrameVoxelsResult<S> out;
    measure_into(frame, region, out);
    return out;
  }

  /// Points per chunk of the parallel gist pass: a multiple of the block, so every chunk's blocks are the
  /// blocks of the one-thread pass.
  static constexpr std::size_t kPointsPerChunk = 16384;
  /// The parallel pass's object bits: a 64-byte line of 64-bit words holds a bit for each of 512 blocks.
  static constexpr std::size_t kWordsPerLine = 8, kBlocksPerLine = 64 * kWordsPerLine;
  static_assert(kPointsPerChunk % (4 * kBlocksPerLine) == 0, "a chunk's object bits fill whole cache lines");

  /// As measure, writing into `out` so its buffers are reused too. With more than one worker in `exec`
  /// (core/execution.hpp), the gist's pass runs in chunks that the workers claim as they go, each marking its
  /// own voxel bits (a set: their union is the frame's, whatever the order) and a bit per object block of the
  /// chunk; one task adds the object's centroid sums over those blocks, chunk after chunk in frame order as
  /// with one thread, while the other workers go on with the gist. Same results, bit for bit.
  template <PointCloud C, class R, ExecutionPolicy E = Sequential>
  requires std::same_as<scalar_t<C>, S> && Region<R, S>
  void measure_into(const C& frame, const R& region, FrameVoxelsResult<S>& out, const E& exec = {}) {
    if constexpr (BlockCloud<C>) {
      if (exec.workers() > 1 && feeler::size(frame) > kPointsPerChunk)
        return measure_in_chunks(frame, region, out, exec);
    }
    bits_.clear();
    sums_.clear();
    std::size_t voxels = 0, frame_out_of_range = 0, object_out_of_range = 0;
    detail::RegionScan<Everywhere, S> finite(Everywhere{});
    detail::RegionScan<R, S> inside(region);
    if constexpr (BlockCloud<C>) {
      // The gist's loop marks every block and only notes the blocks with object lanes; the object's
      // sums follow over those (a few percent of the frame, still in cache). Adding them in the same
      // loop measured slower than the two passes apart: its state no longer fit the registers.
      object_blocks_.clear();
      const float inverse_leaf = inverse_leaf_;
      auto mark = [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        const unsigned in = inside.inside(b, lanes);  // before the early return: it counts every block
        const unsigned m = finite.inside(b, lanes);
        if (!m) return;
        const detail::BlockKeys keys(b, inverse_leaf);
        if (m & ~keys.valid) [[unlikely]]  // rare, and popcount is a library call on baseline x86-64
          frame_out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        if (in) object_blocks_.push_back({i0, in});
        voxels += bits_.mark_block(keys, m & keys.valid);
      };
      for_each_block(frame, mark);
      auto* const recent = sums_.entries();
      const auto* const base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(frame));
      const std::size_t stride = cloud_traits_t<C>::stride_bytes(frame);
      for (const ObjectBlock& o : object_blocks_) {
        const detail::BlockKeys keys(load_block(frame, o.start), inverse_leaf);
        if (o.lanes & ~keys.valid) [[unlikely]]
          object_out_of_range += static_cast<std::size_t>(std::popcount(o.lanes & ~keys.valid));
        if (const unsigned kept = o.lanes & keys.valid)
          sums_.add_block(recent, base + o.start * stride, stride, keys, kept);
      }
    } else {
      const std::size_t n = feeler::size(frame);
      for (std::size_t i = 0; i < n; ++i) {
        const Point3<S>& p = feeler::point(frame, i);
        const bool in = inside.inside(p);
        if (!finite.inside(p)) continue;
        const auto key = voxel_key(p, inverse_leaf_);
        if (!key) {
          ++frame_out_of_range, object_out_of_range += in;
          continue;
        }
        if (in) sums_.add(p, *key);
        voxels += bits_.mark(*key);
      }
    }
    out.frame.voxels = voxels;
    out.frame.counts = finite.counts(frame);
    out.frame.counts.kept -= frame_out_of_range;
    out.frame.out_of_range = frame_out_of_range;
    sums_.finish(out.object.centroids, out.object.points_per_voxel);
    out.object.counts = inside.counts(frame);
    out.object.counts.kept -= object_out_of_range;
    out.object.out_of_range = object_out_of_range;
  }

 private:
  struct ObjectBlock {
    std::size_t start;  ///< the block's first point
    unsigned lanes;     ///< its lanes inside the region
  };

  template <class C, class R, class E>
  void measure_in_chunks(const C& frame, const R& region, FrameVoxelsResult<S>& out, const E& exec) {
    static_assert(kPointsPerChunk % 4 == 0);
    const std::size_t n = feeler::size(frame), workers = exec.workers();
    const std::size_t chunks = n / kPointsPerChunk + (n % kPointsPerChunk != 0);
    struct Worker {
      detail::RegionScan<Everywhere, S> finite;
      detail::RegionScan<R, S> inside;
      std::size_t voxels = 0, out_of_range = 0;
    };
    std::vector<Worker> work;
    work.reserve(workers);
    for (std::size_t w = 0; w < workers; ++w)
      work.push_back({detail::RegionScan<Everywhere, S>(Everywhere{}), detail::RegionScan<R, S>(region)});
    worker_bits_.resize(workers - 1);
    bits_.clear();
    for (auto& b : worker_bits_) b.clear();
    object_lines_.resize(chunks * kLinesPerChunk);
    if (chunks_done_size_ < chunks) {
      chunks_done_ = std::make_unique<std::atomic<bool>[]>(chunks);
      chunks_done_size_ = chunks;  // after the allocation: a failed one leaves the old pair
    }
    for (std::size_t c = 0; c < chunks; ++c) chunks_done_[c].store(false, std::memory_order_relaxed);
    sums_.clear();
    const float inverse_leaf = inverse_leaf_;

    const auto gist = [&](std::size_t c, Worker& k, detail::VoxelBits& bits) {
      const std::size_t begin = c * kPointsPerChunk, end = std::min(n, begin + kPointsPerChunk);
      ObjectLine* const lines = object_lines_.data() + c * kLinesPerChunk;
      std::fill_n(lines, kLinesPerChunk, ObjectLine{});
      for_each_block_from(frame, begin, [&](std::size_t i0, const PointBlock& b, unsigned lanes) FEELER_ALWAYS_INLINE {
        if (i0 >= end) return false;
        const unsigned in = k.inside.inside(b, lanes);
        const unsigned m = k.finite.inside(b, lanes);
        if (!m) return true;
        const detail::BlockKeys keys(b, inverse_leaf);
        if (m & ~keys.valid) [[unlikely]]
          k.out_of_range += static_cast<std::size_t>(std::popcount(m & ~keys.valid));
        if (in) {
          const std::size_t block = (i0 - begin) / 4;
          lines[block / kBlocksPerLine].words[block % kBlocksPerLine / 64] |= std::uint64_t{1} << (block % 64);
        }
        k.voxels += bits.mark_block(keys, m & keys.valid);
        return true;
      });
    };
    std::size_t object_out_of_range = 0;
    auto* const recent = sums_.entries();
    const auto* const base = reinterpret_cast<const unsigned char*>(cloud_traits_t<C>::data(frame));
    const std::size_t stride = cloud_traits_t<C>::stride_bytes(frame);
    detail::RegionScan<R, S> again(region);  // the workers' test once more, for the lanes; its counts are theirs
    const auto sum = [&](std::size_t c) {    // the object's sums over chunk c's flagged blocks, in frame order
      for (std::size_t line = c * kLinesPerChunk; line < (c + 1) * kLinesPerChunk; ++line) {
        for (std::size_t w = 0; w < kWordsPerLine; ++w) {
          for (std::uint64_t bits = object_lines_[line].words[w]; bits; bits &= bits - 1) {
            const std::size_t block = kBlocksPerLine * line + 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
            const std::size_t start = 4 * block;
            const PointBlock b = load_block(frame, start);
            const unsigned in = again.inside(b, n - start >= 4 ? 0xFu : (1u << (n - start)) - 1);
            const detail::BlockKeys keys(b, inverse_leaf);
            if (in & ~keys.valid) [[unlikely]]
              object_out_of_range += static_cast<std::size_t>(std::popcount(in & ~keys.valid));
            if (const unsigned kept = in & keys.valid)
              sums_.add_block(recent, base + start * stride, stride, keys, kept);
          }
        }
      }
    };

    // One task per worker, each claiming chunks as it goes; the first task also adds the object's sums, chunk
    // after chunk in frame order, as soon as each chunk's bits are done: the sums overlap the other workers'
    // gist instead of following it, and go in the one-thread order. It waits only for a chunk another task has
    // claimed, which that task finishes without waiting, so a policy that runs the tasks one after the other
    // cannot deadlock. A task that fails stops the others' claims and the sums.
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    exec.for_each_chunk(std::min(workers, chunks), 1, [&](std::size_t task, std::size_t, std::size_t w) {
      Worker& k = work[w];
      detail::VoxelBits& bits = w == 0 ? bits_ : worker_bits_[w - 1];
      const bool sums = task == 0;  // one task adds the sums, whichever worker runs it
      std::size_t summed = 0;
      const auto sum_done = [&] {
        while (summed < chunks && chunks_done_[summed].load(std::memory_order_acquire)) sum(summed++);
      };
      try {
        while (!failed.load(std::memory_order_relaxed)) {
          const std::size_t c = next.fetch_add(1, std::memory_order_relaxed);
          if (c >= chunks) break;
          gist(c, k, bits);
          chunks_done_[c].store(true, std::memory_order_release);
          if (sums) sum_done();
        }
        if (sums)
          while (summed < chunks && !failed.load(std::memory_order_acquire)) {
            sum_done();
            if (summed < chunks) std::this_thread::yield();  // a chunk another task claimed is not done yet
          }
      } catch (...) {
        failed.store(true, std::memory_order_release);
        throw;
      }
    });
    std::size_t voxels = work[0].voxels, frame_out_of_range = 0;
    for (auto& b : worker_bits_) voxels += bits_.merge(b);
    for (std::size_t w = 1; w < workers; ++w) {
      work[0].finite.merge(work[w].finite);
      work[0].inside.merge(work[w].inside);
    }
    for (const Worker& k : work) frame_out_of_range += k.out_of_range;
    out.frame.voxels = voxels;
    out.frame.counts = work[0].finite.counts(frame);
    out.frame.counts.kept -= frame_out_of_range;
    out.frame.out_of_range = frame_out_of_range;
    sums_.finish(out.object.centroids, out.object.points_per_voxel);
    out.object.counts = work[0].inside.counts(frame);
    out.object.counts.kept -= object_out_of_range;
    out.object.out_of_range = object_out_of_range;
  }

  Settings settings_;
  S inverse_leaf_;
  detail::VoxelBits bits_;
  detail::CentroidSums<S> sums_;
  std::vector<ObjectBlock> object_blocks_;      // the blocks with object lanes, reused frame to frame
  std::vector<detail::VoxelBits> worker_bits_;  // the parallel pass's workers after the first
  // Which of its blocks hold object lanes, a bit per block. Each chunk's bits fill cache lines of their own, which
  // only its worker writes: lists that one core fills and another reads back cost more than the pass saved.
  struct alignas(64) ObjectLine {
    std::uint64_t words[kWordsPerLine] = {};
  };
  static constexpr std::size_t kLinesPerChunk = kPointsPerChunk / 4 / kBlocksPerLine;
  std::vector<ObjectLine> object_lines_;
  std::unique_ptr<std::atomic<bool>[]> chunks_done_;  // per chunk of the parallel pass: its bits are written
  std::size_t chunks_done_size_ = 0;
};

}  // namespace feeler
