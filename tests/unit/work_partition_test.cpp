// The static partition of pipes and nodes into worker blocks (src/simulation/work_partition.hpp) and
// the thread pool that runs them (src/simulation/thread_pool.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "simulation/thread_pool.hpp"
#include "simulation/work_partition.hpp"

namespace surge {
namespace {

double weightOf(const std::vector<double>& weights, IndexRange range) {
  double sum = 0.0;
  for (int i = range.begin; i < range.end; ++i) sum += weights[i];
  return sum;
}

TEST(WorkPartition, BlocksAreContiguousInOrderAndCoverEveryItem) {
  const std::vector<double> weights = {5, 1, 1, 1, 8, 2, 2, 3, 1, 1, 9};
  for (int blocks = 1; blocks <= 14; ++blocks) {
    const std::vector<IndexRange> ranges = contiguousBlocks(weights, blocks);
    ASSERT_EQ(ranges.size(), static_cast<std::size_t>(blocks));
    EXPECT_EQ(ranges.front().begin, 0);
    EXPECT_EQ(ranges.back().end, static_cast<int>(weights.size()));
    for (int b = 0; b < blocks; ++b) {
      EXPECT_LE(ranges[b].begin, ranges[b].end);
      if (b > 0) {
        EXPECT_EQ(ranges[b].begin, ranges[b - 1].end);
      }
    }
  }
}

TEST(WorkPartition, EqualWeightsSplitEvenly) {
  const std::vector<double> weights(10, 1.0);
  const std::vector<IndexRange> ranges = contiguousBlocks(weights, 2);
  EXPECT_EQ(ranges[0].end, 5);
  const std::vector<IndexRange> thirds = contiguousBlocks(std::vector<double>(9, 2.0), 3);
  for (const IndexRange& range : thirds) EXPECT_EQ(range.end - range.begin, 3);
}

TEST(WorkPartition, EachBorderIsWithinOneItemOfTheIdealShare) {
  // A heavy item at the front: the best border leaves block 0 with that item alone.
  const std::vector<double> weights = {50, 10, 10, 10, 10, 10};
  const std::vector<IndexRange> ranges = contiguousBlocks(weights, 2);
  EXPECT_EQ(ranges[0].end, 1);
  // Many small items: each block's weight is within the largest item of total / blocks.
  std::vector<double> many;
  for (int i = 0; i < 1000; ++i) many.push_back(1.0 + (i * 7) % 13);
  double total = 0.0;
  for (double w : many) total += w;
  const std::vector<IndexRange> four = contiguousBlocks(many, 4);
  for (const IndexRange& range : four) EXPECT_NEAR(weightOf(many, range), total / 4, 13.0 * 2);
}

TEST(WorkPartition, FewerItemsThanBlocksLeavesEmptyBlocks) {
  const std::vector<IndexRange> ranges = contiguousBlocks({1.0, 1.0}, 4);
  int covered = 0;
  for (const IndexRange& range : ranges) covered += range.end - range.begin;
  EXPECT_EQ(covered, 2);
  EXPECT_EQ(contiguousBlocks({}, 3).back().end, 0);
}

// Every worker runs each task once, and a barrier inside the task separates its stages: no worker
// reads the second stage's input before every worker has written it.
struct StageCheck {
  ThreadPool* pool = nullptr;
  std::vector<int> written;
  std::vector<int> sums;
  std::atomic<int> runs{0};
};

TEST(ThreadPool, RunsEveryWorkerOnceAndBarriersSeparateStages) {
  for (int workers : {1, 2, 3, 5}) {
    ThreadPool pool(workers);
    ASSERT_EQ(pool.workers(), workers);
    StageCheck check;
    check.pool = &pool;
    check.written.assign(workers, 0);
    check.sums.assign(workers, 0);
    for (int round = 1; round <= 200; ++round) {
      pool.run(
          [](void* context, int worker) noexcept {
            StageCheck& c = *static_cast<StageCheck*>(context);
            c.runs.fetch_add(1);
            c.written[worker] += 1;
            c.pool->barrier();
            int sum = 0;
            for (int value : c.written) sum += value;
            c.sums[worker] = sum;
          },
          &check);
      for (int w = 0; w < workers; ++w) ASSERT_EQ(check.sums[w], workers * round) << "worker " << w;
    }
    EXPECT_EQ(check.runs.load(), 200 * workers);
  }
}

}  // namespace
}  // namespace surge
