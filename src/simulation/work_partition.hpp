// Static partition of pipes or nodes into contiguous blocks of nearly equal work, one block per
// worker thread (docs/performance.md §Threads). Static, so that a given item is always computed by
// the same code in the same order whatever the timing; contiguous, so that blocks share cache lines
// only at their borders.
#pragma once

#include <vector>

namespace surge {

struct IndexRange {
  int begin = 0, end = 0;  // [begin, end)
};

// Splits items 0 … weights.size() − 1 into `blocks` contiguous ranges, in order, whose summed weights
// are as close as whole items allow to an equal share each; some ranges are empty when there are
// fewer items than blocks. Weights are ≥ 0.
std::vector<IndexRange> contiguousBlocks(const std::vector<double>& weights, int blocks);

}  // namespace surge
