// CSPM interior stages, integrators and characteristic end relations (docs/sph.md).
#include "segment/sph_segment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "segment/envelope.hpp"
#include "segment/sph_momentum_interior.hpp"
#include "util/vector_clones.hpp"

namespace surge {

namespace {

// Relative slack when checking B = c/(gA) and Cr ≤ 1: both come from the same doubles upstream, so
// only round-off separates a valid input from the bound.
constexpr double kConsistencySlack = 1e-9;

// The half-width the hot loops are compiled for: ψ = 1.4 (the default) gives K = 2. Any other ψ runs
// the same loops with K read at run time.
constexpr int kDefaultHalfWidth = 2;

}  // namespace

SphSegment::SphSegment(const SphSegmentParameters& parameters, std::unique_ptr<UnsteadyFriction> unsteadyFriction,
                       double startHead, double endHead, double flow)
    : parameters_(parameters),
      unsteadyFriction_(std::move(unsteadyFriction)),
      stencils_(parameters.reaches, parameters.dx, parameters.settings.smoothingRatio) {
  const SphSegmentParameters& p = parameters;
  if (!(p.dt > 0.0 && p.waveSpeed > 0.0 && p.area > 0.0 && p.gravity > 0.0)) {
    throw std::invalid_argument("SPH segment: time step, wave speed, area and gravity must be positive");
  }
  const double impedance = p.waveSpeed / (p.gravity * p.area);
  if (std::abs(p.impedance - impedance) > kConsistencySlack * impedance) {
    throw std::invalid_argument("SPH segment: impedance B differs from c/(gA)");
  }
  courant_ = p.waveSpeed * p.dt / p.dx;
  // The end relations take their characteristic's foot between the end particle and its neighbour.
  if (courant_ > 1.0 + kConsistencySlack) {
    throw std::invalid_argument("SPH segment: Courant number cΔt/Δx = " + std::to_string(courant_) +
                                " exceeds 1 (the end characteristics would leave the first reach)");
  }
  if (auto problem = sphStabilityProblem(p.settings, courant_); problem && !p.settings.force) {
    throw std::invalid_argument("SPH segment: " + *problem);
  }
  const double gA = p.gravity * p.area;
  headRate_ = p.dt * p.waveSpeed * p.waveSpeed / gA;
  momentumRate_ = p.dt * gA;
  frictionFactor_ = p.dt * gA / p.dx;
  unsteadyRate_ = p.dt * gA / p.dx;
  const int K = stencils_.halfWidth();
  const double h = p.settings.smoothingRatio * p.dx;
  viscosityLinear_.assign(K + 1, 0.0);
  viscosityQuadratic_.assign(K + 1, 0.0);
  for (int k = 1; k <= K; ++k) {
    viscosityLinear_[k] = p.dt * p.settings.alpha * p.waveSpeed * stencils_.pairViscosity(k);
    viscosityQuadratic_[k] = p.dt * p.settings.beta * h * stencils_.pairViscosity(k) / (k * p.dx * p.area);
  }
  const int n = p.reaches;
  head_ = linearHeadProfile(startHead, endHead, n);
  flow_.assign(n + 1, flow);
  nextHead_ = head_;
  nextFlow_ = flow_;
  if (p.settings.integrator == SphIntegrator::ssp_rk3) {
    stageHead_ = stage2Head_ = head_;
    stageFlow_ = stage2Flow_ = flow_;
  }
  if (p.steadyFriction.kind == SteadyFrictionKind::quasi) stageImpedance_.assign(n + 1, 0.0);
  convolution_ = dynamic_cast<ConvolutionFriction*>(unsteadyFriction_.get());
  inStretches_ = p.stretches && p.settings.integrator == SphIntegrator::symplectic_euler && K == kDefaultHalfWidth &&
                 n - 1 > kStretchPoints && convolution_ != nullptr;
  // The interior momentum loop of each kind of stage, chosen once, and its constants
  // (segment/sph_momentum_interior.hpp; the stage sets a and b).
  if (K == kDefaultHalfWidth) {
    const double* w = stencils_.gradientRow(K);
    SphMomentumCoefficients& c = interiorCoefficients_;
    c.w1 = w[K + 1];
    c.w2 = w[K + 2];
    c.linear1 = viscosityLinear_[1];
    c.linear2 = viscosityLinear_[2];
    c.quadratic1 = viscosityQuadratic_[1];
    c.quadratic2 = viscosityQuadratic_[2];
    c.momentumRate = momentumRate_;
    c.unsteadyRate = unsteadyRate_;
    c.frictionFactor = frictionFactor_;
    c.frictionQuadratic = p.steadyFriction.frozen.quadratic;  // used by the frozen law only
    c.frictionLinear = p.steadyFriction.frozen.linear;
  }
  const bool unsteady = unsteadyFriction_ != nullptr, quadratic = p.settings.beta != 0.0;
  const InstructionSet set = widestInstructionSet();
  plainInterior_ = sphMomentumInterior(p.steadyFriction.kind, unsteady, true, quadratic, set);
  blendedInterior_ = sphMomentumInterior(p.steadyFriction.kind, unsteady, false, quadratic, set);
}

// Ends (docs/sph.md §Ends): the characteristic arriving at an end particle at the new level starts
// at distance cΔt = CrΔx inside the pipe, between the end particle and its neighbour; H, Q and the
// unsteady loss are interpolated linearly there and friction acts over the length CrΔx. At Cr = 1
// these are exactly MocSegment's relations.
EndRelation SphSegment::startRelation() const {
  // C−: H_0 = (H_R − B Q_R + Cr ΔxJ_u,R) + (B + Cr F(Q_R)) Q_0, and Q_in(start node) = −Q_0.
  const double B = parameters_.impedance, cr = courant_;
  const double H = head_[0] + cr * (head_[1] - head_[0]);
  const double q = flow_[0] + cr * (flow_[1] - flow_[0]);
  const double loss = unsteadyLossAt(0) + cr * (unsteadyLossAt(1) - unsteadyLossAt(0));
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {H - B * q + cr * loss, B + cr * friction};
}

EndRelation SphSegment::endRelation() const {
  // C+: H_N = (H_S + B Q_S − Cr ΔxJ_u,S) − (B + Cr F(Q_S)) Q_N, and Q_in(end node) = Q_N.
  const double B = parameters_.impedance, cr = courant_;
  const int n = parameters_.reaches;
  const double H = head_[n] + cr * (head_[n - 1] - head_[n]);
  const double q = flow_[n] + cr * (flow_[n - 1] - flow_[n]);
  const double loss = unsteadyLossAt(n) + cr * (unsteadyLossAt(n - 1) - unsteadyLossAt(n));
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {H + B * q - cr * loss, B + cr * friction};
}

// kHalfWidth > 0: K fixed at compile time; kBoundary: neighbours may fall outside 0..N (the K − 1
// particles next to each end), so each is checked; the interior never checks.
// Quasi-steady friction with its impedance computed for every particle before the stage
// (quasiSteadyImpedance, once per stage): the lookup inside the momentum loop kept it scalar.
struct PointImpedance {
  const double* values;
};
template <class Steady>
inline double impedanceAt(const Steady& steady, const double* Q, int i) {
  return steady.impedance(Q[i]);
}
inline double impedanceAt(const PointImpedance& steady, const double*, int i) { return steady.values[i]; }

template <class Steady, bool kUnsteady, int kHalfWidth, bool kBoundary>
SURGE_HOT_LOOP static void momentumKernel(const Steady& steady, int first, int last, int halfWidth, const double* gradientRow,
                           const double* viscosityLinear, const double* viscosityQuadratic, int reaches,
                           double momentumRate, double unsteadyRate, double frictionFactor, const double* J,
                           const double* __restrict H, const double* __restrict Q, const double* __restrict base,
                           double a, double b, double* __restrict out) {
  const int K = kHalfWidth > 0 ? kHalfWidth : halfWidth;
  // Local copies of the weights: the compiler then keeps them in registers (no aliasing with out).
  constexpr int kMaxWidth = kHalfWidth > 0 ? 2 * kHalfWidth + 1 : 1;
  double fixedRow[kMaxWidth], fixedLinear[kMaxWidth], fixedQuadratic[kMaxWidth];
  if constexpr (kHalfWidth > 0) {
    for (int m = 0; m < kMaxWidth; ++m) fixedRow[m] = gradientRow[m];
    for (int k = 1; k <= kHalfWidth; ++k) {
      fixedLinear[k] = viscosityLinear[k];
      fixedQuadratic[k] = viscosityQuadratic[k];
    }
  }
  const double* row = kHalfWidth > 0 ? fixedRow : gradientRow;
  const double* linear = kHalfWidth > 0 ? fixedLinear : viscosityLinear;
  const double* quadratic = kHalfWidth > 0 ? fixedQuadratic : viscosityQuadratic;
  for (int i = first; i <= last; ++i) {
    double gradient = 0.0;
    for (int m = 0; m < 2 * K + 1; ++m) {
      const int j = i - K + m;
      if (!kBoundary || (j >= 0 && j <= reaches)) gradient += row[m] * H[j];
    }
    double viscous = 0.0;
    for (int k = 1; k <= K; ++k) {
      if (!kBoundary || i - k >= 0) viscous += sphPairViscousFlux(Q[i - k], Q[i], linear[k], quadratic[k]);
      if (!kBoundary || i + k <= reaches) viscous -= sphPairViscousFlux(Q[i], Q[i + k], linear[k], quadratic[k]);
    }
    double explicitFlow = Q[i] - momentumRate * gradient + viscous;
    if constexpr (kUnsteady) explicitFlow -= unsteadyRate * J[i];
    double next = explicitFlow;
    if constexpr (!std::is_same_v<Steady, NoSteadyFriction>) next /= 1.0 + frictionFactor * impedanceAt(steady, Q, i);
    out[i] = a * base[i] + b * next;
  }
}

// With kEnvelope (the step's last stage, every other step): the old level's head (base[i], or
// Hs[i] in a plain stage, which starts from it) and then the new one folded into the running
// extremes while the new head is in a register, as the MOC kernel does (`h > x ? h : x`, so the
// same bits as one update per step).
template <bool kPlain, bool kEnvelope>
SURGE_HOT_LOOP static void continuityInterior(int first, int last, double w1, double w2, double headRate,
                                              const double* __restrict Hs, const double* __restrict Q,
                                              const double* __restrict base, double a, double b,
                                              double* __restrict out, double* __restrict highest,
                                              double* __restrict lowest) {
  for (int i = first; i <= last; ++i) {
    const double gradient = w1 * (Q[i + 1] - Q[i - 1]) + w2 * (Q[i + 2] - Q[i - 2]);
    double head;
    if constexpr (kPlain) {
      head = Hs[i] - headRate * gradient;
    } else {
      head = a * base[i] + b * (Hs[i] - headRate * gradient);
    }
    out[i] = head;
    // A plain last stage starts from the old level as Hs, a blended one as base.
    if constexpr (kEnvelope) foldTwoLevels(kPlain ? Hs[i] : base[i], head, highest[i], lowest[i]);
  }
}

// One continuityInterior for the stage's kind and whether it folds the envelope.
static void continuityInteriorOf(int first, int last, double w1, double w2, double headRate, const double* Hs,
                                 const double* Q, const double* base, double a, double b, double* out,
                                 double* highest, double* lowest) {
  const bool plain = a == 0.0 && b == 1.0, envelope = highest != nullptr;
  if (plain) {
    if (envelope) return continuityInterior<true, true>(first, last, w1, w2, headRate, Hs, Q, base, a, b, out, highest, lowest);
    return continuityInterior<true, false>(first, last, w1, w2, headRate, Hs, Q, base, a, b, out, nullptr, nullptr);
  }
  if (envelope) return continuityInterior<false, true>(first, last, w1, w2, headRate, Hs, Q, base, a, b, out, highest, lowest);
  continuityInterior<false, false>(first, last, w1, w2, headRate, Hs, Q, base, a, b, out, nullptr, nullptr);
}

void SphSegment::stageImpedancesOf(const QuasiSteadyFriction& steady, const double* Q, int begin, int end) const {
  quasiSteadyImpedance(end - begin, steady.scale, steady.reynoldsPerFlow, steady.table->pairs(),
                       Q + begin, stageImpedance_.data() + begin);
}

template <class Steady, bool kUnsteady>
void SphSegment::momentumStage(const Steady& steady, const double* H, const double* Q, const double* base, double a,
                               double b, double* out) const {
  if constexpr (std::is_same_v<Steady, QuasiSteadyFriction>) {
    stageImpedancesOf(steady, Q, 0, parameters_.reaches + 1);
    return momentumStage<PointImpedance, kUnsteady>(PointImpedance{stageImpedance_.data()}, H, Q, base, a, b, out);
  }
  const int n = parameters_.reaches, K = stencils_.halfWidth();
  const double* J = kUnsteady ? unsteadyFriction_->headLoss() : nullptr;
  const double* vl = viscosityLinear_.data();
  const double* vq = viscosityQuadratic_.data();
  // Particles next to the ends: their own (one-sided) rows, neighbours checked against the ends.
  for (int i = 1; i < K; ++i) {
    momentumKernel<Steady, kUnsteady, 0, true>(steady, i, i, K, stencils_.gradientRow(i), vl, vq, n, momentumRate_,
                                         unsteadyRate_, frictionFactor_, J, H, Q, base, a, b, out);
  }
  for (int i = n - K + 1; i < n; ++i) {
    momentumKernel<Steady, kUnsteady, 0, true>(steady, i, i, K, stencils_.gradientRow(i), vl, vq, n, momentumRate_,
                                         unsteadyRate_, frictionFactor_, J, H, Q, base, a, b, out);
  }
  // Interior: one fixed stencil, every neighbour in range. The CSPM interior gradient row is
  // antisymmetric (w_{−k} = −w_k, centre weight Σ of the others, zero in exact arithmetic), so
  // Σ_m w_m f_{i−K+m} = w_1 (f_{i+1} − f_{i−1}) + w_2 (f_{i+2} − f_{i−2}): two products, not five.
  if (K == kDefaultHalfWidth) {
    SphMomentumCoefficients c = interiorCoefficients_;
    c.a = a;
    c.b = b;
    const double* F = nullptr;
    if constexpr (std::is_same_v<Steady, PointImpedance>) F = steady.values;
    const bool plain = a == 0.0 && b == 1.0;
    (plain ? plainInterior_ : blendedInterior_)(c, K, n - K, J, F, H, Q, base, out);
  } else {
    momentumKernel<Steady, kUnsteady, 0, false>(steady, K, n - K, K, stencils_.gradientRow(K), vl, vq, n, momentumRate_,
                                         unsteadyRate_, frictionFactor_, J, H, Q, base, a, b, out);
  }
}

template <int kHalfWidth, bool kBoundary>
SURGE_HOT_LOOP static void continuityKernel(int first, int last, int halfWidth, const double* gradientRow, int reaches,
                             double headRate, const double* __restrict Hs, const double* __restrict Q,
                             const double* __restrict base, double a, double b, double* __restrict out) {
  const int K = kHalfWidth > 0 ? kHalfWidth : halfWidth;
  constexpr int kMaxWidth = kHalfWidth > 0 ? 2 * kHalfWidth + 1 : 1;
  double fixedRow[kMaxWidth];
  if constexpr (kHalfWidth > 0) {
    for (int m = 0; m < kMaxWidth; ++m) fixedRow[m] = gradientRow[m];
  }
  const double* row = kHalfWidth > 0 ? fixedRow : gradientRow;
  for (int i = first; i <= last; ++i) {
    double gradient = 0.0;
    for (int m = 0; m < 2 * K + 1; ++m) {
      const int j = i - K + m;
      if (!kBoundary || (j >= 0 && j <= reaches)) gradient += row[m] * Q[j];
    }
    out[i] = a * base[i] + b * (Hs[i] - headRate * gradient);
  }
}

void SphSegment::continuityStage(const double* Hs, const double* Q, const double* base, double a, double b,
                                 double* out, double* highest, double* lowest) const {
  const int n = parameters_.reaches, K = stencils_.halfWidth();
  for (int i = 1; i < K; ++i) continuityKernel<0, true>(i, i, K, stencils_.gradientRow(i), n, headRate_, Hs, Q, base, a, b, out);
  for (int i = n - K + 1; i < n; ++i) {
    continuityKernel<0, true>(i, i, K, stencils_.gradientRow(i), n, headRate_, Hs, Q, base, a, b, out);
  }
  if (K == kDefaultHalfWidth) {
    const double* w = stencils_.gradientRow(K);
    continuityInteriorOf(K, n - K, w[K + 1], w[K + 2], headRate_, Hs, Q, base, a, b, out, highest, lowest);
  } else {
    continuityKernel<0, false>(K, n - K, K, stencils_.gradientRow(K), n, headRate_, Hs, Q, base, a, b, out);
  }
}

template <class Steady, bool kUnsteady>
void SphSegment::step(const Steady& steady, const EndState& start, const EndState& end, double* highest,
                      double* lowest) {
  const int n = parameters_.reaches;
  const double startFlow = -start.inflow, endFlow = end.inflow;
  auto setEnds = [n](std::vector<double>& heads, std::vector<double>& flows, double h0, double hn, double q0,
                     double qn) {
    heads[0] = h0;
    heads[n] = hn;
    flows[0] = q0;
    flows[n] = qn;
  };
  const double* H = head_.data();
  const double* Q = flow_.data();
  switch (parameters_.settings.integrator) {
    case SphIntegrator::forward_euler:
      momentumStage<Steady, kUnsteady>(steady, H, Q, Q, 0.0, 1.0, nextFlow_.data());
      continuityStage(H, Q, H, 0.0, 1.0, nextHead_.data(), highest, lowest);
      break;
    case SphIntegrator::symplectic_euler:
      if (inStretches_) {
        symplecticEulerInStretches<Steady, kUnsteady>(steady, startFlow, endFlow, highest, lowest);
        break;
      }
      // Q from the old level first, then H from the new Q (its end values are the node's).
      momentumStage<Steady, kUnsteady>(steady, H, Q, Q, 0.0, 1.0, nextFlow_.data());
      nextFlow_[0] = startFlow;
      nextFlow_[n] = endFlow;
      continuityStage(H, nextFlow_.data(), H, 0.0, 1.0, nextHead_.data(), highest, lowest);
      break;
    case SphIntegrator::ssp_rk3: {
      // Shu–Osher form; the stage states are at t + Δt, t + Δt/2, so their end particles take the
      // node's new values, then the mean of old and new (Dirichlet data at the stage times).
      momentumStage<Steady, kUnsteady>(steady, H, Q, Q, 0.0, 1.0, stageFlow_.data());
      continuityStage(H, Q, H, 0.0, 1.0, stageHead_.data());
      setEnds(stageHead_, stageFlow_, start.head, end.head, startFlow, endFlow);
      momentumStage<Steady, kUnsteady>(steady, stageHead_.data(), stageFlow_.data(), Q, 0.75, 0.25,
                                       stage2Flow_.data());
      continuityStage(stageHead_.data(), stageFlow_.data(), H, 0.75, 0.25, stage2Head_.data());
      setEnds(stage2Head_, stage2Flow_, 0.5 * (head_[0] + start.head), 0.5 * (head_[n] + end.head),
              0.5 * (flow_[0] + startFlow), 0.5 * (flow_[n] + endFlow));
      momentumStage<Steady, kUnsteady>(steady, stage2Head_.data(), stage2Flow_.data(), Q, 1.0 / 3.0, 2.0 / 3.0,
                                       nextFlow_.data());
      continuityStage(stage2Head_.data(), stage2Flow_.data(), H, 1.0 / 3.0, 2.0 / 3.0, nextHead_.data(), highest,
                      lowest);
      break;
    }
  }
  setEnds(nextHead_, nextFlow_, start.head, end.head, startFlow, endFlow);
}

template <class Steady, bool kUnsteady>
void SphSegment::momentumParticles(const Steady& steady, int first, int last, const double* H, const double* Q,
                                   double* out) const {
  const int n = parameters_.reaches, K = kDefaultHalfWidth;
  const double* J = kUnsteady ? unsteadyFriction_->headLoss() : nullptr;
  const double* vl = viscosityLinear_.data();
  const double* vq = viscosityQuadratic_.data();
  // The particles next to the ends (1 and n − 1) on their one-sided rows, as in momentumStage.
  for (const int i : {1, n - 1}) {
    if (i < first || i > last) continue;
    momentumKernel<Steady, kUnsteady, 0, true>(steady, i, i, K, stencils_.gradientRow(i), vl, vq, n, momentumRate_,
                                               unsteadyRate_, frictionFactor_, J, H, Q, Q, 0.0, 1.0, out);
  }
  const int from = std::max(first, K), to = std::min(last, n - K);
  if (from > to) return;
  const double* F = nullptr;
  if constexpr (std::is_same_v<Steady, PointImpedance>) F = steady.values;
  plainInterior_(interiorCoefficients_, from, to, J, F, H, Q, Q, out);
}

void SphSegment::continuityParticles(int first, int last, const double* Hs, const double* Q, double* out,
                                     double* highest, double* lowest) const {
  const int n = parameters_.reaches, K = kDefaultHalfWidth;
  for (const int i : {1, n - 1}) {
    if (i < first || i > last) continue;
    continuityKernel<0, true>(i, i, K, stencils_.gradientRow(i), n, headRate_, Hs, Q, Hs, 0.0, 1.0, out);
  }
  const int from = std::max(first, K), to = std::min(last, n - K);
  if (from > to) return;
  const double* w = stencils_.gradientRow(K);
  continuityInteriorOf(from, to, w[K + 1], w[K + 2], headRate_, Hs, Q, Hs, 0.0, 1.0, out, highest, lowest);
}

// Stretch by stretch (particles first..last): the quasi-steady impedances of its particles from the
// old flows (the end points' F, which no momentum reads, is left alone), its momentum (each particle
// reads its own F and J_u, and old heads and flows two either side), the continuity of the particles whose new flows two either side are now all known, then
// the convolution's update of its points, whose Δx·J_u only their own momentum read. Each particle's
// arithmetic is its own (the momentum's explicit AVX-512 loop rounds like its scalar remainder, the
// lookup's and the update's vector blocks like their single points), so the values are the same
// bits as each stage over the whole pipe (tests/unit/sph_stretches_test.cpp).
template <class Steady, bool kUnsteady>
void SphSegment::symplecticEulerInStretches(const Steady& steady, double startFlow, double endFlow, double* highest,
                                            double* lowest) {
  constexpr bool kQuasi = std::is_same_v<Steady, QuasiSteadyFriction>;
  using StageFriction = std::conditional_t<kQuasi, PointImpedance, Steady>;
  const StageFriction stageFriction = [&] {
    if constexpr (kQuasi) {
      return PointImpedance{stageImpedance_.data()};
    } else {
      return steady;
    }
  }();
  const int n = parameters_.reaches;
  const double* H = head_.data();
  const double* Q = flow_.data();
  double* Hn = nextHead_.data();
  double* Qn = nextFlow_.data();
  Qn[0] = startFlow;  // the continuity of particles 1 and 2 reads them
  Qn[n] = endFlow;
  auto lookUp = [&](int begin, int end) {
    if constexpr (kQuasi) stageImpedancesOf(steady, Q, begin, end);
  };
  auto updateHistory = [&](int begin, int end) { convolution_->updatePoints(begin, end, Qn, Q, backward_); };
  // inStretches_: n − 1 > kStretchPoints, so there are at least two stretches.
  if (!backward_) {
    int updated = 0, continued = 1;  // the history is updated below `updated`, the heads below `continued`
    for (int first = 1; first < n; first += kStretchPoints) {
      const int last = std::min(first + kStretchPoints, n) - 1;
      const bool top = last == n - 1;
      lookUp(first, last + 1);
      momentumParticles<StageFriction, kUnsteady>(stageFriction, first, last, H, Q, Qn);
      const int continueTo = top ? n - 1 : last - 2;
      continuityParticles(continued, continueTo, H, Qn, Hn, highest, lowest);
      continued = continueTo + 1;
      // The update up to `last` exclusive, a multiple of kStretchPoints: its vector blocks then start
      // on cache lines of the history (one point on, every load and store straddled two, and the
      // whole step was 3–15 % slower than the passes over the whole pipe).
      const int updateTo = top ? n + 1 : last;
      updateHistory(updated, updateTo);
      updated = updateTo;
    }
  } else {
    int updated = n + 1, continued = n - 1;  // the history is updated from `updated` on, the heads to `continued`
    for (int first = (n - 2) / kStretchPoints * kStretchPoints + 1; first >= 1; first -= kStretchPoints) {
      const int last = std::min(first + kStretchPoints, n) - 1;
      lookUp(first, last + 1);
      momentumParticles<StageFriction, kUnsteady>(stageFriction, first, last, H, Q, Qn);
      const int continueFrom = first == 1 ? 1 : first + 2;
      if (continueFrom <= continued) {
        continuityParticles(continueFrom, continued, H, Qn, Hn, highest, lowest);
        continued = continueFrom - 1;
      }
      // From first + 7 on, on a cache line of the history (above); a top stretch of fewer than 7
      // particles leaves its history to the stretch below.
      const int updateFrom = first == 1 ? 0 : std::min(first + 7, updated);
      updateHistory(updateFrom, updated);
      updated = updateFrom;
    }
  }
  backward_ = !backward_;
}

void SphSegment::advance(const EndState& start, const EndState& end) {
  // With an envelope, one step leaves the extremes alone and the next folds in both levels, the
  // interior inside its last continuity stage (as MocSegment does).
  const bool fold = highest_ != nullptr && envelopeOwed_;
  if (highest_) envelopeOwed_ = !envelopeOwed_;
  double* highest = fold ? highest_ : nullptr;
  double* lowest = fold ? lowest_ : nullptr;
  parameters_.steadyFriction.visit([&](const auto& steady) {
    if (unsteadyFriction_) {
      step<std::decay_t<decltype(steady)>, true>(steady, start, end, highest, lowest);
    } else {
      step<std::decay_t<decltype(steady)>, false>(steady, start, end, highest, lowest);
    }
  });
  if (fold) {
    // The particles the interior loop does not reach (the ends and their one-sided neighbours), or
    // all of them where the stencil is not the default one: the old level, then the new.
    const int n = parameters_.reaches, K = stencils_.halfWidth();
    auto foldLevels = [&](int begin, int end) {
      if (begin >= end) return;
      updateEnvelope(end - begin, head_.data() + begin, highest_ + begin, lowest_ + begin);
      updateEnvelope(end - begin, nextHead_.data() + begin, highest_ + begin, lowest_ + begin);
    };
    if (!foldsInsideContinuity()) {
      foldLevels(0, n + 1);
    } else {
      foldLevels(0, std::min(K, n + 1));
      foldLevels(std::max(n - K + 1, K), n + 1);
    }
  }
  // In stretches the convolution has been updated stretch by stretch.
  if (unsteadyFriction_ && !inStretches_) unsteadyFriction_->update(nextFlow_.data(), flow_.data());
  head_.swap(nextHead_);
  flow_.swap(nextFlow_);
}

bool SphSegment::foldsInsideContinuity() const { return stencils_.halfWidth() == kDefaultHalfWidth; }

int SphSegment::envelopeVectorStart() const { return foldsInsideContinuity() ? kDefaultHalfWidth : 0; }

void SphSegment::settleEnvelope() {
  if (!envelopeOwed_) return;
  updateEnvelope(parameters_.reaches + 1, head_.data(), highest_, lowest_);
  envelopeOwed_ = false;
}

void SphSegment::smoothFlow() {
  // Interior particles only: the end particles carry the node's solution, which the relations and
  // the node balance must keep seeing unchanged. Neighbours (ends included) from the current level.
  const int n = parameters_.reaches, K = stencils_.halfWidth();
  for (int i = 1; i < n; ++i) {
    const double* w = stencils_.functionRow(i);
    double sum = 0.0;
    for (int m = 0; m < 2 * K + 1; ++m) {
      const int j = i - K + m;
      if (j >= 0 && j <= n) sum += w[m] * flow_[j];
    }
    nextFlow_[i] = sum;
  }
  std::copy(nextFlow_.begin() + 1, nextFlow_.begin() + n, flow_.begin() + 1);
}

}  // namespace surge
