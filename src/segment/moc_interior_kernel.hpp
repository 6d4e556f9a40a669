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

}  // namespace surge
