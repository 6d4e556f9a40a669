// MOC interior update and end relations.
#include "segment/moc_segment.hpp"

#include "util/vector_clones.hpp"

#include <cmath>

#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace surge {

namespace {

SURGE_HOT_LOOP void quasiSteadyImpedancePortable(int points, double scale, double reynoldsPerFlow,
                                                 const double* __restrict values, const double* __restrict slopes,
                                                 const double* __restrict Q, double* __restrict F) {
  for (int i = 0; i < points; ++i) {
    F[i] = scale * FrictionFactorTable::lookup(values, slopes, std::abs(Q[i]) * reynoldsPerFlow);
  }
}

#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
// The same lookup with AVX-512 gathers. GCC does not use gather instructions for the portable
// loop: it extracts each lane's index and loads it alone, which took 1.9 ns per point on an Intel
// Xeon (docs/performance.md §Kernels). Each operation is the portable loop's, in its order (the
// clamp is max(1, Re), which like `Re < 1 ? 1 : Re` passes a NaN on), so the bits are the same.
__attribute__((target("avx512f"))) void quasiSteadyImpedanceAvx512(int points, double scale, double reynoldsPerFlow,
                                                                   const double* __restrict values,
                                                                   const double* __restrict slopes,
                                                                   const double* __restrict Q, double* __restrict F) {
  using Table = FrictionFactorTable;
  const __m512d one = _mm512_set1_pd(1.0), perFlow = _mm512_set1_pd(reynoldsPerFlow), scaled = _mm512_set1_pd(scale);
  const __m512i first = _mm512_set1_epi64(static_cast<long long>(Table::kFirstBucket));
  const __m512i last = _mm512_set1_epi64(static_cast<long long>(Table::kBuckets - 1));
  int i = 0;
  for (; i + 8 <= points; i += 8) {
    const __m512d reynolds = _mm512_mul_pd(_mm512_abs_pd(_mm512_loadu_pd(Q + i)), perFlow);
    const __m512d clamped = _mm512_max_pd(one, reynolds);
    const __m512i bucket = _mm512_min_epu64(_mm512_sub_epi64(_mm512_srli_epi64(_mm512_castpd_si512(clamped), Table::kShift), first), last);
    const __m512d start = _mm512_castsi512_pd(_mm512_slli_epi64(_mm512_add_epi64(bucket, first), Table::kShift));
    const __m512d value = _mm512_i64gather_pd(bucket, values, 8);
    const __m512d slope = _mm512_i64gather_pd(bucket, slopes, 8);
    const __m512d lambdaRe = _mm512_add_pd(value, _mm512_mul_pd(slope, _mm512_sub_pd(clamped, start)));
    _mm512_storeu_pd(F + i, _mm512_mul_pd(scaled, lambdaRe));
  }
  for (; i < points; ++i) F[i] = scale * Table::lookup(values, slopes, std::abs(Q[i]) * reynoldsPerFlow);
}
#endif

}  // namespace

void quasiSteadyImpedance(int points, double scale, double reynoldsPerFlow, const double* __restrict values,
                          const double* __restrict slopes, const double* __restrict Q, double* __restrict F) {
#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
  static const bool gathers = __builtin_cpu_supports("avx512f");
  if (gathers) return quasiSteadyImpedanceAvx512(points, scale, reynoldsPerFlow, values, slopes, Q, F);
#endif
  quasiSteadyImpedancePortable(points, scale, reynoldsPerFlow, values, slopes, Q, F);
}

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
template <int kSteadyKind, bool kUnsteady>
SURGE_HOT_LOOP void mocInterior(int n, double B, double quadratic, double linear, const double* __restrict H,
                                const double* __restrict Q, const double* __restrict J, const double* __restrict F,
                                double* __restrict Hn, double* __restrict Qn) {
  for (int i = 1; i < n; ++i) {
    double Cp = H[i - 1] + B * Q[i - 1];
    double Cm = H[i + 1] - B * Q[i + 1];
    if constexpr (kUnsteady) {
      Cp -= J[i - 1];
      Cm += J[i + 1];
    }
    if constexpr (kSteadyKind == 0) {
      Qn[i] = (Cp - Cm) * (0.5 / B);
      Hn[i] = 0.5 * (Cp + Cm);
    } else {
      const double Bp = B + (kSteadyKind == 1 ? quadratic * std::abs(Q[i - 1]) + linear : F[i - 1]);
      const double Bm = B + (kSteadyKind == 1 ? quadratic * std::abs(Q[i + 1]) + linear : F[i + 1]);
      const double q = (Cp - Cm) / (Bp + Bm);
      Qn[i] = q;
      Hn[i] = Cp - Bp * q;
    }
  }
}

}  // namespace

template <class Steady, bool kUnsteady>
void MocSegment::advanceInterior(const Steady& steady) {
  const int n = parameters_.reaches;
  const double B = parameters_.impedance;
  const double* Q = flow_.data();
  const double* J = kUnsteady ? unsteadyFriction_->headLoss() : nullptr;
  if constexpr (std::is_same_v<Steady, NoSteadyFriction>) {
    mocInterior<0, kUnsteady>(n, B, 0.0, 0.0, head_.data(), Q, J, nullptr, nextHead_.data(), nextFlow_.data());
  } else if constexpr (std::is_same_v<Steady, FrozenSteadyFriction>) {
    mocInterior<1, kUnsteady>(n, B, steady.quadratic, steady.linear, head_.data(), Q, J, nullptr, nextHead_.data(),
                              nextFlow_.data());
  } else {
    // Quasi-steady λ costs a table lookup: once per point, not once per characteristic foot.
    double* F = frictionImpedance_.data();
    quasiSteadyImpedance(n + 1, steady.scale, steady.reynoldsPerFlow, steady.table->values(), steady.table->slopes(), Q, F);
    mocInterior<2, kUnsteady>(n, B, 0.0, 0.0, head_.data(), Q, J, F, nextHead_.data(), nextFlow_.data());
  }
}

void MocSegment::advance(const EndState& start, const EndState& end) {
  parameters_.steadyFriction.visit([this](const auto& steady) {
    if (unsteadyFriction_) {
      advanceInterior<std::decay_t<decltype(steady)>, true>(steady);
    } else {
      advanceInterior<std::decay_t<decltype(steady)>, false>(steady);
    }
  });
  const int n = parameters_.reaches;
  nextHead_[0] = start.head;
  nextFlow_[0] = -start.inflow;
  nextHead_[n] = end.head;
  nextFlow_[n] = end.inflow;
  if (unsteadyFriction_) unsteadyFriction_->update(nextFlow_.data(), flow_.data());
  head_.swap(nextHead_);
  flow_.swap(nextFlow_);
}

}  // namespace surge
