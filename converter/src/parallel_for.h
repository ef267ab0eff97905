// Runs independent jobs on a few threads. The converter encodes a scene's
// primitives this way: each job writes only its own result, and the caller
// reads them in scene order afterwards, so the output does not depend on the
// thread count or on which job finished first.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace pwmesh {

// The threads `requested` means: itself, or one per core for 0.
inline unsigned threadCount(unsigned requested) {
  return requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

// The threads to use for `jobs` jobs when `requested` (0: one per core) were asked for.
inline unsigned threadsFor(size_t jobs, unsigned requested) {
  return static_cast<unsigned>(std::max<size_t>(1, std::min<size_t>(threadCount(requested), jobs)));
}

// Calls work(order[0]), work(order[1]), ... on up to `threads` threads (this one
// among them), each index once; returns when all are done. The first exception a
// job throws is rethrown here, once every thread has stopped.
inline void parallelFor(const std::vector<size_t>& order, unsigned threads, const std::function<void(size_t)>& work) {
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto run = [&]() {
    for (size_t i; (i = next.fetch_add(1)) < order.size();) {
      try {
        work(order[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure) failure = std::current_exception();
        next = order.size();  // start no more jobs
      }
    }
  };
  std::vector<std::thread> helpers;
  for (unsigned t = 1; t < threadsFor(order.size(), threads); ++t) helpers.emplace_back(run);
  run();
  for (std::thread& helper : helpers) helper.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace pwmesh
