// The MOC interior update of one step (every point but the two ends), compiled once per instruction
// set and chosen at run time. The versions that fuse their multiply-adds (AVX2 + FMA, AVX-512, and
// the baseline where the target has a fast FMA, as aarch64) round every operation the same way, so
// which one runs changes the speed, never the bits. The unfused baseline of x86-64 processors
// without FMA rounds each multiply-add twice: the same scheme, results within a few units in the
// last place per step (tests/unit/moc_interior_kernel_test.cpp).
#pragma once

#include "friction/steady_friction.hpp"
#include "util/instruction_set.hpp"

namespace surge {

// How the steady friction enters (SteadyFrictionKind): none; the frozen law R|Q| + R_lin evaluated at
// each foot; quasi-steady, its impedance per point precomputed in F.

// n reaches, points 0…n; writes Hn, Qn at points 1…n−1 and nothing else. J (unsteady head loss per
// point) may be null unless `unsteady`; F only for quasi; highest/lowest (the running envelope)
// only for `envelope`, which folds in the old level's head and then the new one at 1…n−1, two steps'
// extremes in one pass (MocSegment runs it every other step). No output array may overlap an input
// (they are __restrict).
using MocInteriorKernel = void (*)(int n, double B, double quadratic, double linear, const double* H, const double* Q,
                                   const double* J, const double* F, double* Hn, double* Qn, double* highest,
                                   double* lowest);

MocInteriorKernel mocInteriorKernel(SteadyFrictionKind friction, bool unsteady, bool envelope, InstructionSet set);

// The same update for a segment that keeps one time level in place of two (MocSegment): the new
// level is written kMocInPlaceShift points below the old one (Hn = H − 24, Qn = Q − 24) by a sweep
// up the pipe, above it (Hn = H + 24) by a sweep down, which each overwrite only old points that
// no later block reads. 24: more than a 16-point block's feet reach (block − 1 … block + 16), so a
// block never overwrites what it reads itself, and whole cache lines, so that the new level's
// vector stores start on lines as the old level's did. Steady friction (frozen or quasi-steady)
// without unsteady friction, whose update needs both levels' flows; null for `none`, whose loop has
// no blocks (a pipe without friction keeps two levels). The same bits as mocInteriorKernel for
// every version (tests/unit/moc_interior_kernel_test.cpp; the AVX-512 one only where it runs).
enum class MocSweep { ascending, descending };
inline constexpr int kMocInPlaceShift = 24;
MocInteriorKernel mocInteriorKernelInPlace(SteadyFrictionKind friction, bool envelope, MocSweep sweep, InstructionSet set);

}  // namespace surge
