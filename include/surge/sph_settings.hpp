// Options of the corrected-SPH (CSPM) segment solver (docs/sph.md) and the check that a combination
// of integrator, artificial viscosity and Courant number lies inside the measured stable range.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace surge {

// How the semi-discrete particle equations advance one step (docs/sph.md §Integrators).
//   forward_euler     the seed's scheme: H and Q both from the old level. Unstable at every α for
//                     Cr near 1 (physics.md §5); kept only to reproduce the seed, requires `force`.
//   symplectic_euler  Q first from the old level, then H from the new Q: one stage, stable.
//   ssp_rk3           Shu–Osher three-stage strong-stability-preserving Runge–Kutta: three stages.
enum class SphIntegrator { forward_euler, symplectic_euler, ssp_rk3 };

const char* sphIntegratorName(SphIntegrator integrator);
std::optional<SphIntegrator> sphIntegratorFromName(const std::string& name);
std::vector<std::string> knownSphIntegratorNames();

struct SphSettings {
  // ψ, smoothing length h = ψ Δx. 1.4 is the seed's value: the cubic spline's support 2h = 2.8 Δx
  // reaches the neighbours i ± 1, i ± 2 (physics.md §5), the smallest support with two neighbours
  // per side, which keeps the CSPM end stencils well conditioned.
  double smoothingRatio = 1.4;
  // Monaghan's linear artificial-viscosity coefficient (seed eq. 15). 0.8 is the seed's own
  // reduced value: it removes the first-peak dispersion overshoot best among the seed's choices
  // (physics.md §5 probe: first peak 76.4 m vs exact 75.23 m) and α·Cr = 0.80 is well inside the
  // measured stable range of both stable integrators (docs/sph.md §Stability).
  double alpha = 0.8;
  // Monaghan's quadratic coefficient; the seed uses 0. It exists to stop particle interpenetration,
  // which cannot happen with fixed collocation particles, so there is no reason to turn it on.
  double beta = 0.0;
  // Symplectic Euler: stable (unlike the seed's forward Euler), a single stage per step so it costs
  // what forward Euler costs, and at α = 0 it conserves a discrete energy instead of drifting.
  SphIntegrator integrator = SphIntegrator::symplectic_euler;
  // Run a combination outside the measured stable range anyway (reproducing the seed, studies).
  bool force = false;
  // Steps around a valve maneuver during which the simulation applies SphSegment::smoothFlow()
  // (seed §6). 0 by default so that results are the scheme's own; the seed used 7 + 2 + 7.
  int presmoothingSteps = 0;
};

// Stable range in α·Cr of the two stable integrators, measured by direct runs of the seed's rig
// (instantaneous closure, frictionless, Δx = 0.02 m; docs/sph.md §Stability, reproduced by
// tests/verification/sph_segment_test.cpp). The blow-up edge scales exactly with α·Cr (same edge at
// Cr = 0.994, 0.5, 0.25): symplectic Euler 2.10–2.13, SSP-RK3 2.64–2.66. The limits below sit 5 %
// under those edges because the edge was measured on one flow and the viscosity switch (eq. 15)
// makes the scheme nonlinear. Below the minimum, the step operator with its end relations has
// spectral radius > 1 (at α = 0: boundary modes grow; symplectic Euler blows up within 16 periods).
// All of it was measured at the default smoothing ratio ψ = 1.4. Other ψ are accepted (the limits
// are not known there) but not covered: on the same rig at α·Cr = 0.8, symplectic Euler ran 1 s at
// ψ = 1.0 … 1.8 and diverged at ψ = 2.0 (after 0.086 s) and 2.5 (0.010 s); a failure's likely cause
// says so (Simulation).
inline constexpr double kMeasuredSmoothingRatio = 1.4;
inline constexpr double kSymplecticEulerAlphaCourantLimit = 2.0;
inline constexpr double kSspRk3AlphaCourantLimit = 2.5;
inline constexpr double kMinimumAlphaCourant = 0.05;

// A human-readable reason when `settings` at Courant number `courant` = cΔt/Δx is outside the
// measured stable range (or otherwise invalid), naming the limit; nullopt when it is fine.
// `force` does not silence the message: callers decide whether to proceed.
std::optional<std::string> sphStabilityProblem(const SphSettings& settings, double courant);

}  // namespace surge
