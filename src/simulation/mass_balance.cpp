// Network mass balance: stored volume against integrated net inflow.
#include "simulation/mass_balance.hpp"

#include <algorithm>
#include <cmath>

#include "util/vector_clones.hpp"

namespace surge {
namespace {

// Σ heads over a pipe's points in eight interleaved partial sums, added in a fixed order. One running
// sum is a chain of dependent additions the compiler may not reorder (no -ffast-math), and this pass
// ran at every sampled step: it was 14 % of the reference run. Eight lanes vectorise and the fixed
// order keeps the result the same on every machine and clone.
SURGE_HOT_LOOP double sumOfHeads(const double* __restrict heads, std::size_t count) {
  constexpr std::size_t kLanes = 8;
  double lanes[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= count; i += kLanes) {
    for (std::size_t lane = 0; lane < kLanes; ++lane) lanes[lane] += heads[i + lane];
  }
  for (std::size_t lane = 0; i < count; ++i, ++lane) lanes[lane] += heads[i];
  return ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
}

}  // namespace

MassBalance::MassBalance(std::vector<double> storage, const std::vector<std::unique_ptr<PipeSegment>>& segments,
                         double dt)
    : storage_(std::move(storage)), pipeInflow_(segments.size()), pipeVolume_(segments.size()), dt_(dt) {
  for (std::size_t p = 0; p < segments.size(); ++p) measurePipe(p, *segments[p], true);
  initialVolume_ = sum(pipeVolume_);
  lastInflow_ = sum(pipeInflow_);
}

double MassBalance::storedVolumeOf(std::size_t p, const PipeSegment& segment) const {
  const std::span<const double> heads = segment.heads();
  // Trapezoidal rule in x: every point at full weight, the two ends at half.
  return storage_[p] * (sumOfHeads(heads.data(), heads.size()) - 0.5 * (heads.front() + heads.back()));
}

double MassBalance::sum(const std::vector<double>& perPipe) {
  double total = 0.0;
  for (double value : perPipe) total += value;
  return total;
}

void MassBalance::afterStep(bool evaluate) {
  const double inflow = sum(pipeInflow_);
  inflowIntegral_ += 0.5 * dt_ * (lastInflow_ + inflow);
  lastInflow_ = inflow;
  if (!evaluate) return;
  const double change = sum(pipeVolume_) - initialVolume_;
  report_.largestError = std::max(report_.largestError, std::abs(change - inflowIntegral_));
  report_.largestStoredChange = std::max(report_.largestStoredChange, std::abs(change));
  report_.evaluations += 1;
}

}  // namespace surge
