// The MOC interior kernel and its per-instruction-set versions.
#include "segment/moc_interior_kernel.hpp"

#include <cmath>

// On x86-64 whether or not SURGE_VECTOR_CLONES is on: the baseline version computes each std::fma with
// glibc's exact fma() call (no FMA instruction in baseline x86-64), about ten times slower.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURGE_MOC_KERNEL_VERSIONS 1
#else
#define SURGE_MOC_KERNEL_VERSIONS 0
#endif

namespace surge {

namespace {

// One interior point i: the characteristics C_P (from i − 1) and C_M (from i + 1), and with friction
// the impedances B_P = B + R|Q_{i−1}| + R_lin and B_M = B + R|Q_{i+1}| + R_lin of the semi-implicit form.
struct CharacteristicFeet {
  double plus, minus, plusImpedance, minusImpedance;
};

// std::fma is one rounding on every instruction set (an instruction with FMA, glibc's exact fma()
// without), so the versions stay bitwise identical; the build has -ffp-contract=off, so no other
// operation is fused behind our back.
template <MocSteadyFriction kFriction, bool kUnsteady>
[[gnu::always_inline]] inline CharacteristicFeet characteristicFeet(int i, double B, double quadratic,
                                                                    double frozenBase, const double* __restrict H,
                                                                    const double* __restrict Q,
                                                                    const double* __restrict J,
                                                                    const double* __restrict F) {
  CharacteristicFeet feet{std::fma(B, Q[i - 1], H[i - 1]), std::fma(-B, Q[i + 1], H[i + 1]), B, B};
  if constexpr (kUnsteady) {
    feet.plus -= J[i - 1];
    feet.minus += J[i + 1];
  }
  if constexpr (kFriction == MocSteadyFriction::frozen) {
    feet.plusImpedance = std::fma(quadratic, std::abs(Q[i - 1]), frozenBase);
    feet.minusImpedance = std::fma(quadratic, std::abs(Q[i + 1]), frozenBase);
  } else if constexpr (kFriction == MocSteadyFriction::perPoint) {
    feet.plusImpedance = B + F[i - 1];
    feet.minusImpedance = B + F[i + 1];
  }
  return feet;
}

template <bool kEnvelope>
[[gnu::always_inline]] inline void storePoint(int i, double head, double flow, double* __restrict Hn,
                                              double* __restrict Qn, double* __restrict highest,
                                              double* __restrict lowest) {
  Hn[i] = head;
  Qn[i] = flow;
  if constexpr (kEnvelope) {
    highest[i] = head > highest[i] ? head : highest[i];
    lowest[i] = head < lowest[i] ? head : lowest[i];
  }}

// With friction every point divides, Q_P = (C_P − C_M)/(B_P + B_M), and a double division takes about
// two cycles per element whatever the vector width on some cores (docs/performance.md §Kernels).
// Points j and k = j + 8 share one: with D = B_P + B_M and N = C_P − C_M, r = 1/(D_j D_k),
// Q_j = N_j D_k r and Q_k = N_k D_j r. Four roundings instead of one (relative error ≤ 4·2⁻⁵³ ≈
// 4.4e-16), the same scheme. D is at least 2B > 0, and D_j D_k stays far from overflow for any
// physical pipe (B < 1e9 s/m²). Without friction D = 2B is a constant and the kernel multiplies by
// 0.5/B.
template <MocSteadyFriction kFriction, bool kUnsteady, bool kEnvelope>
[[gnu::always_inline]] inline void mocInteriorBody(int n, double B, double quadratic, double linear,
                                                   const double* __restrict H, const double* __restrict Q,
                                                   const double* __restrict J, const double* __restrict F,
                                                   double* __restrict Hn, double* __restrict Qn,
                                                   double* __restrict highest, double* __restrict lowest) {
  if constexpr (kFriction == MocSteadyFriction::none) {
    for (int i = 1; i < n; ++i) {
      double Cp = H[i - 1] + B * Q[i - 1];
      double Cm = H[i + 1] - B * Q[i + 1];
      if constexpr (kUnsteady) {
        Cp -= J[i - 1];
        Cm += J[i + 1];
      }
      storePoint<kEnvelope>(i, 0.5 * (Cp + Cm), (Cp - Cm) * (0.5 / B), Hn, Qn, highest, lowest);
    }
  } else {
    const double frozenBase = B + linear;
    // Q_j and Q_k from one division; the head from the C+ characteristic.
    auto pair = [&](int j, int k) {
      const CharacteristicFeet a = characteristicFeet<kFriction, kUnsteady>(j, B, quadratic, frozenBase, H, Q, J, F);
      const CharacteristicFeet b = characteristicFeet<kFriction, kUnsteady>(k, B, quadratic, frozenBase, H, Q, J, F);
      const double Da = a.plusImpedance + a.minusImpedance;
      const double Db = b.plusImpedance + b.minusImpedance;
      const double shared = 1.0 / (Da * Db);
      const double qa = ((a.plus - a.minus) * Db) * shared;
      const double qb = ((b.plus - b.minus) * Da) * shared;
      storePoint<kEnvelope>(j, std::fma(-a.plusImpedance, qa, a.plus), qa, Hn, Qn, highest, lowest);
      storePoint<kEnvelope>(k, std::fma(-b.plusImpedance, qb, b.plus), qb, Hn, Qn, highest, lowest);
    };
    // Blocks of 16 points, each point paired with the one 8 further on: one vector of eight pairs,
    // and the kernel still walks the pipe once, front to back. (Pairs half a pipe apart, tried first,
    // made twice the memory streams and were slower than a division per point once the convolution's
    // state had pushed the pipe out of L1.) The pairing depends on n only, never on the instruction
    // set, so every version rounds alike.
    const int interior = n - 1, blocked = interior / 16 * 16;
    for (int block = 1; block < 1 + blocked; block += 16) {
      for (int lane = 0; lane < 8; ++lane) pair(block + lane, block + lane + 8);
    }
    // The last interior % 16 points divide alone (short pipes, 10–20 reaches, are mostly this loop).
    for (int i = 1 + blocked; i < n; ++i) {
      const CharacteristicFeet a = characteristicFeet<kFriction, kUnsteady>(i, B, quadratic, frozenBase, H, Q, J, F);
      const double q = (a.plus - a.minus) / (a.plusImpedance + a.minusImpedance);
      storePoint<kEnvelope>(i, std::fma(-a.plusImpedance, q, a.plus), q, Hn, Qn, highest, lowest);
    }
  }
}

// The versions, written out rather than left to target_clones (SURGE_HOT_LOOP): its AVX2 clone has no
// FMA (std::fma would be a call there), and a test can call each version and compare the bits
// (tests/unit/moc_interior_kernel_test.cpp).
#define SURGE_MOC_INTERIOR_VERSION(name, attributes)                                                            \
  template <MocSteadyFriction kFriction, bool kUnsteady, bool kEnvelope>                                       \
  attributes void name(int n, double B, double quadratic, double linear, const double* __restrict H,              \
                       const double* __restrict Q, const double* __restrict J, const double* __restrict F,          \
                       double* __restrict Hn, double* __restrict Qn, double* __restrict highest,                    \
                       double* __restrict lowest) {                                                                 \
    mocInteriorBody<kFriction, kUnsteady, kEnvelope>(n, B, quadratic, linear, H, Q, J, F, Hn, Qn, highest, lowest); \
  }

SURGE_MOC_INTERIOR_VERSION(mocInteriorBaseline, )
#if SURGE_MOC_KERNEL_VERSIONS
SURGE_MOC_INTERIOR_VERSION(mocInteriorAvx2Fma, __attribute__((target("avx2,fma"))))
// "fma" too: AVX-512F alone has fused multiply-adds for 512-bit vectors only, and without the 256- and
// 128-bit ones GCC leaves the loops' remainders scalar.
SURGE_MOC_INTERIOR_VERSION(mocInteriorAvx512, __attribute__((target("avx512f,avx2,fma"))))
#endif
#undef SURGE_MOC_INTERIOR_VERSION

template <MocSteadyFriction kFriction, bool kUnsteady, bool kEnvelope>
MocInteriorKernel version(InstructionSet set) {
#if SURGE_MOC_KERNEL_VERSIONS
  if (set == InstructionSet::avx512) return &mocInteriorAvx512<kFriction, kUnsteady, kEnvelope>;
  if (set == InstructionSet::avx2Fma) return &mocInteriorAvx2Fma<kFriction, kUnsteady, kEnvelope>;
#else
  (void)set;
#endif
  return &mocInteriorBaseline<kFriction, kUnsteady, kEnvelope>;
}

template <MocSteadyFriction kFriction>
MocInteriorKernel version(bool unsteady, bool envelope, InstructionSet set) {
  if (unsteady) return envelope ? version<kFriction, true, true>(set) : version<kFriction, true, false>(set);
  return envelope ? version<kFriction, false, true>(set) : version<kFriction, false, false>(set);
}

}  // namespace

bool instructionSetAvailable(InstructionSet set) {
  if (set == InstructionSet::baseline) return true;
#if SURGE_MOC_KERNEL_VERSIONS
  __builtin_cpu_init();
  const bool avx2Fma = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return set == InstructionSet::avx512 ? avx2Fma && __builtin_cpu_supports("avx512f") : avx2Fma;
#else
  return false;
#endif
}

InstructionSet widestInstructionSet() {
  static const InstructionSet widest = instructionSetAvailable(InstructionSet::avx512)    ? InstructionSet::avx512
                                       : instructionSetAvailable(InstructionSet::avx2Fma) ? InstructionSet::avx2Fma
                                                                                          : InstructionSet::baseline;
  return widest;
}

MocInteriorKernel mocInteriorKernel(MocSteadyFriction friction, bool unsteady, bool envelope, InstructionSet set) {
  switch (friction) {
    case MocSteadyFriction::none: return version<MocSteadyFriction::none>(unsteady, envelope, set);
    case MocSteadyFriction::frozen: return version<MocSteadyFriction::frozen>(unsteady, envelope, set);
    case MocSteadyFriction::perPoint: break;
  }
  return version<MocSteadyFriction::perPoint>(unsteady, envelope, set);
}

}  // namespace surge
