// The MOC interior kernel and its per-instruction-set versions.
#include "segment/moc_interior_kernel.hpp"

#include <cmath>

#include "segment/envelope.hpp"

namespace surge {

namespace {

// One interior point i: the characteristics C_P (from i − 1) and C_M (from i + 1), and with friction
// the impedances B_P = B + R|Q_{i−1}| + R_lin and B_M = B + R|Q_{i+1}| + R_lin of the semi-implicit form.
struct CharacteristicFeet {
  double plus, minus, plusImpedance, minusImpedance;
};

template <SteadyFrictionKind kFriction, bool kUnsteady, bool kFused>
[[gnu::always_inline]] inline CharacteristicFeet characteristicFeet(int i, double B, double quadratic,
                                                                    double frozenBase, const double* __restrict H,
                                                                    const double* __restrict Q,
                                                                    const double* __restrict J,
                                                                    const double* __restrict F) {
  CharacteristicFeet feet{multiplyAdd<kFused>(B, Q[i - 1], H[i - 1]), multiplyAdd<kFused>(-B, Q[i + 1], H[i + 1]), B,
                          B};
  if constexpr (kUnsteady) {
    feet.plus -= J[i - 1];
    feet.minus += J[i + 1];
  }
  if constexpr (kFriction == SteadyFrictionKind::frozen) {
    feet.plusImpedance = multiplyAdd<kFused>(quadratic, std::abs(Q[i - 1]), frozenBase);
    feet.minusImpedance = multiplyAdd<kFused>(quadratic, std::abs(Q[i + 1]), frozenBase);
  } else if constexpr (kFriction == SteadyFrictionKind::quasi) {
    feet.plusImpedance = B + F[i - 1];
    feet.minusImpedance = B + F[i + 1];
  }
  return feet;
}

// The envelope folds in the old level's head H[i] and then the new one, in that order, with the
// comparison of every other update (`h > x ? h : x`): the same values, bit for bit, as one update per
// step, for half the loads and stores of the extremes.
template <bool kEnvelope>
[[gnu::always_inline]] inline void storePoint(int i, double head, double flow, const double* __restrict H,
                                              double* __restrict Hn, double* __restrict Qn,
                                              double* __restrict highest, double* __restrict lowest) {
  Hn[i] = head;
  Qn[i] = flow;
  if constexpr (kEnvelope) foldTwoLevels(H[i], head, highest[i], lowest[i]);
}

// With friction every point divides, Q_P = (C_P − C_M)/(B_P + B_M), and a double division takes about
// two cycles per element whatever the vector width on some cores (docs/performance.md §Kernels).
// Points j and k = j + 8 share one: with D = B_P + B_M and N = C_P − C_M, r = 1/(D_j D_k),
// Q_j = N_j D_k r and Q_k = N_k D_j r. Four roundings instead of one (relative error ≤ 4·2⁻⁵³ ≈
// 4.4e-16), the same scheme. D ≥ 2B > 0. D_j D_k overflows (r = 0, a zero flow) only with R|Q| near
// 1e150 s/m², and a NaN or infinity at one point of a pair reaches its partner: both only in a run
// that has long since diverged, which the failure check's runaway head bound stops first
// (simulation.cpp). Here: points j and k = j + 8 from one division; each head from its C+
// characteristic.
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kEnvelope, bool kFused>
[[gnu::always_inline]] inline void pairOfPoints(int j, int k, double B, double quadratic, double frozenBase,
                                                const double* __restrict H, const double* __restrict Q,
                                                const double* __restrict J, const double* __restrict F,
                                                double* __restrict Hn, double* __restrict Qn,
                                                double* __restrict highest, double* __restrict lowest) {
  const CharacteristicFeet a = characteristicFeet<kFriction, kUnsteady, kFused>(j, B, quadratic, frozenBase, H, Q, J, F);
  const CharacteristicFeet b = characteristicFeet<kFriction, kUnsteady, kFused>(k, B, quadratic, frozenBase, H, Q, J, F);
  const double Da = a.plusImpedance + a.minusImpedance;
  const double Db = b.plusImpedance + b.minusImpedance;
  const double shared = 1.0 / (Da * Db);
  const double qa = ((a.plus - a.minus) * Db) * shared;
  const double qb = ((b.plus - b.minus) * Da) * shared;
  storePoint<kEnvelope>(j, multiplyAdd<kFused>(-a.plusImpedance, qa, a.plus), qa, H, Hn, Qn, highest, lowest);
  storePoint<kEnvelope>(k, multiplyAdd<kFused>(-b.plusImpedance, qb, b.plus), qb, H, Hn, Qn, highest, lowest);
}

// Blocks of 16 points, each point paired with the one 8 further on: eight pairs, one AVX-512 vector
// or two AVX2 ones. (Pairs half a pipe apart, tried first, made twice the memory streams and were
// slower than a division per point once the convolution's state had pushed the pipe out of L1.) The
// pairing depends on n only, never on the instruction set or the direction, so every fused version
// rounds alike. `ivdep`: inlined into the in-place kernel, whose own pointers are not __restrict,
// GCC left the eight lanes scalar (the rig's run took 111 ms instead of 40) although this
// function's are; the lanes are independent in either kernel (no lane reads a value another writes).
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kEnvelope, bool kFused>
[[gnu::always_inline]] inline void blockOfPairs(int block, double B, double quadratic, double frozenBase,
                                                const double* __restrict H, const double* __restrict Q,
                                                const double* __restrict J, const double* __restrict F,
                                                double* __restrict Hn, double* __restrict Qn,
                                                double* __restrict highest, double* __restrict lowest) {
#if defined(__clang__)
#pragma clang loop vectorize(assume_safety)
#else
#pragma GCC ivdep
#endif
  for (int lane = 0; lane < 8; ++lane) {
    pairOfPoints<kFriction, kUnsteady, kEnvelope, kFused>(block + lane, block + lane + 8, B, quadratic, frozenBase, H, Q,
                                                          J, F, Hn, Qn, highest, lowest);
  }
}

// A point that divides alone: the last interior % 16 (pipes of up to 16 reaches are all these).
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kEnvelope, bool kFused>
[[gnu::always_inline]] inline void pointAlone(int i, double B, double quadratic, double frozenBase,
                                              const double* __restrict H, const double* __restrict Q,
                                              const double* __restrict J, const double* __restrict F,
                                              double* __restrict Hn, double* __restrict Qn, double* __restrict highest,
                                              double* __restrict lowest) {
  const CharacteristicFeet a = characteristicFeet<kFriction, kUnsteady, kFused>(i, B, quadratic, frozenBase, H, Q, J, F);
  const double q = (a.plus - a.minus) / (a.plusImpedance + a.minusImpedance);
  storePoint<kEnvelope>(i, multiplyAdd<kFused>(-a.plusImpedance, q, a.plus), q, H, Hn, Qn, highest, lowest);
}

// The interior with friction in blocks of pairs and points alone (above); without, D = 2B is a
// constant and each point multiplies by 0.5/B.
template <SteadyFrictionKind kFriction, bool kUnsteady, bool kEnvelope, bool kFused>
[[gnu::always_inline]] inline void mocInteriorBody(int n, double B, double quadratic, double linear,
                                                   const double* __restrict H, const double* __restrict Q,
                                                   const double* __restrict J, const double* __restrict F,
                                                   double* __restrict Hn, double* __restrict Qn,
                                                   double* __restrict highest, double* __restrict lowest) {
  if constexpr (kFriction == SteadyFrictionKind::none) {
    for (int i = 1; i < n; ++i) {
      double Cp = H[i - 1] + B * Q[i - 1];
      double Cm = H[i + 1] - B * Q[i + 1];
      if constexpr (kUnsteady) {
        Cp -= J[i - 1];
        Cm += J[i + 1];
      }
      storePoint<kEnvelope>(i, 0.5 * (Cp + Cm), (Cp - Cm) * (0.5 / B), H, Hn, Qn, highest, lowest);
    }
  } else {
    const double frozenBase = B + linear;
    const int interior = n - 1, blocked = interior / 16 * 16;
    for (int block = 1; block < 1 + blocked; block += 16) {
      blockOfPairs<kFriction, kUnsteady, kEnvelope, kFused>(block, B, quadratic, frozenBase, H, Q, J, F, Hn, Qn, highest,
                                                            lowest);
    }
    for (int i = 1 + blocked; i < n; ++i) {
      pointAlone<kFriction, kUnsteady, kEnvelope, kFused>(i, B, quadratic, frozenBase, H, Q, J, F, Hn, Qn, highest, lowest);
    }
  }
}

// In place (mocInteriorKernelInPlace): the new level kMocInPlaceShift points below the old one
// going up the pipe, above it going down. The blocks' and points' pointers are __restrict inside
// each block (no value a block reads is one it writes: its feet are block − 1 … block + 16, its new
// points 24 away), and not across them, so the blocks keep their order: going up, a block
// overwrites only old points that the blocks below it have read.
template <SteadyFrictionKind kFriction, bool kEnvelope, bool kFused, bool kAscending>
[[gnu::always_inline]] inline void mocInteriorInPlaceBody(int n, double B, double quadratic, double linear,
                                                          const double* H, const double* Q, const double* F,
                                                          double* Hn, double* Qn, double* __restrict highest,
                                                          double* __restrict lowest) {
  static_assert(kFriction != SteadyFrictionKind::none, "without friction the kernel has no blocks of pairs");
  const double frozenBase = B + linear;
  const int interior = n - 1, blocked = interior / 16 * 16;
  auto block = [&](int first) {
    blockOfPairs<kFriction, false, kEnvelope, kFused>(first, B, quadratic, frozenBase, H, Q, nullptr, F, Hn, Qn, highest,
                                                      lowest);
  };
  auto alone = [&](int i) {
    pointAlone<kFriction, false, kEnvelope, kFused>(i, B, quadratic, frozenBase, H, Q, nullptr, F, Hn, Qn, highest, lowest);
  };
  if constexpr (kAscending) {
    for (int first = 1; first < 1 + blocked; first += 16) block(first);
    for (int i = 1 + blocked; i < n; ++i) alone(i);
  } else {
    for (int i = n - 1; i >= 1 + blocked; --i) alone(i);
    for (int first = 1 + blocked - 16; first >= 1; first -= 16) block(first);
  }
}

// The versions, written out rather than left to target_clones (SURGE_HOT_LOOP): the choice of fused
// or unfused arithmetic is explicit, and a test can call each version (tests/unit/
// moc_interior_kernel_test.cpp).
#define SURGE_MOC_INTERIOR_VERSION(name, fused, attributes)                                                     \
  template <SteadyFrictionKind kFriction, bool kUnsteady, bool kEnvelope>                                       \
  attributes void name(int n, double B, double quadratic, double linear, const double* __restrict H,              \
                       const double* __restrict Q, const double* __restrict J, const double* __restrict F,          \
                       double* __restrict Hn, double* __restrict Qn, double* __restrict highest,                    \
                       double* __restrict lowest) {                                                                 \
    mocInteriorBody<kFriction, kUnsteady, kEnvelope, fused>(n, B, quadratic, linear, H, Q, J, F, Hn, Qn, highest,    \
                                                            lowest);                                                \
  }

SURGE_MOC_INTERIOR_VERSION(mocInteriorBaseline, kBaselineFused, )
#if SURGE_INSTRUCTION_SET_VERSIONS
SURGE_MOC_INTERIOR_VERSION(mocInteriorAvx2Fma, true, __attribute__((target("avx2,fma"))))
// "avx2,fma" too: AVX-512F has fused multiply-adds for scalars and 512-bit vectors only, and without
// the 128- and 256-bit forms GCC left the loops' remainders scalar (15 % slower on a grid of pipes
// of 40–70 reaches).
SURGE_MOC_INTERIOR_VERSION(mocInteriorAvx512, true, __attribute__((target("avx512f,avx2,fma"))))
#endif
#define SURGE_MOC_INTERIOR_IN_PLACE_VERSION(name, fused, attributes)                                            \
  template <SteadyFrictionKind kFriction, bool kEnvelope, bool kAscending>                                      \
  attributes void name(int n, double B, double quadratic, double linear, const double* H, const double* Q,      \
                       const double*, const double* F, double* Hn, double* Qn, double* highest, double* lowest) { \
    mocInteriorInPlaceBody<kFriction, kEnvelope, fused, kAscending>(n, B, quadratic, linear, H, Q, F, Hn, Qn,     \
                                                                    highest, lowest);                            \
  }

SURGE_MOC_INTERIOR_IN_PLACE_VERSION(mocInteriorInPlaceBaseline, kBaselineFused, )
#if SURGE_INSTRUCTION_SET_VERSIONS
SURGE_MOC_INTERIOR_IN_PLACE_VERSION(mocInteriorInPlaceAvx2Fma, true, __attribute__((target("avx2,fma"))))
SURGE_MOC_INTERIOR_IN_PLACE_VERSION(mocInteriorInPlaceAvx512, true, __attribute__((target("avx512f,avx2,fma"))))
#endif

#undef SURGE_MOC_INTERIOR_VERSION
#undef SURGE_MOC_INTERIOR_IN_PLACE_VERSION

template <SteadyFrictionKind kFriction, bool kUnsteady, bool kEnvelope>
MocInteriorKernel version(InstructionSet set) {
#if SURGE_INSTRUCTION_SET_VERSIONS
  if (set == InstructionSet::avx512) return &mocInteriorAvx512<kFriction, kUnsteady, kEnvelope>;
  if (set == InstructionSet::avx2Fma) return &mocInteriorAvx2Fma<kFriction, kUnsteady, kEnvelope>;
#else
  (void)set;
#endif
  return &mocInteriorBaseline<kFriction, kUnsteady, kEnvelope>;
}

template <SteadyFrictionKind kFriction>
MocInteriorKernel version(bool unsteady, bool envelope, InstructionSet set) {
  if (unsteady) return envelope ? version<kFriction, true, true>(set) : version<kFriction, true, false>(set);
  return envelope ? version<kFriction, false, true>(set) : version<kFriction, false, false>(set);
}

template <SteadyFrictionKind kFriction, bool kEnvelope, bool kAscending>
MocInteriorKernel inPlaceVersion(InstructionSet set) {
#if SURGE_INSTRUCTION_SET_VERSIONS
  if (set == InstructionSet::avx512) return &mocInteriorInPlaceAvx512<kFriction, kEnvelope, kAscending>;
  if (set == InstructionSet::avx2Fma) return &mocInteriorInPlaceAvx2Fma<kFriction, kEnvelope, kAscending>;
#else
  (void)set;
#endif
  return &mocInteriorInPlaceBaseline<kFriction, kEnvelope, kAscending>;
}

template <SteadyFrictionKind kFriction>
MocInteriorKernel inPlaceVersion(bool envelope, MocSweep sweep, InstructionSet set) {
  const bool up = sweep == MocSweep::ascending;
  if (envelope) return up ? inPlaceVersion<kFriction, true, true>(set) : inPlaceVersion<kFriction, true, false>(set);
  return up ? inPlaceVersion<kFriction, false, true>(set) : inPlaceVersion<kFriction, false, false>(set);
}

}  // namespace

MocInteriorKernel mocInteriorKernelInPlace(SteadyFrictionKind friction, bool envelope, MocSweep sweep, InstructionSet set) {
  switch (friction) {
    case SteadyFrictionKind::none: return nullptr;  // no blocks of pairs to keep apart
    case SteadyFrictionKind::frozen: return inPlaceVersion<SteadyFrictionKind::frozen>(envelope, sweep, set);
    case SteadyFrictionKind::quasi: break;
  }
  return inPlaceVersion<SteadyFrictionKind::quasi>(envelope, sweep, set);
}

MocInteriorKernel mocInteriorKernel(SteadyFrictionKind friction, bool unsteady, bool envelope, InstructionSet set) {
  switch (friction) {
    case SteadyFrictionKind::none: return version<SteadyFrictionKind::none>(unsteady, envelope, set);
    case SteadyFrictionKind::frozen: return version<SteadyFrictionKind::frozen>(unsteady, envelope, set);
    case SteadyFrictionKind::quasi: break;
  }
  return version<SteadyFrictionKind::quasi>(unsteady, envelope, set);
}

}  // namespace surge
