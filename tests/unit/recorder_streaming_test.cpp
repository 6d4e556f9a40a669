// The recorder's streamed move of a staged group into its columns (streamStagedGroup,
// src/simulation/recorder.hpp): each column's staged rows land in its own 64-byte line, and nothing
// outside the columns asked for is touched. Whole runs through it:
// Determinism.LargeBlocksOfSeriesAreRecordedLikeSmallOnes.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "simulation/recorder.hpp"
#include "util/cache_aligned_array.hpp"

namespace surge {
namespace {

constexpr std::size_t kRows = Recorder::stagedRowsPerGroup();

// The block's columns after moving columns [begin, end) of `stage` into the group of rows starting
// at `firstRow` (a multiple of the group's rows), every other double left as `untouched`.
std::vector<double> movedColumns(const std::vector<double>& stage, std::size_t columnCount, std::size_t begin,
                                 std::size_t end, std::size_t stride, std::size_t firstRow, double untouched) {
  CacheAlignedArray block(columnCount * stride);
  std::fill(block.data(), block.data() + block.size(), untouched);
  streamStagedGroup(stage.data(), columnCount, begin, end, block.data() + firstRow, stride);
  return std::vector<double>(block.data(), block.data() + block.size());
}

TEST(RecorderStreaming, EachColumnGetsItsEightRowsAndNothingElseIsWritten) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> value(-1e3, 1e3);
  // Column counts below, at and around multiples of eight; ranges that start and end anywhere, as
  // the threads' ranges of nodes and pipes do.
  for (const std::size_t columnCount : {1u, 7u, 8u, 9u, 16u, 23u, 64u, 101u}) {
    std::vector<double> stage(kRows * columnCount);
    for (double& v : stage) v = value(random);
    const std::size_t stride = 3 * kRows;  // three lines a column, as a block of 24 rows
    for (std::size_t begin = 0; begin <= columnCount; begin += 1 + begin / 3) {
      for (std::size_t end = begin; end <= columnCount; end += 1 + (end - begin) / 2) {
        SCOPED_TRACE(std::to_string(columnCount) + " columns, [" + std::to_string(begin) + ", " + std::to_string(end) + ")");
        const double untouched = 1e9;  // outside the stage values' range
        for (const std::size_t firstRow : {std::size_t{0}, kRows, 2 * kRows}) {  // each group of the block
          const std::vector<double> moved = movedColumns(stage, columnCount, begin, end, stride, firstRow, untouched);
          for (std::size_t s = 0; s < columnCount; ++s) {
            for (std::size_t i = 0; i < stride; ++i) {
              const bool written = s >= begin && s < end && i >= firstRow && i < firstRow + kRows;
              const double expected = written ? stage[(i - firstRow) * columnCount + s] : untouched;
              ASSERT_EQ(moved[s * stride + i], expected) << "column " << s << ", row " << i << ", group from row " << firstRow;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace surge
