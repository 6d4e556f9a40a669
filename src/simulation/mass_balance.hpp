// Mass balance of the whole network during a run (docs/theory.md §Verification): nodes store no
// water, so the network balance is the sum over pipes of
//   e_p(t) = [V_p(t) − V_p(0)] − ∫_0^t (Q_start − Q_end) dt,   V_p = ∫ (g A / c²) H dx,
// the stored (compressed) volume of the elastic model. The inflow integral uses the trapezoidal rule
// in time at every step; V (trapezoidal in x) every 16 steps and at the last, whatever the sampling
// of the series (simulation.cpp). The scheme is not
// written in conservative form, so e is a discretisation error, reported rather than assumed zero.
#pragma once

#include <memory>
#include <vector>

#include "segment/pipe_segment.hpp"
#include "surge/simulation.hpp"

namespace surge {

class MassBalance {
 public:
  // `storage[p]` = g A_p / c_p² · Δx_p (m² per m of head per reach) for each pipe.
  MassBalance(std::vector<double> storage, const std::vector<std::unique_ptr<PipeSegment>>& segments, double dt);
  // After each step, per pipe, on the thread that advanced it (its data is in that core's cache):
  // its net inflow and, when `evaluate`, its stored volume. Writes only pipe p's entries.
  void measurePipe(std::size_t p, const PipeSegment& segment, bool evaluate) {
    pipeInflow_[p] = segment.startFlow() - segment.endFlow();
    if (evaluate) pipeVolume_[p] = storedVolumeOf(p, segment);
  }
  // The same after a step, with the end flows from the node solves that set them (EndState
  // 2·p and 2·p + 1: every segment's start flow is −inflow and its end flow inflow, bit for bit,
  // and pre-smoothing leaves the ends alone), so that the inflow costs no call into the segment.
  void measurePipeAfterStep(std::size_t p, const EndState* endStates, const PipeSegment& segment, bool evaluate) {
    pipeInflow_[p] = -endStates[2 * p].inflow - endStates[2 * p + 1].inflow;
    if (evaluate) pipeVolume_[p] = storedVolumeOf(p, segment);
  }
  // After every step, once every pipe is measured: sums the pipes in pipe order (so the totals do
  // not depend on which thread measured which pipe), accumulates the inflow and, when `evaluate`,
  // compares the stored volume.
  void afterStep(bool evaluate);
  const MassBalanceReport& report() const { return report_; }

 private:
  double storedVolumeOf(std::size_t p, const PipeSegment& segment) const;
  static double sum(const std::vector<double>& perPipe);

  std::vector<double> storage_;
  std::vector<double> pipeInflow_, pipeVolume_;  // m³/s and m³, [pipe], of the last measurement
  double dt_, initialVolume_ = 0.0, inflowIntegral_ = 0.0, lastInflow_ = 0.0;
  MassBalanceReport report_;
};

}  // namespace surge
