// The corrected-SPH segment on the seed's rig without friction (physics.md §5, §7 oracles 1 and 5;
// docs/sph.md): reservoir → 15.22 m pipe → dead end closed instantly at t = 0. Exact valve head:
// H_R ± cU0/g in plateaus of 2L/c. The driver here is the smallest pair of nodes (reservoir: H = H_R;
// dead end: Q_in = 0, H = C), coupled only through the end relations, as the simulation couples them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "segment/sph_segment.hpp"
#include "copy_of.hpp"

namespace surge {
namespace {

struct SeedRig {
  double length = 15.22, waveSpeed = 1250.0, diameter = 0.02, gravity = 9.806;
  double reservoirHead = 46.14, velocity = 0.2282;
  double area() const { return std::numbers::pi * diameter * diameter / 4.0; }
  double joukowsky() const { return waveSpeed * velocity / gravity; }  // 29.09 m
  double period() const { return 4.0 * length / waveSpeed; }           // 0.0487 s
};

// The seed's Courant number: the characteristic foot falls just inside the first reach.
constexpr double kSeedCourant = 0.994;

SphSegment closedPipe(const SeedRig& rig, int reaches, double courant, const SphSettings& settings) {
  SphSegmentParameters p;
  p.reaches = reaches;
  p.dx = rig.length / reaches;
  p.dt = courant * p.dx / rig.waveSpeed;
  p.waveSpeed = rig.waveSpeed;
  p.area = rig.area();
  p.gravity = rig.gravity;
  p.impedance = rig.waveSpeed / (rig.gravity * rig.area());
  p.settings = settings;
  return SphSegment(p, nullptr, rig.reservoirHead, rig.reservoirHead, rig.velocity * rig.area());
}

void stepClosed(SphSegment& segment, double reservoirHead) {
  const EndRelation start = segment.startRelation(), end = segment.endRelation();
  segment.advance({reservoirHead, (start.C - reservoirHead) / start.B}, {end.C, 0.0});
}

double energy(const SphSegment& segment, const SeedRig& rig, double dx) {
  // ∫ ((g/c)² (H − H_R)² + U²) dx, trapezoidal over the particles: elastic plus kinetic energy per
  // unit ρA/2 (physics.md §7.5 prints g H'²/c², which is not an energy: it lacks a factor g).
  double sum = 0.0;
  const int n = segment.points() - 1;
  for (int i = 0; i <= n; ++i) {
    const double deviation = segment.heads()[i] - rig.reservoirHead, u = segment.flows()[i] / rig.area();
    sum += (i == 0 || i == n ? 0.5 : 1.0) *
           (rig.gravity * rig.gravity * deviation * deviation / (rig.waveSpeed * rig.waveSpeed) + u * u) * dx;
  }
  return sum;
}

// A run is "unstable" once the valve head leaves H_R ± 3 cU0/g: the exact solution stays within
// ± cU0/g, and a stable run's worst dispersive overshoot (the one-step start-up spike of symplectic
// Euler at the closure, 1.40 cU0/g) stays well inside 3.
constexpr double kInstabilityBound = 3.0;

struct RunResult {
  long stepsToInstability = -1;  // −1: stayed bounded
  double relativeL2 = 0.0;       // valve head vs the exact square wave
  std::vector<double> energyAtPeriods;
};

RunResult runClosure(const SphSettings& settings, int reaches, double courant, double periods, bool recordEnergy) {
  const SeedRig rig;
  SphSegment segment = closedPipe(rig, reaches, courant, settings);
  const double dx = rig.length / reaches, dt = courant * dx / rig.waveSpeed;
  const long steps = std::lround(periods * rig.period() / dt);
  RunResult result;
  double error2 = 0.0, reference2 = 0.0;
  int nextPeriod = 1;
  for (long n = 1; n <= steps; ++n) {
    stepClosed(segment, rig.reservoirHead);
    const double t = n * dt;
    const bool high = static_cast<long>(std::floor(t / (0.5 * rig.period()))) % 2 == 0;
    const double exact = rig.reservoirHead + (high ? rig.joukowsky() : -rig.joukowsky());
    const double head = segment.endHead();
    if (!(std::abs(head - rig.reservoirHead) < kInstabilityBound * rig.joukowsky())) {
      result.stepsToInstability = n;
      return result;
    }
    error2 += (head - exact) * (head - exact);
    reference2 += exact * exact;
    if (recordEnergy && t >= nextPeriod * rig.period()) {
      result.energyAtPeriods.push_back(energy(segment, rig, dx));
      ++nextPeriod;
    }
  }
  result.relativeL2 = std::sqrt(error2 / reference2);
  return result;
}

SphSettings withIntegrator(SphIntegrator integrator, double alpha) {
  SphSettings settings;
  settings.integrator = integrator;
  settings.alpha = alpha;
  settings.force = true;  // the tests probe both sides of the limits
  return settings;
}

TEST(SphSegment, SteadyStateWithFrictionIsHeldExactly) {
  // A linear head profile with uniform flow is a discrete steady state: the CSPM gradient of a linear
  // H is exact and the semi-implicit friction returns Q unchanged. Only round-off may move it.
  const SeedRig rig;
  SphSegmentParameters p;
  p.reaches = 100;
  p.dx = rig.length / p.reaches;
  p.dt = kSeedCourant * p.dx / rig.waveSpeed;
  p.waveSpeed = rig.waveSpeed;
  p.area = rig.area();
  p.gravity = rig.gravity;
  p.impedance = rig.waveSpeed / (rig.gravity * rig.area());
  p.steadyFriction.kind = SteadyFrictionKind::frozen;
  p.steadyFriction.frozen.quadratic = 1.0e5;  // F = R|Q| per reach, s/m²
  const double flow = rig.velocity * rig.area();
  const double lossPerReach = p.steadyFriction.frozen.quadratic * flow * flow;
  const double endHead = rig.reservoirHead - p.reaches * lossPerReach;
  SphSegment segment(p, nullptr, rig.reservoirHead, endHead, flow);
  for (int n = 0; n < 2000; ++n) {
    const EndRelation start = segment.startRelation(), end = segment.endRelation();
    // Reservoir at the start; the end node draws the steady flow: H = C − B·Q.
    segment.advance({rig.reservoirHead, (start.C - rig.reservoirHead) / start.B}, {end.C - end.B * flow, flow});
  }
  for (int i = 0; i <= p.reaches; ++i) {
    EXPECT_NEAR(segment.heads()[i], rig.reservoirHead - i * lossPerReach, 1e-9) << i;
    EXPECT_NEAR(segment.flows()[i], flow, 1e-15) << i;
  }
}

TEST(SphSegment, ValveHeadConvergesToTheSquareWave) {
  // (a) Relative L2 of the valve head over 1 s (≈ 20 periods) at Δx = 0.04, 0.02, 0.01 m with the
  // default settings. A captured discontinuity converges slowly: the viscosity ν = αch/2 ∝ Δx smears
  // a front to a width ∝ √(νt) ∝ Δx^½, and the L2 of a smeared step scales as √width, so order ¼ is
  // the expected rate (physics.md §5 probe: 0.124, 0.104, 0.088). The band [0.15, 0.5] admits that
  // rate and rejects both stagnation and an implausible first-order claim.
  const SphSettings settings;  // symplectic Euler, α = 0.8
  const SeedRig rig;
  std::vector<double> errors;
  for (double dx : {0.04, 0.02, 0.01}) {
    const int reaches = static_cast<int>(std::lround(rig.length / dx));
    const RunResult result = runClosure(settings, reaches, kSeedCourant, 1.0 / rig.period(), false);
    ASSERT_EQ(result.stepsToInstability, -1) << dx;
    errors.push_back(result.relativeL2);
    ::testing::Test::RecordProperty("relative_l2_dx_" + std::to_string(dx).substr(0, 4), std::to_string(result.relativeL2));
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  const double order = std::log2(errors[0] / errors[2]) / 2.0;
  ::testing::Test::RecordProperty("observed_order", std::to_string(order));
  EXPECT_GT(order, 0.15);
  EXPECT_LT(order, 0.5);
}

TEST(SphSegment, BoundedAndEnergyNonIncreasingOverHundredPeriods) {
  // (b) With the valve closed and no friction the exact energy is constant; the scheme only removes
  // it (viscosity on approaching pairs; the end relations interpolate between particles at Cr < 1).
  // Sampled at period boundaries it must never grow: no tolerance, since the decrease per period
  // (viscosity at every front passage) is far above round-off and symplectic Euler's bounded
  // modified-energy oscillation does not accumulate over periods.
  for (SphIntegrator integrator : {SphIntegrator::symplectic_euler, SphIntegrator::ssp_rk3}) {
    const RunResult result = runClosure(withIntegrator(integrator, 0.8), 761, kSeedCourant, 100.0, true);
    ASSERT_EQ(result.stepsToInstability, -1) << sphIntegratorName(integrator);
    ASSERT_GE(result.energyAtPeriods.size(), 99u);
    for (std::size_t k = 1; k < result.energyAtPeriods.size(); ++k) {
      EXPECT_LE(result.energyAtPeriods[k], result.energyAtPeriods[k - 1])
          << sphIntegratorName(integrator) << " period " << k;
    }
  }
}

TEST(SphSegment, ForwardEulerIsDetectedUnstable) {
  // (c) The seed's integrator: H and Q both from the old level. physics.md §5 predicts |G| > 1 for
  // every α at Cr = 0.994; measured blow-up within 76–201 steps for α = 0 … 2 at Δx = 0.02 m.
  for (double alpha : {0.0, 0.8, 2.0}) {
    const RunResult result = runClosure(withIntegrator(SphIntegrator::forward_euler, alpha), 761, kSeedCourant, 1.0, false);
    EXPECT_NE(result.stepsToInstability, -1) << alpha;
    EXPECT_LT(result.stepsToInstability, 1000) << alpha;
  }
  EXPECT_TRUE(sphStabilityProblem(SphSettings{.integrator = SphIntegrator::forward_euler}, kSeedCourant).has_value());
}

// Largest α (at Cr) that stays bounded for `periods`, by bisection in [low, high].
double bisectAlphaEdge(SphIntegrator integrator, double courant, double low, double high, double periods) {
  for (int iteration = 0; iteration < 8; ++iteration) {
    const double middle = 0.5 * (low + high);
    const bool bounded = runClosure(withIntegrator(integrator, middle), 761, courant, periods, false).stepsToInstability == -1;
    (bounded ? low : high) = middle;
  }
  return low;
}

TEST(SphSegment, MeasuredStabilityLimitsInAlphaTimesCourant) {
  // (d) The limits sphStabilityProblem uses: bounded over 20 periods at the limit, blown up within
  // 5 periods 10 % above it (measured: above the edge the odd–even mode grows within ~100 steps),
  // and the bisected edge lies between the limit and 10 % above it, at two Courant numbers (the
  // edge is a function of α·Cr alone).
  struct Case {
    SphIntegrator integrator;
    double limit;
  };
  for (const Case& c : {Case{SphIntegrator::symplectic_euler, kSymplecticEulerAlphaCourantLimit},
                        Case{SphIntegrator::ssp_rk3, kSspRk3AlphaCourantLimit}}) {
    const char* name = sphIntegratorName(c.integrator);
    EXPECT_EQ(runClosure(withIntegrator(c.integrator, c.limit / kSeedCourant), 761, kSeedCourant, 20.0, false)
                  .stepsToInstability,
              -1)
        << name;
    EXPECT_NE(runClosure(withIntegrator(c.integrator, 1.1 * c.limit / kSeedCourant), 761, kSeedCourant, 5.0, false)
                  .stepsToInstability,
              -1)
        << name;
    for (double courant : {kSeedCourant, 0.5}) {
      const double edge = courant * bisectAlphaEdge(c.integrator, courant, c.limit / courant, 1.2 * c.limit / courant, 5.0);
      ::testing::Test::RecordProperty(std::string(name) + "_edge_alpha_courant_at_cr_" + std::to_string(courant).substr(0, 5),
                                      std::to_string(edge));
      EXPECT_GE(edge, c.limit) << name << " Cr " << courant;
      EXPECT_LE(edge, 1.1 * c.limit) << name << " Cr " << courant;
    }
  }
}

TEST(SphSegment, SymplecticEulerWithoutViscosityGrows) {
  // The lower limit: at α = 0 nothing damps the odd–even mode, which the one-sided end stencils
  // excite; measured blow-up at t = 0.76 s (≈ 16 periods). Just above the minimum α·Cr it stays
  // bounded for 100 periods.
  const RunResult inviscid = runClosure(withIntegrator(SphIntegrator::symplectic_euler, 0.0), 761, kSeedCourant, 30.0, false);
  EXPECT_NE(inviscid.stepsToInstability, -1);
  const RunResult minimal = runClosure(
      withIntegrator(SphIntegrator::symplectic_euler, kMinimumAlphaCourant / kSeedCourant), 761, kSeedCourant, 100.0, false);
  EXPECT_EQ(minimal.stepsToInstability, -1);
}

TEST(SphSegment, SmoothingKeepsConstantsAndEnds) {
  const SeedRig rig;
  SphSegment segment = closedPipe(rig, 50, kSeedCourant, SphSettings{});
  stepClosed(segment, rig.reservoirHead);
  const double endFlow = segment.endFlow();
  const std::vector<double> before = testing::copyOf(segment.flows());
  segment.smoothFlow();
  EXPECT_EQ(segment.endFlow(), endFlow);
  EXPECT_EQ(segment.startFlow(), before.front());
  // Far from the front the flow is uniform, and the function estimate is exact for constants.
  EXPECT_NEAR(segment.flows()[10], before[10], 1e-15);
  // Next to the closed end the front is smoothed: the flow there moves towards its neighbours' mean.
  EXPECT_NE(segment.flows()[49], before[49]);
}

TEST(SphSegment, RejectsUnstableSettingsUnlessForced) {
  const SeedRig rig;
  SphSettings settings;
  settings.integrator = SphIntegrator::forward_euler;
  EXPECT_THROW(closedPipe(rig, 50, kSeedCourant, settings), std::invalid_argument);
  settings.force = true;
  EXPECT_NO_THROW(closedPipe(rig, 50, kSeedCourant, settings));
  EXPECT_THROW(closedPipe(rig, 50, 1.01, SphSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace surge
