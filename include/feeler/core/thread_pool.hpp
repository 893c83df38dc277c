// A user-owned pool of threads as an execution policy (core/execution.hpp): its threads start once, with the
// pool, and wait between loops, where Threads starts and joins its threads in every call (some tens of
// microseconds each, several times per assessment). The caller owns the pool and passes it, as small_gicp's
// callers do; nothing is global. Chunks go to workers as with Threads, so results are bit for bit the same.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/execution.hpp"

namespace feeler {

/// `count` workers: the caller's thread and count - 1 threads of the pool's own, started by the constructor and
/// joined by the destructor. for_each_chunk gives chunk k to worker k % used, used = min(count, chunks), as
/// Threads does, and worker w > 0 is always the same thread. The first exception a chunk throws is rethrown in
/// the caller once every worker has stopped; chunks not yet started are then skipped, and the pool stays usable.
/// One loop at a time: calls from several threads take turns. Neither copyable nor movable.
class ThreadPool {
 public:
  explicit ThreadPool(std::size_t count) : state_(std::make_unique<State>()) {
    FEELER_CHECK(count >= 1 && count <= 1024, "ThreadPool", "count must be in [1, 1024]");
    state_->count = count;
    threads_.reserve(count - 1);
    try {
      for (std::size_t w = 1; w < count; ++w) threads_.emplace_back(serve, state_.get(), w);
    } catch (...) {  // no thread to be had: stop those that started, then report
      stop();
      throw;
    }
  }
  ThreadPool(const ThreadPool&) = delete;  // it owns threads: hold it by reference (or in a unique_ptr)
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() { stop(); }

  std::size_t workers() const { return state_->count; }

  /// f(begin, end, worker) for every chunk of [0, n), worker in [0, workers()); returns when all are done.
  template <class F>
  void for_each_chunk(std::size_t n, std::size_t chunk, F&& f) const {
    const std::size_t chunks = detail::chunk_count(n, chunk);
    const std::size_t used = std::min(state_->count, chunks);
    if (used <= 1) return Sequential{}.for_each_chunk(n, chunk, f);
    State& s = *state_;
    const std::lock_guard one_loop(s.loop_mutex);
    using Fn = std::remove_reference_t<F>;
    const auto run = [](void* fn, std::size_t b, std::size_t e, std::size_t w) { (*static_cast<Fn*>(fn))(b, e, w); };
    {
      const std::lock_guard lock(s.mutex);
      s.job = Job{const_cast<void*>(static_cast<const void*>(std::addressof(f))), run, n, chunk, chunks, used};
      s.error = nullptr;
      s.failed.store(false, std::memory_order_relaxed);
      s.pending.store(used - 1, std::memory_order_relaxed);
      s.generation.fetch_add(1, std::memory_order_release);
    }
    s.wake.notify_all();
    work(s, 0);
    for (int spin = 0; spin < kSpins && s.pending.load(std::memory_order_acquire) != 0; ++spin) relax();
    std::unique_lock lock(s.mutex);
    s.done.wait(lock, [&] { return s.pending.load(std::memory_order_acquire) == 0; });
    if (s.error) std::rethrow_exception(std::exchange(s.error, nullptr));
  }

 private:
  struct Job {
    void* fn = nullptr;
    void (*run)(void*, std::size_t, std::size_t, std::size_t) = nullptr;
    std::size_t n = 0, chunk = 1, chunks = 0, used = 0;
  };
  struct State {
    std::size_t count = 1;
    std::mutex loop_mutex;  // one for_each_chunk at a time
    std::mutex mutex;       // the job and the error; the sleepers' condition variables
    std::condition_variable wake, done;
    Job job;
    std::exception_ptr error;
    bool stopping = false;
    std::atomic<bool> failed = false;
    std::atomic<std::size_t> pending = 0;  // the pool's workers still running the job
    std::atomic<std::uint64_t> generation = 0;
  };

  /// How long a waiting thread polls before it sleeps on a condition variable: a loop starting within some
  /// microseconds of the last one (as an assessment's do) then finds its workers awake. Waking one through the
  /// condition variable takes about 10 us on this project's machine.
  static constexpr int kSpins = 20000;
  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();  // tells the core this is a spin: the other hyperthread gets the cycles
#else
    std::this_thread::yield();
#endif
  }

  /// Worker w's chunks of the current job, one after the other. The job was set before the generation moved,
  /// and stays until every worker is done, so it is read without the lock.
  static void work(State& s, std::size_t w) {
    const Job job = s.job;
    for (std::size_t k = w; k < job.chunks; k += job.used) {
      if (s.failed.load(std::memory_order_relaxed)) return;
      try {
        job.run(job.fn, k * job.chunk, std::min(job.n, (k + 1) * job.chunk), w);
      } catch (...) {
        const std::lock_guard lock(s.mutex);
        if (!s.failed.load(std::memory_order_relaxed)) s.error = std::current_exception();
        s.failed.store(true, std::memory_order_relaxed);
        return;
      }
    }
  }

  static void serve(State* s, std::size_t w) {
    std::uint64_t seen = 0;
    for (;;) {
      for (int spin = 0; spin < kSpins && s->generation.load(std::memory_order_acquire) == seen; ++spin) relax();
      {
        std::unique_lock lock(s->mutex);
        s->wake.wait(lock, [&] { return s->stopping || s->generation.load(std::memory_order_acquire) != seen; });
        if (s->stopping) return;
        seen = s->generation.load(std::memory_order_acquire);
        if (w >= s->job.used) continue;  // fewer chunks than workers: not counted in pending
      }
      work(*s, w);
      if (s->pending.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        const std::lock_guard lock(s->mutex);  // the caller checks pending under it before it sleeps
        s->done.notify_one();
      }
    }
  }

  void stop() {
    {
      const std::lock_guard lock(state_->mutex);
      state_->stopping = true;
    }
    state_->wake.notify_all();
    for (auto& t : threads_) t.join();
    threads_.clear();
  }

  std::unique_ptr<State> state_;
  std::vector<std::thread> threads_;
};

static_assert(ExecutionPolicy<ThreadPool>);

}  // namespace feeler
