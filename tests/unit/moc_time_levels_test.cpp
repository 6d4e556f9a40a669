// A MOC segment keeps its two time levels (heads, flows, new heads, new flows) as four rows of one
// cache-aligned block (mocTimeLevelLayout): in a long pipe each row's point 1, where the
// interior kernel's vector stores start, on a cache line, and no two rows close modulo 4 KB, where
// the kernel's loads of one level would wait on its stores to the other (4K aliasing); a short
// pipe's rows packed (docs/performance.md §A third machine).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>

#include "segment/moc_segment.hpp"

namespace surge {
namespace {

constexpr std::size_t kPageBytes = 4096;

// How close rows `rows` strides apart come modulo 4 KB, in bytes.
std::size_t nearnessModuloPage(std::size_t stride, std::size_t rows) {
  const std::size_t offset = rows * stride * sizeof(double) % kPageBytes;
  return std::min(offset, kPageBytes - offset);
}

TEST(MocTimeLevels, RowsAreWholeLinesApartAndNeverWithin512BytesModulo4KB) {
  // The rig's 762 points: 97 lines (776 doubles) put rows two apart 128 bytes from each other
  // modulo 4 KB, and 98 and 99 lines 256 and 384 bytes; 100 lines is the first at 512.
  EXPECT_EQ(mocTimeLevelLayout(762).stride, 800u);
  EXPECT_EQ(mocTimeLevelLayout(762).firstRow, kDoublesPerCacheLine - 1);  // point 1 on a line
  // Short rows are packed, an even number of doubles apart (a large network's 10–20-reach pipes).
  EXPECT_EQ(mocTimeLevelLayout(16).stride, 16u);
  EXPECT_EQ(mocTimeLevelLayout(16).firstRow, 0u);
  EXPECT_EQ(mocTimeLevelLayout(21).stride, 22u);
  EXPECT_EQ(mocTimeLevelLayout(kPackedRowsBelowPoints - 1).stride, kPackedRowsBelowPoints);
  for (std::size_t points = 2; points <= 20000; ++points) {
    const std::size_t stride = mocTimeLevelLayout(points).stride;
    if (points < kPackedRowsBelowPoints) {
      ASSERT_EQ(stride % 2, 0u) << points;
      ASSERT_GE(stride, points) << points;
      ASSERT_LE(stride, points + 1) << points;
    } else {
      ASSERT_EQ(stride % kDoublesPerCacheLine, 0u) << points;
      ASSERT_GE(stride, points + kDoublesPerCacheLine - 1) << points;  // room for the shift that aligns point 1
      ASSERT_LE(stride, roundUpToCacheLines(points + kDoublesPerCacheLine - 1) + 16 * kDoublesPerCacheLine) << points;
    }
    const std::size_t nearest = std::min<std::size_t>(512, points * sizeof(double));
    for (std::size_t rows = 1; rows <= 3; ++rows) {
      ASSERT_GE(nearnessModuloPage(stride, rows), nearest) << points << " points, rows " << rows << " apart";
    }
  }
}

TEST(MocTimeLevels, ShortRowsArePackedOneAfterTheOther) {
  MocSegmentParameters parameters;
  parameters.reaches = 15;
  parameters.impedance = 4.0e6;
  MocSegment segment(parameters, nullptr, 46.0, 45.0, 1.0e-4);
  EXPECT_EQ(segment.flows().data() - segment.heads().data(), 16);
  segment.advance({46.0, -1.0e-4}, {45.0, 1.0e-4});
  EXPECT_EQ(segment.flows().data() - segment.heads().data(), 16);
  EXPECT_EQ(segment.heads().size(), 16u);
}

bool startsALine(const double* value) { return reinterpret_cast<std::uintptr_t>(value) % kCacheLineBytes == 0; }

TEST(MocTimeLevels, PointOneOfEveryLevelStartsACacheLineBeforeAndAfterASwap) {
  MocSegmentParameters parameters;
  parameters.reaches = 761;
  parameters.impedance = 4.0e6;
  MocSegment segment(parameters, nullptr, 46.0, 45.0, 1.0e-4);
  const std::size_t stride = mocTimeLevelLayout(762).stride;
  const double* before = segment.heads().data();
  for (int step = 0; step < 2; ++step) {
    ASSERT_EQ(segment.heads().size(), 762u);
    ASSERT_EQ(segment.flows().size(), 762u);
    EXPECT_TRUE(startsALine(segment.heads().data() + 1)) << step;
    EXPECT_TRUE(startsALine(segment.flows().data() + 1)) << step;
    segment.advance({46.0, -1.0e-4}, {45.0, 1.0e-4});
  }
  // The new level is the row two strides from the old one; two steps bring the first back.
  EXPECT_EQ(segment.heads().data(), before);
  segment.advance({46.0, -1.0e-4}, {45.0, 1.0e-4});
  EXPECT_EQ(segment.heads().data(), before + 2 * stride);
  EXPECT_EQ(segment.flows().data(), before + 3 * stride);
}

}  // namespace
}  // namespace surge
