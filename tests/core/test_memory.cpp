#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <voxnav/core/dense_grid.h>
#include <voxnav/core/errors.h>
#include <voxnav/core/memory.h>

using namespace voxnav;

namespace {
/// Restores the default budget when a test ends, so tests stay independent.
struct LimitGuard {
  explicit LimitGuard(std::size_t bytes) { setMemoryLimit(bytes); }
  ~LimitGuard() { setMemoryLimit(0); }
};

}  // namespace

TEST(MemoryLimit, GridAboveTheLimitIsRefusedBeforeAllocating) {
  LimitGuard guard(1024 * 1024);  // 1 MiB
  // 519 x 674 x 196 floats would be 274 MB; the constructor must throw before allocating.
  const std::size_t before = peakResidentBytes();
  try {
    DenseGrid<float> g(GridGeometry({519, 674, 196}, {0, 0, 0}, 0.0455));
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_EQ(e.requestedBytes(), std::size_t{519} * 674 * 196 * 4);
    EXPECT_EQ(e.limitBytes(), 1024u * 1024u);
    EXPECT_NE(std::string(e.what()).find("274"), std::string::npos) << e.what();
  }
  // Nothing near 274 MB was touched (peak RSS grows by far less than the grid would take).
  EXPECT_LT(peakResidentBytes(), before + 64u * 1024u * 1024u);
}

TEST(MemoryLimit, GridWithinTheLimitIsAllocated) {
  // The limit bounds the whole process: what it uses already plus the grid must fit.
  LimitGuard guard(residentBytes() + 64u * 1024u * 1024u);
  DenseGrid<std::uint8_t> g(GridGeometry({200, 200, 100}, {0, 0, 0}, 0.05));
  EXPECT_EQ(g.size(), 4000000u);
}

TEST(MemoryLimit, WhatTheProcessAlreadyUsesCounts) {
  const std::vector<char> held(24u << 20, 1);  // the process holds at least 24 MiB
  const std::size_t used = residentBytes();
  ASSERT_GT(used, 24u << 20);
  // 16 MiB alone fit a limit of what is in use plus 8 MiB; with what is in use they do not.
  LimitGuard guard(used + 8u * 1024u * 1024u);
  try {
    DenseGrid<float> g(GridGeometry({256, 256, 64}, {0, 0, 0}, 0.05));  // 16 MiB
    FAIL() << "expected MemoryLimitError";
  } catch (const MemoryLimitError& e) {
    EXPECT_EQ(e.requestedBytes(), 16u * 1024u * 1024u);
    EXPECT_GE(e.inUseBytes(), used - (4u << 20));  // about what it was (allocations come and go)
    const std::string m = e.what();
    EXPECT_NE(m.find("a grid of 256 x 256 x 64 voxels of 0.05 m at (0, 0, 0) needs 16.00 MB more, and the process "
                     "already uses "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find(": over the memory limit of " + formatBytes(used + 8u * 1024u * 1024u) + " (set with --max-memory)"),
              std::string::npos)
        << m;
  }
  // Small requests (below kSmallRequestBytes) are judged against the limit alone.
  EXPECT_NO_THROW(requireMemory(kSmallRequestBytes - 1, "a small buffer"));
  EXPECT_EQ(held[1000], 1);
}

TEST(MemoryLimit, ResidentBytesFollowTheBuffersTheProcessFills) {
  const std::size_t before = residentBytes();
  std::vector<char> buffer(16u << 20, 1);  // filled: resident
  const std::size_t during = residentBytes();
  EXPECT_GE(during, before + (15u << 20)) << before << " -> " << during;
  EXPECT_GE(peakResidentBytes(), during);
  EXPECT_EQ(buffer[12345], 1);
}

TEST(MemoryLimit, OverflowingSizeIsRefused) {
  EXPECT_THROW((void)checkedBytes(~std::size_t{0} / 2, 4, "x"), MemoryLimitError);
}

TEST(MemoryLimit, ParsesSizesWithUnits) {
  EXPECT_EQ(parseByteSize("512M"), 512u * 1024 * 1024);
  EXPECT_EQ(parseByteSize("2G"), 2ull * 1024 * 1024 * 1024);
  EXPECT_EQ(parseByteSize("1.5GiB"), 1536ull * 1024 * 1024);
  EXPECT_EQ(parseByteSize("4096"), 4096u);
  EXPECT_THROW((void)parseByteSize("lots"), std::invalid_argument);
  EXPECT_THROW((void)parseByteSize("3X"), std::invalid_argument);
  EXPECT_EQ(formatBytes(1536), "1.50 KB");
}

TEST(InputError, NamesFileLineAndColumn) {
  const InputError e("a.boxes", "expected a number", 3, 14);
  EXPECT_STREQ(e.what(), "a.boxes:3:14: expected a number");
  EXPECT_STREQ(InputError("m.nrrd", "truncated").what(), "m.nrrd: truncated");
}

TEST(HugePages, TheSpanIsTheWhole2MiBPagesInsideTheRange) {
  constexpr std::uintptr_t M2 = std::uintptr_t{2} << 20;
  // A buffer from 21 MiB to 27 MiB: the whole pages [22, 24) and [24, 26) MiB.
  AddressSpan s = hugePageSpan(10 * M2 + M2 / 2, 3 * M2);
  EXPECT_EQ(s.first, 11 * M2);
  EXPECT_EQ(s.last, 13 * M2);
  // Aligned at both ends: exactly the range.
  s = hugePageSpan(4 * M2, 2 * M2);
  EXPECT_EQ(s.first, 4 * M2);
  EXPECT_EQ(s.last, 6 * M2);
  // Less than a whole page inside: none (never a page outside the buffer).
  s = hugePageSpan(4 * M2 + 1, 2 * M2 - 2);
  EXPECT_EQ(s.first, s.last);
  s = hugePageSpan(4 * M2, M2 - 1);
  EXPECT_EQ(s.first, s.last);
  // One byte more at the end of each: the page [10, 12) MiB, and [8, 10) MiB.
  s = hugePageSpan(4 * M2 + 1, 2 * M2);
  EXPECT_EQ(s.first, 5 * M2);
  EXPECT_EQ(s.last, 6 * M2);
  s = hugePageSpan(4 * M2, M2);
  EXPECT_EQ(s.first, 4 * M2);
  EXPECT_EQ(s.last, 5 * M2);
  // Near the top of the address space: none rather than a wrapped span.
  s = hugePageSpan(std::numeric_limits<std::uintptr_t>::max() - M2, 4 * M2);
  EXPECT_EQ(s.first, s.last);
  // The hint on a real buffer leaves its contents as they are.
  std::vector<float> v(3 * (M2 / sizeof(float)), 1.5f);
  adviseHugePages(v.data(), v.size() * sizeof(float));
  EXPECT_EQ(std::count(v.begin(), v.end(), 1.5f), static_cast<std::ptrdiff_t>(v.size()));
}
