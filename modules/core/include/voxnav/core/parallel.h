#pragma once
// A minimal fork-join loop (scan simulation, carving, the demos' pictures): the items [0, count)
// are cut into chunks of `chunk` items, and `threads` std::threads take chunks in turn from an
// atomic counter (dynamic scheduling, so a core that another process slows down takes fewer
// chunks). Which thread runs a chunk never changes what the chunk computes, so callers that write
// each item's result to its own slot get identical output for any thread count.
//
// Cost: one thread creation per extra thread per call (tens of microseconds), nothing per chunk
// beyond one atomic increment. threads == 1 runs inline in the caller.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace voxnav::detail {

/// 0 or negative: every hardware thread (at least 1); otherwise `threads`.
[[nodiscard]] inline int resolveThreads(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Calls fn(begin, end) for every chunk [begin, end) of [0, count); chunk boundaries are the
/// multiples of `chunk` whatever the thread count. The first exception thrown by fn is rethrown
/// in the caller once every thread has stopped.
template <class Fn>
void parallelChunks(std::size_t count, std::size_t chunk, int threads, Fn&& fn) {
  if (count == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (count + chunk - 1) / chunk;
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(resolveThreads(threads)), chunks);
  if (workers <= 1) {
    for (std::size_t b = 0; b < count; b += chunk) fn(b, std::min(count, b + chunk));
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&]() {
    for (;;) {
      const std::size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks || failed.load(std::memory_order_relaxed)) return;
      try {
        fn(c * chunk, std::min(count, (c + 1) * chunk));
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (std::size_t i = 1; i < workers; ++i) pool.emplace_back(work);
  } catch (const std::system_error&) {
    // No more threads to be had: the threads already started and this one do all the chunks.
  }
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

/// Calls fn(i) for every i in [0, count), one item per chunk: for a few coarse, unequal tasks
/// (rendering one picture each) where parallelChunks' fixed chunks would leave cores idle.
/// `threads` as in parallelChunks (0: every hardware thread). fn must write only to item i's own
/// slot; the first exception thrown by fn is rethrown once every thread has stopped.
template <class Fn>
void parallelFor(std::size_t count, int threads, Fn&& fn) {
  parallelChunks(count, 1, threads, [&fn](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) fn(i);
  });
}

}  // namespace voxnav::detail
