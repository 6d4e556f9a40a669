// The SPH momentum interior loop, portable, explicit AVX-512 and explicit AVX2 (segment/sph_momentum_interior.hpp).
#include "segment/sph_momentum_interior.hpp"

#include <cmath>

#include "util/vector_clones.hpp"

// The explicit versions where util/instruction_set.hpp compiles its versions in, so that
// instructionSetAvailable says which of them this processor may run.
#if SURGE_INSTRUCTION_SET_VERSIONS
#include <immintrin.h>
#endif

namespace surge {

namespace {

template <SteadyFrictionKind kFriction>
inline double steadyImpedance(const SphMomentumCoefficients& c, const double* F, const double* Q, int i) {
  if constexpr (kFriction == SteadyFrictionKind::frozen) return c.frictionQuadratic * std::abs(Q[i]) + c.frictionLinear;
  return F[i];
}

// Each variant is one compiled loop, selected once per stage; kPlain skips the blend with the base
// level, kQuadratic (β ≠ 0) evaluates the pair flux's quadratic part.
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic>
SURGE_HOT_LOOP void momentumInteriorPortable(const SphMomentumCoefficients& coefficients, int first, int last,
                                             const double* __restrict J, const double* __restrict F,
                                             const double* __restrict H, const double* __restrict Q,
                                             const double* __restrict base, double* __restrict out) {
  // Local copies: the compiler then keeps them in registers.
  const SphMomentumCoefficients c = coefficients;
  for (int i = first; i <= last; ++i) {
    const double gradient = c.w1 * (H[i + 1] - H[i - 1]) + c.w2 * (H[i + 2] - H[i - 2]);
    // The pairs (i−k, i) flow in, (i, i+k) flow out.
    double viscous;
    if constexpr (kQuadratic) {
      viscous = (sphPairViscousFlux(Q[i - 1], Q[i], c.linear1, c.quadratic1) -
                 sphPairViscousFlux(Q[i], Q[i + 1], c.linear1, c.quadratic1)) +
                (sphPairViscousFlux(Q[i - 2], Q[i], c.linear2, c.quadratic2) -
                 sphPairViscousFlux(Q[i], Q[i + 2], c.linear2, c.quadratic2));
    } else {
      // Approach speeds Q_left − Q_right when positive; β = 0, so the flux is linear in them.
      const double inLeft1 = sphPositivePart(Q[i - 1] - Q[i]), outRight1 = sphPositivePart(Q[i] - Q[i + 1]);
      const double inLeft2 = sphPositivePart(Q[i - 2] - Q[i]), outRight2 = sphPositivePart(Q[i] - Q[i + 2]);
      // Products before the difference: GCC turns `x − max(y, 0)` into a branch, which stops vectorisation.
      viscous = (c.linear1 * inLeft1 + c.linear2 * inLeft2) - (c.linear1 * outRight1 + c.linear2 * outRight2);
    }
    double next = Q[i] - c.momentumRate * gradient + viscous;
    if constexpr (kUnsteady) next -= c.unsteadyRate * J[i];
    if constexpr (kFriction != SteadyFrictionKind::none) next /= 1.0 + c.frictionFactor * steadyImpedance<kFriction>(c, F, Q, i);
    if constexpr (kPlain) {
      out[i] = next;
    } else {
      out[i] = c.a * base[i] + c.b * next;
    }
  }
}

#if SURGE_INSTRUCTION_SET_VERSIONS

#define SURGE_AVX512 __attribute__((target("avx512f")))

// The stage's constants, broadcast once.
struct BroadcastCoefficients {
  __m512d zero, one, w1, w2, linear1, linear2, quadratic1, quadratic2, momentumRate, unsteadyRate, frictionFactor,
      frictionQuadratic, frictionLinear, a, b;
};

// Lanes 0..count−1 (none for count ≤ 0, all for count ≥ 8).
inline __mmask8 laneMask(int count) {
  if (count <= 0) return 0;
  if (count >= 8) return 0xFF;
  return static_cast<__mmask8>((1u << count) - 1u);
}

// Eight values from p, or the lanes of `mask` (the rest 0): masked loads read nothing outside their
// lanes, so no block reads past the stage's neighbours.
template <bool kMasked>
[[gnu::always_inline]] SURGE_AVX512 inline __m512d load(const double* p, __mmask8 mask) {
  if constexpr (kMasked) return _mm512_maskz_loadu_pd(mask, p);
  return _mm512_loadu_pd(p);
}

// The viscous flux of each particle j of a block with its left neighbours j − 1 and j − 2, the pairs
// (j−1, j) and (j−2, j). Particle i's outflowing pairs (i, i+1) and (i, i+2) are the inflowing pairs
// of particles i + 1 and i + 2, the same differences of the same flows, so each pair's flux is
// computed once and shifted into place (valignq) instead of a second time from two more loads.
struct PairFluxes {
  __m512d centre;         // Q_j
  __m512d nearest, next;  // the pairs' fluxes one apart and two apart, as the portable loop forms them
};

template <bool kQuadratic, bool kMasked>
[[gnu::always_inline]] SURGE_AVX512 inline PairFluxes pairFluxes(const BroadcastCoefficients& c, const double* Q,
                                                                  int j, __mmask8 mask) {
  const __m512d left2 = load<kMasked>(Q + j - 2, mask), left1 = load<kMasked>(Q + j - 1, mask);
  const __m512d centre = load<kMasked>(Q + j, mask);
  const __m512d approach1 = _mm512_max_pd(_mm512_sub_pd(left1, centre), c.zero);
  const __m512d approach2 = _mm512_max_pd(_mm512_sub_pd(left2, centre), c.zero);
  if constexpr (kQuadratic) {
    // approach (linear + quadratic approach), sphPairViscousFlux.
    return {centre, _mm512_mul_pd(approach1, _mm512_add_pd(c.linear1, _mm512_mul_pd(c.quadratic1, approach1))),
            _mm512_mul_pd(approach2, _mm512_add_pd(c.linear2, _mm512_mul_pd(c.quadratic2, approach2)))};
  }
  // linear · approach, the products the portable loop forms before its difference.
  return {centre, _mm512_mul_pd(c.linear1, approach1), _mm512_mul_pd(c.linear2, approach2)};
}

// Particles i..i+7 (the lanes of `mask` among them, the last, partial block), given the pair fluxes
// of the block at i and of the one after it. The portable loop's operations, in its order.
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic, bool kMasked>
[[gnu::always_inline]] SURGE_AVX512 inline void momentumBlockAvx512(const BroadcastCoefficients& c, int i,
                                                                    __mmask8 mask, const PairFluxes& here,
                                                                    const PairFluxes& after,
                                                                    const double* __restrict J,
                                                                    const double* __restrict F,
                                                                    const double* __restrict H,
                                                                    const double* __restrict base,
                                                                    double* __restrict out) {
  const __m512d gradient =
      _mm512_add_pd(_mm512_mul_pd(c.w1, _mm512_sub_pd(load<kMasked>(H + i + 1, mask), load<kMasked>(H + i - 1, mask))),
                    _mm512_mul_pd(c.w2, _mm512_sub_pd(load<kMasked>(H + i + 2, mask), load<kMasked>(H + i - 2, mask))));
  // The pairs (i, i+1) and (i, i+2): the fluxes of particles i + 1 and i + 2 with their left neighbours.
  const __m512d outRight1 = _mm512_castsi512_pd(
      _mm512_alignr_epi64(_mm512_castpd_si512(after.nearest), _mm512_castpd_si512(here.nearest), 1));
  const __m512d outRight2 = _mm512_castsi512_pd(
      _mm512_alignr_epi64(_mm512_castpd_si512(after.next), _mm512_castpd_si512(here.next), 2));
  __m512d viscous;
  if constexpr (kQuadratic) {
    viscous = _mm512_add_pd(_mm512_sub_pd(here.nearest, outRight1), _mm512_sub_pd(here.next, outRight2));
  } else {
    viscous = _mm512_sub_pd(_mm512_add_pd(here.nearest, here.next), _mm512_add_pd(outRight1, outRight2));
  }
  const __m512d centre = here.centre;
  __m512d next = _mm512_add_pd(_mm512_sub_pd(centre, _mm512_mul_pd(c.momentumRate, gradient)), viscous);
  if constexpr (kUnsteady) next = _mm512_sub_pd(next, _mm512_mul_pd(c.unsteadyRate, load<kMasked>(J + i, mask)));
  if constexpr (kFriction != SteadyFrictionKind::none) {
    __m512d impedance;
    if constexpr (kFriction == SteadyFrictionKind::frozen) {
      impedance = _mm512_add_pd(_mm512_mul_pd(c.frictionQuadratic, _mm512_abs_pd(centre)), c.frictionLinear);
    } else {
      impedance = load<kMasked>(F + i, mask);
    }
    next = _mm512_div_pd(next, _mm512_add_pd(c.one, _mm512_mul_pd(c.frictionFactor, impedance)));
  }
  if constexpr (!kPlain) {
    next = _mm512_add_pd(_mm512_mul_pd(c.a, load<kMasked>(base + i, mask)), _mm512_mul_pd(c.b, next));
  }
  if constexpr (kMasked) {
    _mm512_mask_storeu_pd(out + i, mask, next);
  } else {
    _mm512_storeu_pd(out + i, next);
  }
}

// GCC 12 reports the intrinsics' own _mm512_undefined_* results as "may be used uninitialized" when
// they are inlined (a known false positive of avx512fintrin.h), as in friction_factor_table.cpp.
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic>
SURGE_AVX512 void momentumInteriorAvx512(const SphMomentumCoefficients& coefficients, int first, int last,
                                         const double* __restrict J, const double* __restrict F,
                                         const double* __restrict H, const double* __restrict Q,
                                         const double* __restrict base, double* __restrict out) {
  const SphMomentumCoefficients& k = coefficients;
  const BroadcastCoefficients c{_mm512_setzero_pd(),           _mm512_set1_pd(1.0),
                                _mm512_set1_pd(k.w1),          _mm512_set1_pd(k.w2),
                                _mm512_set1_pd(k.linear1),     _mm512_set1_pd(k.linear2),
                                _mm512_set1_pd(k.quadratic1),  _mm512_set1_pd(k.quadratic2),
                                _mm512_set1_pd(k.momentumRate), _mm512_set1_pd(k.unsteadyRate),
                                _mm512_set1_pd(k.frictionFactor), _mm512_set1_pd(k.frictionQuadratic),
                                _mm512_set1_pd(k.frictionLinear), _mm512_set1_pd(k.a),
                                _mm512_set1_pd(k.b)};
  // Pair fluxes are needed for particles first..last + 2, whose flows and left neighbours
  // (first − 2..last + 2) the stage may read; lanes beyond last + 2 are masked off.
  const int lastFlux = last + 2;
  auto fluxesAt = [&](int j) SURGE_AVX512 {
    if (j + 7 <= lastFlux) return pairFluxes<kQuadratic, false>(c, Q, j, 0xFF);
    // Past the last flux no lane is needed: no pointer is formed beyond the neighbours either.
    if (j > lastFlux) return PairFluxes{c.zero, c.zero, c.zero};
    return pairFluxes<kQuadratic, true>(c, Q, j, laneMask(lastFlux - j + 1));
  };
  int i = first;
  PairFluxes here = fluxesAt(i);
  for (; i + 7 <= last; i += 8) {
    const PairFluxes after = fluxesAt(i + 8);
    momentumBlockAvx512<kFriction, kUnsteady, kPlain, kQuadratic, false>(c, i, 0xFF, here, after, J, F, H, base, out);
    here = after;
  }
  if (i <= last) {
    const PairFluxes after = fluxesAt(i + 8);
    momentumBlockAvx512<kFriction, kUnsteady, kPlain, kQuadratic, true>(c, i, laneMask(last - i + 1), here, after, J, F,
                                                                        H, base, out);
  }
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#undef SURGE_AVX512

#define SURGE_AVX2 __attribute__((target("avx2")))

// The explicit AVX2 version, for processors without AVX-512: the AVX-512 version's operations on
// four particles a vector. It has no masked loads; its blocks stop where the block after them would
// read past the stage's neighbours, and the particles left over go through the portable loop, whose
// operations are the same (the same bits, tested).
struct BroadcastCoefficientsAvx2 {
  __m256d zero, one, sign, w1, w2, linear1, linear2, quadratic1, quadratic2, momentumRate, unsteadyRate,
      frictionFactor, frictionQuadratic, frictionLinear, a, b;
};

struct PairFluxesAvx2 {
  __m256d centre, nearest, next;  // as PairFluxes
};

template <bool kQuadratic>
[[gnu::always_inline]] SURGE_AVX2 inline PairFluxesAvx2 pairFluxesAvx2(const BroadcastCoefficientsAvx2& c,
                                                                        const double* Q, int j) {
  const __m256d left2 = _mm256_loadu_pd(Q + j - 2), left1 = _mm256_loadu_pd(Q + j - 1);
  const __m256d centre = _mm256_loadu_pd(Q + j);
  // vmaxpd(x, 0): x when x > 0, else +0, as sphPositivePart.
  const __m256d approach1 = _mm256_max_pd(_mm256_sub_pd(left1, centre), c.zero);
  const __m256d approach2 = _mm256_max_pd(_mm256_sub_pd(left2, centre), c.zero);
  if constexpr (kQuadratic) {
    return {centre, _mm256_mul_pd(approach1, _mm256_add_pd(c.linear1, _mm256_mul_pd(c.quadratic1, approach1))),
            _mm256_mul_pd(approach2, _mm256_add_pd(c.linear2, _mm256_mul_pd(c.quadratic2, approach2)))};
  }
  return {centre, _mm256_mul_pd(c.linear1, approach1), _mm256_mul_pd(c.linear2, approach2)};
}

template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic>
[[gnu::always_inline]] SURGE_AVX2 inline void momentumBlockAvx2(const BroadcastCoefficientsAvx2& c, int i,
                                                                const PairFluxesAvx2& here,
                                                                const PairFluxesAvx2& after,
                                                                const double* __restrict J,
                                                                const double* __restrict F,
                                                                const double* __restrict H,
                                                                const double* __restrict base,
                                                                double* __restrict out) {
  const __m256d gradient = _mm256_add_pd(
      _mm256_mul_pd(c.w1, _mm256_sub_pd(_mm256_loadu_pd(H + i + 1), _mm256_loadu_pd(H + i - 1))),
      _mm256_mul_pd(c.w2, _mm256_sub_pd(_mm256_loadu_pd(H + i + 2), _mm256_loadu_pd(H + i - 2))));
  // The pairs (i, i+1) and (i, i+2), shifted in from this block's fluxes and the next one's: lanes
  // 2, 3 of `here` and 0, 1 of `after`, then one lane on for the nearest pairs.
  const __m256d middleNearest = _mm256_permute2f128_pd(here.nearest, after.nearest, 0x21);
  const __m256d outRight1 = _mm256_shuffle_pd(here.nearest, middleNearest, 0b0101);
  const __m256d outRight2 = _mm256_permute2f128_pd(here.next, after.next, 0x21);
  __m256d viscous;
  if constexpr (kQuadratic) {
    viscous = _mm256_add_pd(_mm256_sub_pd(here.nearest, outRight1), _mm256_sub_pd(here.next, outRight2));
  } else {
    viscous = _mm256_sub_pd(_mm256_add_pd(here.nearest, here.next), _mm256_add_pd(outRight1, outRight2));
  }
  const __m256d centre = here.centre;
  __m256d next = _mm256_add_pd(_mm256_sub_pd(centre, _mm256_mul_pd(c.momentumRate, gradient)), viscous);
  if constexpr (kUnsteady) next = _mm256_sub_pd(next, _mm256_mul_pd(c.unsteadyRate, _mm256_loadu_pd(J + i)));
  if constexpr (kFriction != SteadyFrictionKind::none) {
    __m256d impedance;
    if constexpr (kFriction == SteadyFrictionKind::frozen) {
      impedance = _mm256_add_pd(_mm256_mul_pd(c.frictionQuadratic, _mm256_andnot_pd(c.sign, centre)), c.frictionLinear);
    } else {
      impedance = _mm256_loadu_pd(F + i);
    }
    next = _mm256_div_pd(next, _mm256_add_pd(c.one, _mm256_mul_pd(c.frictionFactor, impedance)));
  }
  if constexpr (!kPlain) {
    next = _mm256_add_pd(_mm256_mul_pd(c.a, _mm256_loadu_pd(base + i)), _mm256_mul_pd(c.b, next));
  }
  _mm256_storeu_pd(out + i, next);
}

template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic>
SURGE_AVX2 void momentumInteriorAvx2(const SphMomentumCoefficients& coefficients, int first, int last,
                                     const double* __restrict J, const double* __restrict F,
                                     const double* __restrict H, const double* __restrict Q,
                                     const double* __restrict base, double* __restrict out) {
  const SphMomentumCoefficients& k = coefficients;
  const BroadcastCoefficientsAvx2 c{_mm256_setzero_pd(),           _mm256_set1_pd(1.0),
                                    _mm256_set1_pd(-0.0),          _mm256_set1_pd(k.w1),
                                    _mm256_set1_pd(k.w2),          _mm256_set1_pd(k.linear1),
                                    _mm256_set1_pd(k.linear2),     _mm256_set1_pd(k.quadratic1),
                                    _mm256_set1_pd(k.quadratic2),  _mm256_set1_pd(k.momentumRate),
                                    _mm256_set1_pd(k.unsteadyRate), _mm256_set1_pd(k.frictionFactor),
                                    _mm256_set1_pd(k.frictionQuadratic), _mm256_set1_pd(k.frictionLinear),
                                    _mm256_set1_pd(k.a),           _mm256_set1_pd(k.b)};
  // The block at i reads flows i − 2..i + 3 and its successor's fluxes i + 2..i + 7, which the
  // stage may read while i + 7 ≤ last + 2.
  int i = first;
  if (i + 5 <= last) {
    PairFluxesAvx2 here = pairFluxesAvx2<kQuadratic>(c, Q, i);
    for (; i + 5 <= last; i += 4) {
      const PairFluxesAvx2 after = pairFluxesAvx2<kQuadratic>(c, Q, i + 4);
      momentumBlockAvx2<kFriction, kUnsteady, kPlain, kQuadratic>(c, i, here, after, J, F, H, base, out);
      here = after;
    }
  }
  if (i <= last) momentumInteriorPortable<kFriction, kUnsteady, kPlain, kQuadratic>(coefficients, i, last, J, F, H, Q, base, out);
}
#undef SURGE_AVX2

#endif  // SURGE_INSTRUCTION_SET_VERSIONS

template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic>
SphMomentumInterior version(InstructionSet set) {
#if SURGE_INSTRUCTION_SET_VERSIONS
  if (set == InstructionSet::avx512) return &momentumInteriorAvx512<kFriction, kUnsteady, kPlain, kQuadratic>;
  if (set == InstructionSet::avx2Fma) return &momentumInteriorAvx2<kFriction, kUnsteady, kPlain, kQuadratic>;
#else
  (void)set;
#endif
  return &momentumInteriorPortable<kFriction, kUnsteady, kPlain, kQuadratic>;
}

template <SteadyFrictionKind kFriction>
SphMomentumInterior version(bool unsteady, bool plain, bool quadratic, InstructionSet set) {
  auto pick = [&]<bool kUnsteady>() {
    if (plain) {
      return quadratic ? version<kFriction, kUnsteady, true, true>(set)
                       : version<kFriction, kUnsteady, true, false>(set);
    }
    return quadratic ? version<kFriction, kUnsteady, false, true>(set)
                     : version<kFriction, kUnsteady, false, false>(set);
  };
  return unsteady ? pick.template operator()<true>() : pick.template operator()<false>();
}

}  // namespace

SphMomentumInterior sphMomentumInterior(SteadyFrictionKind friction, bool unsteady, bool plain, bool quadratic,
                                        InstructionSet set) {
  switch (friction) {
    case SteadyFrictionKind::frozen:
      return version<SteadyFrictionKind::frozen>(unsteady, plain, quadratic, set);
    case SteadyFrictionKind::quasi:
      return version<SteadyFrictionKind::quasi>(unsteady, plain, quadratic, set);
    case SteadyFrictionKind::none: break;
  }
  return version<SteadyFrictionKind::none>(unsteady, plain, quadratic, set);
}

}  // namespace surge
