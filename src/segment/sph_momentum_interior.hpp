// The momentum update of an SPH pipe's interior particles at the default stencil (K = 2), the loop
// that carries most of an SPH step (docs/sph.md §Momentum, docs/performance.md §Kernels). It has three
// versions that compute the same bits: the portable loop, auto-vectorised for AVX-512, AVX2 and
// baseline x86-64 (SURGE_HOT_LOOP), and explicit AVX-512 and AVX2 ones. GCC compiles the viscosity's
// max(Q_l − Q_r, 0) in the portable loop as a compare and a masked move, two of the loop's ~30
// vector instructions per eight particles where one vmaxpd does; the explicit version uses vmaxpd
// and otherwise the portable loop's operations in its order. The same bits also need the build's
// -ffp-contract=off (CMakeLists.txt, util/vector_clones.hpp): GCC treats the intrinsics' multiplies
// and adds as ordinary arithmetic and would otherwise fuse some of them, differently in each version.
#pragma once

#include "friction/steady_friction.hpp"
#include "util/instruction_set.hpp"

namespace surge {

// max(x, 0) in the select form: x when x > 0, else +0 (also for −0 and NaN). vmaxpd(x, 0) returns
// exactly this (its second operand unless the first is greater).
inline double sphPositivePart(double x) { return x > 0.0 ? x : 0.0; }

// Monaghan viscosity (seed eqs. 15–16) between particle l and particle r = l + k on its right, per
// unit Δt, as a flow rate: the pair is "approaching" (U_lr x_lr < 0) when Q_l > Q_r, and then
//   Δt·A·Π-term = v_k (α c δ + β h δ²/(kΔx A)) Δt,  δ = Q_l − Q_r,  v_k = V|∂W/∂x|/(kΔx);
// l loses it and r gains it (antisymmetric: momentum conserved). Otherwise 0.
inline double sphPairViscousFlux(double left, double right, double linear, double quadratic) {
  const double approach = sphPositivePart(left - right);
  return approach * (linear + quadratic * approach);
}

// The stage's constants. The CSPM interior gradient row is antisymmetric, so the gradient is
// w1 (f_{i+1} − f_{i−1}) + w2 (f_{i+2} − f_{i−2}); linearK, quadraticK: the artificial viscosity's
// pair coefficients k apart (αc v_k Δt and βh v_k Δt/(kΔx A)); frictionQuadratic, frictionLinear:
// the frozen steady law F = R|Q| + R_lin (frozen only); a, b: the blend out = a·base + b·next with the
// stage's base level (ignored for a plain stage, a = 0 and b = 1).
struct SphMomentumCoefficients {
  double w1 = 0.0, w2 = 0.0;
  double linear1 = 0.0, linear2 = 0.0, quadratic1 = 0.0, quadratic2 = 0.0;
  double momentumRate = 0.0;    // Δt gA, times the head gradient
  double unsteadyRate = 0.0;    // Δt gA / Δx, times the unsteady head loss per reach
  double frictionFactor = 0.0;  // Δt gA / Δx, times the steady friction impedance
  double frictionQuadratic = 0.0, frictionLinear = 0.0;
  double a = 0.0, b = 1.0;
};

// Writes out[i] for particles first..last (first ≥ 2, last + 2 ≤ the last particle): the new flow
// from heads H and flows Q of the stage's level. J: unsteady head loss per particle (only if the
// version is unsteady); F: steady friction impedance per particle (quasi-steady only); base: the
// blend's level (only if not plain). No output may overlap an input.
using SphMomentumInterior = void (*)(const SphMomentumCoefficients& c, int first, int last, const double* J,
                                     const double* F, const double* H, const double* Q, const double* base,
                                     double* out);

// The version for the stage: steady friction `friction`, unsteady friction or not, plain (a whole
// step, a = 0 and b = 1: forward and symplectic Euler) or blended (SSP-RK3's later stages),
// quadratic viscosity (β ≠ 0) or linear; `set` picks the loop: baseline the portable one
// (auto-vectorised, SURGE_HOT_LOOP), avx2Fma or avx512 the explicit AVX2 or AVX-512 one, which only a
// processor with that instruction set may run (instructionSetAvailable). SPH segments run the
// widest (widestInstructionSet).
SphMomentumInterior sphMomentumInterior(SteadyFrictionKind friction, bool unsteady, bool plain, bool quadratic,
                                        InstructionSet set);

}  // namespace surge
