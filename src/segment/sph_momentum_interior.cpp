// The SPH momentum interior loop, portable and explicit AVX-512 (segment/sph_momentum_interior.hpp).
#include "segment/sph_momentum_interior.hpp"

#include <cmath>

#include "util/vector_clones.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURGE_SPH_EXPLICIT_AVX512 1
#include <immintrin.h>
#else
#define SURGE_SPH_EXPLICIT_AVX512 0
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

#if SURGE_SPH_EXPLICIT_AVX512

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

#endif  // SURGE_SPH_EXPLICIT_AVX512

template <SteadyFrictionKind kFriction, bool kUnsteady, bool kPlain, bool kQuadratic>
SphMomentumInterior version(bool explicitAvx512) {
#if SURGE_SPH_EXPLICIT_AVX512
  if (explicitAvx512) return &momentumInteriorAvx512<kFriction, kUnsteady, kPlain, kQuadratic>;
#else
  (void)explicitAvx512;
#endif
  return &momentumInteriorPortable<kFriction, kUnsteady, kPlain, kQuadratic>;
}

template <SteadyFrictionKind kFriction>
SphMomentumInterior version(bool unsteady, bool plain, bool quadratic, bool explicitAvx512) {
  auto pick = [&]<bool kUnsteady>() {
    if (plain) {
      return quadratic ? version<kFriction, kUnsteady, true, true>(explicitAvx512)
                       : version<kFriction, kUnsteady, true, false>(explicitAvx512);
    }
    return quadratic ? version<kFriction, kUnsteady, false, true>(explicitAvx512)
                     : version<kFriction, kUnsteady, false, false>(explicitAvx512);
  };
  return unsteady ? pick.template operator()<true>() : pick.template operator()<false>();
}

}  // namespace

SphMomentumInterior sphMomentumInterior(SteadyFrictionKind friction, bool unsteady, bool plain, bool quadratic,
                                        bool explicitAvx512) {
  switch (friction) {
    case SteadyFrictionKind::frozen:
      return version<SteadyFrictionKind::frozen>(unsteady, plain, quadratic, explicitAvx512);
    case SteadyFrictionKind::quasi:
      return version<SteadyFrictionKind::quasi>(unsteady, plain, quadratic, explicitAvx512);
    case SteadyFrictionKind::none: break;
  }
  return version<SteadyFrictionKind::none>(unsteady, plain, quadratic, explicitAvx512);
}

bool sphExplicitAvx512Available() {
#if SURGE_SPH_EXPLICIT_AVX512
  static const bool available = [] {
    __builtin_cpu_init();  // also when called during static initialisation
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return available;
#else
  return false;
#endif
}

}  // namespace surge
