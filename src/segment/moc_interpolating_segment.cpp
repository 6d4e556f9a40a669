// Space-line-interpolated MOC interior update and end relations (moc_interpolating_segment.hpp).
#include "segment/moc_interpolating_segment.hpp"

#include <cmath>

#include "segment/moc_segment.hpp"
#include "util/vector_clones.hpp"

namespace surge {

MocInterpolatingSegment::MocInterpolatingSegment(const MocInterpolatingParameters& parameters, double startHead,
                                                 double endHead, double flow)
    : parameters_(parameters) {
  const int n = parameters.reaches;
  head_ = linearHeadProfile(startHead, endHead, n);
  flow_.assign(n + 1, flow);
  nextHead_ = head_;
  nextFlow_ = flow_;
  if (parameters.steadyFriction.kind == SteadyFrictionKind::quasi) frictionImpedance_.assign(n + 1, 0.0);
}

// The characteristic reaching end point `endPoint` at the new level leaves its foot between
// `endPoint` and `neighbour`. Start: C−, H_0 = (H_S − B Q_S) + (B + F_S) Q_0 with Q_in = −Q_0 (sign −1);
// end: C+, H_N = (H_R + B Q_R) − (B + F_R) Q_N with Q_in = Q_N (sign +1). So C = H_foot + sign·B·Q_foot.
EndRelation MocInterpolatingSegment::relationFromFoot(int endPoint, int neighbour, double sign) const {
  const double B = parameters_.impedance;
  const double h = footValue(head_, endPoint, neighbour);
  const double q = footValue(flow_, endPoint, neighbour);
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {h + sign * B * q, B + friction};
}

EndRelation MocInterpolatingSegment::startRelation() const { return relationFromFoot(0, 1, -1.0); }
EndRelation MocInterpolatingSegment::endRelation() const {
  return relationFromFoot(parameters_.reaches, parameters_.reaches - 1, 1.0);
}

namespace {

// The interior points of one step: kSteadyKind 0 no steady friction, 1 frozen law F = R|Q| + R_lin at
// the interpolated foot flow, 2 precomputed F per point interpolated to the foot. One compiled
// instance per friction variant, no branch inside, vector clones by SURGE_HOT_LOOP.
template <int kSteadyKind>
SURGE_HOT_LOOP void mocInterpolatedInterior(int n, double B, double courant, double quadratic, double linear,
                                            const double* __restrict H, const double* __restrict Q,
                                            const double* __restrict F, double* __restrict Hn, double* __restrict Qn) {
  for (int i = 1; i < n; ++i) {
    const double Hr = H[i] + courant * (H[i - 1] - H[i]);
    const double Qr = Q[i] + courant * (Q[i - 1] - Q[i]);
    const double Hs = H[i] + courant * (H[i + 1] - H[i]);
    const double Qs = Q[i] + courant * (Q[i + 1] - Q[i]);
    const double Cp = Hr + B * Qr;
    const double Cm = Hs - B * Qs;
    if constexpr (kSteadyKind == 0) {
      Qn[i] = (Cp - Cm) * (0.5 / B);
      Hn[i] = 0.5 * (Cp + Cm);
    } else {
      const double Fr = kSteadyKind == 1 ? quadratic * std::abs(Qr) + linear : F[i] + courant * (F[i - 1] - F[i]);
      const double Fs = kSteadyKind == 1 ? quadratic * std::abs(Qs) + linear : F[i] + courant * (F[i + 1] - F[i]);
      const double q = (Cp - Cm) / (2.0 * B + Fr + Fs);
      Qn[i] = q;
      Hn[i] = Cp - (B + Fr) * q;
    }
  }
}

}  // namespace

void MocInterpolatingSegment::advance(const EndState& start, const EndState& end) {
  const int n = parameters_.reaches;
  const double B = parameters_.impedance, courant = parameters_.courant;
  const double *H = head_.data(), *Q = flow_.data();
  double *Hn = nextHead_.data(), *Qn = nextFlow_.data();
  switch (parameters_.steadyFriction.kind) {
    case SteadyFrictionKind::none: mocInterpolatedInterior<0>(n, B, courant, 0.0, 0.0, H, Q, nullptr, Hn, Qn); break;
    case SteadyFrictionKind::frozen: {
      const FrozenSteadyFriction& frozen = parameters_.steadyFriction.frozen;
      mocInterpolatedInterior<1>(n, B, courant, frozen.quadratic, frozen.linear, H, Q, nullptr, Hn, Qn);
      break;
    }
    case SteadyFrictionKind::quasi: {
      const QuasiSteadyFriction& quasi = parameters_.steadyFriction.quasi;
      double* F = frictionImpedance_.data();
      quasiSteadyImpedance(n + 1, quasi.scale, quasi.reynoldsPerFlow, quasi.table->pairs(), Q, F);
      mocInterpolatedInterior<2>(n, B, courant, 0.0, 0.0, H, Q, F, Hn, Qn);
      break;
    }
  }
  nextHead_[0] = start.head;
  nextFlow_[0] = -start.inflow;
  nextHead_[n] = end.head;
  nextFlow_[n] = end.inflow;
  head_.swap(nextHead_);
  flow_.swap(nextFlow_);
}

}  // namespace surge
