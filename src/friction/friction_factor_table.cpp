// Table construction: λ·Re at every bucket edge, exact at the edges, linear between them.
#include "friction/friction_factor_table.hpp"

#include "surge/friction.hpp"
#include "util/instruction_set.hpp"
#include "util/vector_clones.hpp"

#include <cmath>

#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace surge {

FrictionFactorTable::FrictionFactorTable(double relativeRoughness) : relativeRoughness_(relativeRoughness) {
  pairs_.resize(2 * kBuckets);
  auto edge = [](std::uint64_t bucket) { return std::bit_cast<double>((bucket + kFirstBucket) << kShift); };
  for (std::uint64_t b = 0; b < kBuckets; ++b) {
    const double from = edge(b), to = edge(b + 1);
    const double gFrom = swameeFrictionFactor(from, relativeRoughness) * from;
    const double gTo = swameeFrictionFactor(to, relativeRoughness) * to;
    pairs_[2 * b] = gFrom;
    pairs_[2 * b + 1] = (gTo - gFrom) / (to - from);
  }
}

namespace {

SURGE_HOT_LOOP void quasiSteadyImpedancePortable(int points, double scale, double reynoldsPerFlow,
                                                 const double* __restrict pairs, const double* __restrict Q,
                                                 double* __restrict F) {
  for (int i = 0; i < points; ++i) {
    F[i] = scale * FrictionFactorTable::lookup(pairs, std::abs(Q[i]) * reynoldsPerFlow);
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
                                                                   const double* __restrict pairs,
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
    const __m512i pair = _mm512_add_epi64(bucket, bucket);  // 2b: the bucket's value, then its slope
    const __m512d value = _mm512_i64gather_pd(pair, pairs, 8);
    const __m512d slope = _mm512_i64gather_pd(pair, pairs + 1, 8);
    const __m512d lambdaRe = _mm512_add_pd(value, _mm512_mul_pd(slope, _mm512_sub_pd(clamped, start)));
    _mm512_storeu_pd(F + i, _mm512_mul_pd(scaled, lambdaRe));
  }
  for (; i < points; ++i) F[i] = scale * Table::lookup(pairs, std::abs(Q[i]) * reynoldsPerFlow);
}

// The same for processors with AVX2 and no AVX-512, four points at a time. Its gathers are loads:
// the bucket's four indices moved to general registers and each lane's value and slope, side by
// side in the table, loaded together (16 bytes), two lanes to a register half, then unpacked into
// the values and the slopes. On an AMD EPYC of the Zen 3 family that took 0.78 ns per point, the
// value and the slope loaded alone from two arrays 0.88 ns, AVX2's gather instructions 1.3–1.4 ns
// and the portable loop 1.4–1.5 ns (docs/performance.md §Kernels). The bucket's clamp to the table
// is a minimum of Re itself, min(max(1, Re), top) with top the last bucket's largest value, whose
// bits then give the bucket's byte offset (a subtraction, a shift and a mask) and its start (a
// mask): five vector operations for four points where clamping the shifted bits with a comparison
// and a blend and rebuilding the start from them took six, and the general registers' four shifts
// of the indices are gone. Quasi-steady λ at 761 reaches went 1.25–1.30 → 1.17–1.20 ns a node-step
// (2026-12-18, docs/performance.md §Session 21). The bits are the portable loop's: in range the
// same bucket and start; beyond the table the last bucket and its line through the unclamped Re,
// as `bucket < kBuckets ? … : kBuckets − 1` gives; a NaN Re also takes the last bucket
// (min(NaN, top) is top) and stays a NaN.
__attribute__((target("avx2"))) void quasiSteadyImpedanceAvx2(int points, double scale, double reynoldsPerFlow,
                                                               const double* __restrict pairs,
                                                               const double* __restrict Q, double* __restrict F) {
  using Table = FrictionFactorTable;
  const __m256d one = _mm256_set1_pd(1.0), perFlow = _mm256_set1_pd(reynoldsPerFlow), scaled = _mm256_set1_pd(scale);
  const __m256d sign = _mm256_set1_pd(-0.0);
  // The largest Re of the last bucket, the bits below a bucket's start, and each bucket's byte
  // offset in the table from the clamped Re's bits: ((bits − bits(1)) >> 41) & −16 is 16 × bucket.
  const __m256d top = _mm256_set1_pd(std::bit_cast<double>(((Table::kBuckets + Table::kFirstBucket) << Table::kShift) - 1));
  const __m256d startMask = _mm256_castsi256_pd(_mm256_set1_epi64x(-(std::int64_t{1} << Table::kShift)));
  const __m256i firstBits = _mm256_set1_epi64x(static_cast<long long>(Table::kFirstBucket << Table::kShift));
  const __m256i pairBytes = _mm256_set1_epi64x(-16);
  const char* table = reinterpret_cast<const char*>(pairs);
  int i = 0;
  for (; i + 4 <= points; i += 4) {
    const __m256d reynolds = _mm256_mul_pd(_mm256_andnot_pd(sign, _mm256_loadu_pd(Q + i)), perFlow);
    const __m256d clamped = _mm256_max_pd(one, reynolds);
    const __m256d inTable = _mm256_min_pd(clamped, top);  // a NaN Re gives top: the last bucket
    const __m256i offset = _mm256_and_si256(
        _mm256_srli_epi64(_mm256_sub_epi64(_mm256_castpd_si256(inTable), firstBits), Table::kShift - 4), pairBytes);
    const __m256d start = _mm256_and_pd(inTable, startMask);
    const __m128i low = _mm256_castsi256_si128(offset), high = _mm256_extracti128_si256(offset, 1);
    const long long o0 = _mm_cvtsi128_si64(low), o1 = _mm_extract_epi64(low, 1);
    const long long o2 = _mm_cvtsi128_si64(high), o3 = _mm_extract_epi64(high, 1);
    auto pair = [table](long long byteOffset) { return reinterpret_cast<const double*>(table + byteOffset); };
    // [value, slope] of lanes 0 and 2, and of lanes 1 and 3.
    const __m256d even = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pair(o0))), _mm_loadu_pd(pair(o2)), 1);
    const __m256d odd = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pair(o1))), _mm_loadu_pd(pair(o3)), 1);
    const __m256d value = _mm256_unpacklo_pd(even, odd), slope = _mm256_unpackhi_pd(even, odd);
    const __m256d lambdaRe = _mm256_add_pd(value, _mm256_mul_pd(slope, _mm256_sub_pd(clamped, start)));
    _mm256_storeu_pd(F + i, _mm256_mul_pd(scaled, lambdaRe));
  }
  for (; i < points; ++i) F[i] = scale * Table::lookup(pairs, std::abs(Q[i]) * reynoldsPerFlow);
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

}  // namespace

QuasiSteadyImpedanceLoop quasiSteadyImpedanceLoop(InstructionSet set) {
#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__)
  set = widestAvailableUpTo(set);
  if (set == InstructionSet::avx512) return &quasiSteadyImpedanceAvx512;
  if (set == InstructionSet::avx2Fma) return &quasiSteadyImpedanceAvx2;
#else
  (void)set;
#endif
  return &quasiSteadyImpedancePortable;
}

void quasiSteadyImpedance(int points, double scale, double reynoldsPerFlow, const double* __restrict pairs,
                          const double* __restrict Q, double* __restrict F) {
  static const QuasiSteadyImpedanceLoop widest = quasiSteadyImpedanceLoop(widestInstructionSet());
  widest(points, scale, reynoldsPerFlow, pairs, Q, F);
}

}  // namespace surge
