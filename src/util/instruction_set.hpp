// The instruction-set versions of the hot loops that fuse their multiply-adds (the MOC interior kernel,
// segment/moc_interior_kernel.hpp, and the convolution friction update's sum, friction/unsteady_friction.cpp,
// whose z_k are a multiply and an add in every version),
// and which of them runs. The versions that fuse (AVX2 + FMA, AVX-512, and the baseline where the
// target has a fast FMA, as aarch64) round every operation the same way, so which one runs changes the
// speed, never the bits; the unfused baseline of x86-64 processors without FMA rounds each multiply-add
// twice. One choice covers both loops: SURGE_MOC_KERNEL names it (docs/cli.md).
#pragma once

#include <cmath>  // FP_FAST_FMA, std::fma
#include <string>

// On x86-64 with GCC or Clang the AVX2 and AVX-512 versions are compiled in (with target attributes,
// whether or not SURGE_VECTOR_CLONES is on).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURGE_INSTRUCTION_SET_VERSIONS 1
#else
#define SURGE_INSTRUCTION_SET_VERSIONS 0
#endif

namespace surge {

// Whether the baseline versions fuse their multiply-adds: where the compilation target has a fast
// FMA (aarch64, or x86-64 built with -mfma), so that they round like the AVX2 and AVX-512 versions.
// GCC says so with FP_FAST_FMA; Clang defines only the target's macros (__FMA__, __ARM_FEATURE_FMA).
// Baseline x86-64 has no FMA instruction, and glibc's exact fma() there costs about 9 ns per point
// against 1 ns for the unfused loop, so it multiplies and adds (two roundings).
#if defined(FP_FAST_FMA) || defined(__FMA__) || defined(__ARM_FEATURE_FMA)
inline constexpr bool kBaselineFused = true;
#else
inline constexpr bool kBaselineFused = false;
#endif

// a·b + c: one rounding (std::fma) in the fused versions, two in the unfused baseline. The build has
// -ffp-contract=off, so the compiler never fuses on its own and each version rounds as written.
template <bool kFused>
[[gnu::always_inline]] inline double multiplyAdd(double a, double b, double c) {
  if constexpr (kFused) {
    return std::fma(a, b, c);
  } else {
    return a * b + c;
  }
}

// Baseline x86-64 (or the target's own), AVX2 with FMA, AVX-512.
enum class InstructionSet { baseline, avx2Fma, avx512 };

// The name SURGE_MOC_KERNEL uses for `set`: baseline, avx2 or avx512.
const char* instructionSetName(InstructionSet set);
// Whether `set` was compiled in (x86-64 with GCC or Clang) and this processor has it.
bool instructionSetAvailable(InstructionSet set);
// The widest available set no wider than `set` (a version the processor lacks would fault at its
// first instruction), and the widest of all.
InstructionSet widestAvailableUpTo(InstructionSet set);
InstructionSet widestInstructionSet();
// Whether the version for `set` rounds a·b + c once (std::fma) or twice.
bool fusesMultiplyAdds(InstructionSet set);

// The version that MOC pipes' interior kernel and every pipe's convolution friction run: the one the
// environment variable SURGE_MOC_KERNEL names (`baseline`, `avx2` or `avx512`; to check a version's
// whole-run results on a processor that would pick another), else the widest. A name that is
// unknown or unavailable here is ignored by this function; instructionSetRequestProblem() says what
// is wrong with it, and the command line refuses to run.
InstructionSet selectedInstructionSet();
// Empty when SURGE_MOC_KERNEL is unset, empty or names an available version; else the message.
std::string instructionSetRequestProblem();

}  // namespace surge
