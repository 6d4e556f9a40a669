// Contiguous blocks of nearly equal summed weight.
#include "simulation/work_partition.hpp"

#include <cmath>

namespace surge {

std::vector<IndexRange> contiguousBlocks(const std::vector<double>& weights, int blocks) {
  double total = 0.0;
  for (double weight : weights) total += weight;
  const int count = static_cast<int>(weights.size());
  std::vector<IndexRange> ranges(static_cast<std::size_t>(blocks));
  int item = 0;
  double before = 0.0;  // summed weight of items [0, item)
  for (int b = 0; b < blocks; ++b) {
    ranges[b].begin = item;
    if (b == blocks - 1) {
      item = count;
    } else {
      // Move the border up to the item boundary closest to the ideal share (b + 1) · total / blocks.
      const double target = total * (b + 1) / blocks;
      while (item < count && std::abs(before + weights[item] - target) <= std::abs(before - target)) {
        before += weights[item++];
      }
    }
    ranges[b].end = item;
  }
  return ranges;
}

}  // namespace surge
