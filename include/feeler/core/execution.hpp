// Execution policies: how a component runs its loops, given as an argument (small_gicp's manner: the policy
// is the caller's object, never a hidden global pool). The work is cut into chunks whose boundaries depend
// only on the input and the component's chunk size, never on the number of threads, and every reduction is
// exact (integer counts) or done in chunk order afterwards: results are bit for bit those of one thread.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "feeler/core/check.hpp"

namespace feeler {

namespace detail {
inline std::size_t chunk_count(std::size_t n, std::size_t chunk) {
  FEELER_CHECK(chunk > 0, "for_each_chunk", "chunk must be > 0");
  return n / chunk + (n % chunk != 0);
}
}  // namespace detail

/// Every chunk in the caller's thread, in order. The default of every component.
struct Sequential {
  static constexpr std::size_t workers() { return 1; }
  /// f(begin, end, worker) for [0, n) cut into [k chunk, (k + 1) chunk); worker is always 0.
  template <class F>
  void for_each_chunk(std::size_t n, std::size_t chunk, F&& f) const {
    const std::size_t chunks = detail::chunk_count(n, chunk);
    for (std::size_t k = 0; k < chunks; ++k) f(k * chunk, std::min(n, (k + 1) * chunk), std::size_t{0});
  }
};

/// `count` threads: the caller's and count - 1 std::threads started for the call and joined before it returns
/// (no pool outlives a call; starting one costs some tens of microseconds). Chunk k goes to worker k % used,
/// used = min(count, chunks), so which thread runs which chunk is fixed too. count <= 1 runs as Sequential.
/// The first exception a chunk throws is rethrown in the caller once every thread has stopped; chunks not yet
/// started are then skipped.
struct Threads {
  std::size_t count = 2;

  std::size_t workers() const { return std::max<std::size_t>(1, count); }
  /// f(begin, end, worker) for every chunk, worker in [0, workers()): a worker runs its chunks one after the
  /// other, so per-worker scratch needs no lock.
  template <class F>
  void for_each_chunk(std::size_t n, std::size_t chunk, F&& f) const {
    const std::size_t chunks = detail::chunk_count(n, chunk);
    const std::size_t used = std::min(workers(), chunks);
    if (used <= 1) return Sequential{}.for_each_chunk(n, chunk, f);
    std::exception_ptr error;
    std::mutex error_mutex;
    bool failed = false;  // read under error_mutex
    auto work = [&](std::size_t w) {
      for (std::size_t k = w; k < chunks; k += used) {
        {
          const std::lock_guard lock(error_mutex);
          if (failed) return;
        }
        try {
          f(k * chunk, std::min(n, (k + 1) * chunk), w);
        } catch (...) {
          const std::lock_guard lock(error_mutex);
          if (!failed) error = std::current_exception();
          failed = true;
          return;
        }
      }
    };
    std::vector<std::thread> started;
    started.reserve(used - 1);
    std::size_t next = 1;
    try {
      for (; next < used; ++next) started.emplace_back(work, next);
    } catch (...) {  // no thread to be had: the caller runs the missing workers' chunks after its own
    }
    work(0);
    for (auto& t : started) t.join();
    for (std::size_t w = next; w < used; ++w) work(w);  // the workers that could not start (skipped if one failed)
    if (error) std::rethrow_exception(error);
  }
};

/// What a component asks of a policy: a worker count (for per-worker scratch) and a chunked loop that calls
/// f(begin, end, worker) once for every chunk of [0, n), worker < workers(), and returns when all are done.
template <class P>
concept ExecutionPolicy = requires(const P& p, std::size_t n, void (*f)(std::size_t, std::size_t, std::size_t)) {
  { p.workers() } -> std::convertible_to<std::size_t>;
  p.for_each_chunk(n, n, f);
};

static_assert(ExecutionPolicy<Sequential> && ExecutionPolicy<Threads>);

namespace detail {
/// A member named takes_execution of any kind (a constant, a function): declared, so it must be right.
template <class T>
concept DeclaresTakesExecution = requires {
  &T::takes_execution;
};
template <class T>
concept TakesExecutionIsBoolConstant = requires {
  requires std::same_as<decltype(T::takes_execution), const bool>;
  typename std::bool_constant<T::takes_execution>;
};
}  // namespace detail

/// How a slot (a descriptor, a planner) says that it takes a policy as the last argument of its call:
/// `static constexpr bool takes_execution = true;`. The slot's concept then checks that the overload exists
/// for Sequential and Threads, so a typo fails to compile instead of running on one thread unnoticed;
/// `false` has the caller ignore such an overload. Declaring nothing means no policy overload.
template <class T>
concept DeclaresExecution = detail::TakesExecutionIsBoolConstant<T> && std::bool_constant<T::takes_execution>::value;
template <class T>
concept DeclaresNoExecution = detail::TakesExecutionIsBoolConstant<T> && !std::bool_constant<T::takes_execution>::value;
template <class T>
concept DeclaresNothingAboutExecution = !detail::DeclaresTakesExecution<T>;

}  // namespace feeler
