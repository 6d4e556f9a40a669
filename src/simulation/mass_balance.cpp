// Network mass balance: stored volume against integrated net inflow.
#include "simulation/mass_balance.hpp"

#include <algorithm>
#include <cmath>

namespace surge {

MassBalance::MassBalance(std::vector<double> storage, const std::vector<std::unique_ptr<PipeSegment>>& segments,
                         double dt)
    : storage_(std::move(storage)), pipeInflow_(segments.size()), pipeVolume_(segments.size()), dt_(dt) {
  for (std::size_t p = 0; p < segments.size(); ++p) measurePipe(p, *segments[p], true);
  initialVolume_ = sum(pipeVolume_);
  lastInflow_ = sum(pipeInflow_);
}

double MassBalance::storedVolumeOf(std::size_t p, const PipeSegment& segment) const {
  const std::vector<double>& heads = segment.heads();
  double sum = 0.5 * (heads.front() + heads.back());
  for (std::size_t i = 1; i + 1 < heads.size(); ++i) sum += heads[i];
  return storage_[p] * sum;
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
