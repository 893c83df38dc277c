// The demo's seeds run side by side: a few threads take the next seed until none is left.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace field_trial {

/// task(i) for every i in [0, count) on `jobs` threads (this one included), the results in index order; the
/// tasks are independent, so the results do not depend on `jobs`. done(i, finished) follows each task. The first
/// task that throws stops the others from starting, and is rethrown once every thread has stopped.
template <class Result, class Task, class Done>
std::vector<Result> run_in_parallel(int count, int jobs, Task&& task, Done&& done) {
  std::vector<Result> results(static_cast<std::size_t>(count));
  std::atomic<int> next{0}, finished{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (int i; (i = next++) < count;) {
      try {
        results[static_cast<std::size_t>(i)] = task(i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        return;
      }
      done(i, ++finished);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace field_trial
