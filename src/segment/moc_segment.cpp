// MOC interior update and end relations.
#include "segment/moc_segment.hpp"

#include <cmath>
#include <type_traits>

#include "segment/envelope.hpp"

namespace surge {

MocSegment::MocSegment(const MocSegmentParameters& parameters, std::unique_ptr<UnsteadyFriction> unsteadyFriction,
                       double startHead, double endHead, double flow)
    : parameters_(parameters), unsteadyFriction_(std::move(unsteadyFriction)) {
  const int n = parameters.reaches;
  head_ = linearHeadProfile(startHead, endHead, n);
  flow_.assign(n + 1, flow);
  nextHead_ = head_;
  nextFlow_ = flow_;
  if (parameters.steadyFriction.kind == SteadyFrictionKind::quasi) frictionImpedance_.assign(n + 1, 0.0);
  chooseInteriorKernel();
}

EndRelation MocSegment::startRelation() const {
  // C− from point 1: H_0 = C_M + B_M Q_0, and Q_in(start node) = −Q_0.
  const double B = parameters_.impedance;
  const double q = flow_[1];
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {head_[1] - B * q + unsteadyLossAt(1), B + friction};
}

EndRelation MocSegment::endRelation() const {
  // C+ from point N−1: H_N = C_P − B_P Q_N, and Q_in(end node) = Q_N.
  const double B = parameters_.impedance;
  const int n = parameters_.reaches;
  const double q = flow_[n - 1];
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {head_[n - 1] + B * q - unsteadyLossAt(n - 1), B + friction};
}

void MocSegment::chooseInteriorKernel() {
  const bool unsteady = unsteadyFriction_ != nullptr;
  interior_ = mocInteriorKernel(parameters_.steadyFriction.kind, unsteady, false, selectedInstructionSet());
  interiorWithEnvelope_ = highest_ != nullptr && lowest_ != nullptr
                              ? mocInteriorKernel(parameters_.steadyFriction.kind, unsteady, true, selectedInstructionSet())
                              : nullptr;
}

void MocSegment::settleEnvelope() {
  if (!envelopeOwed_) return;
  updateEnvelope(parameters_.reaches - 1, head_.data() + 1, highest_ + 1, lowest_ + 1);  // points 1 … n − 1
  envelopeOwed_ = false;
}

void MocSegment::advance(const EndState& start, const EndState& end) {
  double quadratic = 0.0, linear = 0.0;
  const double* F = nullptr;
  const double* Q = flow_.data();
  parameters_.steadyFriction.visit([&](const auto& steady) {
    using Steady = std::decay_t<decltype(steady)>;
    if constexpr (std::is_same_v<Steady, FrozenSteadyFriction>) {
      quadratic = steady.quadratic, linear = steady.linear;
    } else if constexpr (std::is_same_v<Steady, QuasiSteadyFriction>) {
      // Quasi-steady λ costs a table lookup: once per point, not once per characteristic foot.
      quasiSteadyImpedance(parameters_.reaches + 1, steady.scale, steady.reynoldsPerFlow, steady.table->values(),
                           steady.table->slopes(), Q, frictionImpedance_.data());
      F = frictionImpedance_.data();
    }
  });
  // With an envelope, one step leaves the interior's extremes alone and the next folds in both levels.
  MocInteriorKernel interior = interior_;
  if (interiorWithEnvelope_) {
    if (envelopeOwed_) interior = interiorWithEnvelope_;
    envelopeOwed_ = !envelopeOwed_;
  }
  interior(parameters_.reaches, parameters_.impedance, quadratic, linear, head_.data(), Q,
           unsteadyFriction_ ? unsteadyFriction_->headLoss() : nullptr, F, nextHead_.data(), nextFlow_.data(),
           highest_, lowest_);
  const int n = parameters_.reaches;
  nextHead_[0] = start.head;
  nextFlow_[0] = -start.inflow;
  nextHead_[n] = end.head;
  nextFlow_[n] = end.inflow;
  if (highest_) {
    for (const int i : {0, n}) {
      highest_[i] = nextHead_[i] > highest_[i] ? nextHead_[i] : highest_[i];
      lowest_[i] = nextHead_[i] < lowest_[i] ? nextHead_[i] : lowest_[i];
    }
  }
  if (unsteadyFriction_) unsteadyFriction_->update(nextFlow_.data(), flow_.data());
  head_.swap(nextHead_);
  flow_.swap(nextFlow_);
}

}  // namespace surge
