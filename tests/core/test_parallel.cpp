#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include <voxnav/core/parallel.h>

using namespace voxnav;

TEST(ParallelChunks, VisitsEveryItemOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 5}) {
    std::vector<int> seen(1003, 0);
    detail::parallelChunks(seen.size(), 64, threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) ++seen[i];
    });
    for (int v : seen) ASSERT_EQ(v, 1);
  }
}

TEST(ParallelFor, FillsEachSlotInItemOrder) {
  for (int threads : {0, 1, 3}) {
    std::vector<std::size_t> out(17, 0);
    detail::parallelFor(out.size(), threads, [&](std::size_t i) { out[i] = i * i; });
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], i * i);
  }
}

TEST(ParallelFor, NoItemsCallsNothing) {
  std::atomic<int> calls{0};
  detail::parallelFor(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls.load(), 0);
}

TEST(ParallelFor, RethrowsTheExceptionOfATask) {
  EXPECT_THROW(detail::parallelFor(8, 4,
                                   [](std::size_t i) {
                                     if (i == 5) throw std::runtime_error("task 5");
                                   }),
               std::runtime_error);
}
