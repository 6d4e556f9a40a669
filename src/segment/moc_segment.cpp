// MOC interior update and end relations.
#include "segment/moc_segment.hpp"

#include "util/vector_clones.hpp"

#include <cmath>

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

namespace {

// The interior points of one step. `kind`: 0 no steady friction, 1 frozen law F = R|Q| + R_lin
// inline, 2 friction impedance per point precomputed in F. A free function so that it can be
// compiled per instruction set (SURGE_HOT_LOOP); one instance per friction variant, no branch inside.
template <int kSteadyKind, bool kUnsteady, bool kEnvelope>
SURGE_HOT_LOOP void mocInterior(int n, double B, double quadratic, double linear, const double* __restrict H,
                                const double* __restrict Q, const double* __restrict J, const double* __restrict F,
                                double* __restrict Hn, double* __restrict Qn, double* __restrict highest,
                                double* __restrict lowest) {
  for (int i = 1; i < n; ++i) {
    double Cp = H[i - 1] + B * Q[i - 1];
    double Cm = H[i + 1] - B * Q[i + 1];
    if constexpr (kUnsteady) {
      Cp -= J[i - 1];
      Cm += J[i + 1];
    }
    double head;
    if constexpr (kSteadyKind == 0) {
      Qn[i] = (Cp - Cm) * (0.5 / B);
      head = 0.5 * (Cp + Cm);
    } else {
      const double Bp = B + (kSteadyKind == 1 ? quadratic * std::abs(Q[i - 1]) + linear : F[i - 1]);
      const double Bm = B + (kSteadyKind == 1 ? quadratic * std::abs(Q[i + 1]) + linear : F[i + 1]);
      const double q = (Cp - Cm) / (Bp + Bm);
      Qn[i] = q;
      head = Cp - Bp * q;
    }
    Hn[i] = head;
    if constexpr (kEnvelope) {
      highest[i] = head > highest[i] ? head : highest[i];
      lowest[i] = head < lowest[i] ? head : lowest[i];
    }
  }
}

}  // namespace

template <class Steady, bool kUnsteady, bool kEnvelope>
void MocSegment::advanceInterior(const Steady& steady) {
  const int n = parameters_.reaches;
  const double B = parameters_.impedance;
  const double* Q = flow_.data();
  const double* J = kUnsteady ? unsteadyFriction_->headLoss() : nullptr;
  if constexpr (std::is_same_v<Steady, NoSteadyFriction>) {
    mocInterior<0, kUnsteady, kEnvelope>(n, B, 0.0, 0.0, head_.data(), Q, J, nullptr, nextHead_.data(), nextFlow_.data(),
                                         highest_, lowest_);
  } else if constexpr (std::is_same_v<Steady, FrozenSteadyFriction>) {
    mocInterior<1, kUnsteady, kEnvelope>(n, B, steady.quadratic, steady.linear, head_.data(), Q, J, nullptr,
                                         nextHead_.data(), nextFlow_.data(), highest_, lowest_);
  } else {
    // Quasi-steady λ costs a table lookup: once per point, not once per characteristic foot.
    double* F = frictionImpedance_.data();
    quasiSteadyImpedance(n + 1, steady.scale, steady.reynoldsPerFlow, steady.table->values(), steady.table->slopes(), Q, F);
    mocInterior<2, kUnsteady, kEnvelope>(n, B, 0.0, 0.0, head_.data(), Q, J, F, nextHead_.data(), nextFlow_.data(),
                                         highest_, lowest_);
  }
}

void MocSegment::advance(const EndState& start, const EndState& end) {
  parameters_.steadyFriction.visit([this](const auto& steady) {
    using Steady = std::decay_t<decltype(steady)>;
    if (unsteadyFriction_) {
      highest_ ? advanceInterior<Steady, true, true>(steady) : advanceInterior<Steady, true, false>(steady);
    } else {
      highest_ ? advanceInterior<Steady, false, true>(steady) : advanceInterior<Steady, false, false>(steady);
    }
  });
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
