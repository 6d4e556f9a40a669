// Table construction: λ·Re at every bucket edge, exact at the edges, linear between them.
#include "friction/friction_factor_table.hpp"

#include "surge/friction.hpp"
#include "util/vector_clones.hpp"

#include <cmath>

#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace surge {

FrictionFactorTable::FrictionFactorTable(double relativeRoughness) : relativeRoughness_(relativeRoughness) {
  value_.resize(kBuckets);
  slope_.resize(kBuckets);
  auto edge = [](std::uint64_t bucket) { return std::bit_cast<double>((bucket + kFirstBucket) << kShift); };
  for (std::uint64_t b = 0; b < kBuckets; ++b) {
    const double from = edge(b), to = edge(b + 1);
    const double gFrom = swameeFrictionFactor(from, relativeRoughness) * from;
    const double gTo = swameeFrictionFactor(to, relativeRoughness) * to;
    value_[b] = gFrom;
    slope_[b] = (gTo - gFrom) / (to - from);
  }
}

namespace {

SURGE_HOT_LOOP void quasiSteadyImpedancePortable(int points, double scale, double reynoldsPerFlow,
                                                 const double* __restrict values, const double* __restrict slopes,
                                                 const double* __restrict Q, double* __restrict F) {
  for (int i = 0; i < points; ++i) {
    F[i] = scale * FrictionFactorTable::lookup(values, slopes, std::abs(Q[i]) * reynoldsPerFlow);
  }
}

#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
// GCC 12 reports the intrinsics' own _mm512_undefined_* results as "may be used uninitialized" when
// they are inlined into this function (a known false positive of avx512fintrin.h): nothing here is.
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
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
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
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

}  // namespace surge
