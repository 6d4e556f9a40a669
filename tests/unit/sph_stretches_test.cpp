// An SPH pipe of more than one stretch (256 interior particles) at the default stencil, stepped with
// symplectic Euler, with convolution friction, runs its quasi-steady lookup, momentum,
// continuity and convolution update stretch by stretch, every other step backward
// (SphSegment::symplecticEulerInStretches). It must give the bits of one pass of each stage over the
// whole pipe, which is what the same segment does with `stretches` off.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "friction/friction_factor_table.hpp"
#include "segment/sph_segment.hpp"
#include "stretch_comparison.hpp"

namespace surge {
namespace {

using testing::sameBits;
using Unsteady = testing::StretchedUnsteady;

std::string caseName(int reaches, SteadyFrictionKind steady, Unsteady unsteady, SphIntegrator integrator) {
  return std::to_string(reaches) + " reaches, " + testing::steadyFrictionName(steady) + ", " +
         testing::stretchedUnsteadyName(unsteady) + ", " + sphIntegratorName(integrator);
}

// The rig's pipe (d = 20 mm, c = 1250 m/s, Δx = 2 cm, Cr = 0.994) with Kagawa's 10 terms or the
// instantaneous-acceleration model, on quasi-steady λ, a frozen law or none; 200 steps with end
// states that change every step, so that the history, the viscosity (pairs approaching and not) and
// both directions see real work. Reaches around the 256-particle stretches: a last stretch of 1, 2,
// 3, 4, 6, 7, 8 and 9 particles, where the momentum's boundary particle n − 1, the continuity's lag
// of two and the backward update's start seven particles in (fewer than seven: left to the stretch
// below) fall on the stretch's first particles; and the rig's 761. The convolution runs in every version this processor has. SSP-RK3 never goes in stretches;
// it is here to check that the rule says so. One call, one case.
void compareStretchedWithWhole(int reaches, SteadyFrictionKind steady, Unsteady unsteady, SphIntegrator integrator,
                               InstructionSet version) {
  SCOPED_TRACE(caseName(reaches, steady, unsteady, integrator) + ", update " + instructionSetName(version));
  const double flow = 7.17e-5, gravity = 9.81;
  const double dx = 0.02, waveSpeed = 1250.0, area = std::numbers::pi * 0.01 * 0.01, dt = 0.994 * dx / waveSpeed;
  static const auto table = std::make_shared<const FrictionFactorTable>(0.05);
  SphSegmentParameters parameters;
  parameters.reaches = reaches;
  parameters.dx = dx;
  parameters.dt = dt;
  parameters.waveSpeed = waveSpeed;
  parameters.area = area;
  parameters.gravity = gravity;
  parameters.impedance = waveSpeed / (gravity * area);
  parameters.steadyFriction.kind = steady;
  parameters.steadyFriction.frozen = {1.2e9, 3e3};
  parameters.steadyFriction.quasi = {2.0e3, 6.4e7, table};
  parameters.settings.integrator = integrator;
  const int points = reaches + 1;
  auto friction = [&] {
    return testing::stretchedUnsteadyFriction(unsteady, version, points, waveSpeed, dx, dt, area);
  };
  SphSegment stretched(parameters, friction(), 46.14, 46.0, flow);
  parameters.stretches = false;
  SphSegment whole(parameters, friction(), 46.14, 46.0, flow);
  // The rule: symplectic Euler, more than one stretch, and a convolution.
  const bool expected =
      integrator == SphIntegrator::symplectic_euler && reaches - 1 > 256 && unsteady == Unsteady::convolution;
  ASSERT_EQ(stretched.stepsInStretches(), expected);
  ASSERT_FALSE(whole.stepsInStretches());
  testing::RandomEndStates ends(reaches, flow);
  for (int step = 0; step < 200; ++step) {
    const auto [start, end] = ends.next();
    stretched.advance(start, end);
    whole.advance(start, end);
    ASSERT_TRUE(sameBits(stretched.heads().data(), whole.heads().data(), points)) << "heads, step " << step;
    ASSERT_TRUE(sameBits(stretched.flows().data(), whole.flows().data(), points)) << "flows, step " << step;
    if (unsteady != Unsteady::none) {
      ASSERT_TRUE(sameBits(stretched.unsteadyFriction()->headLoss(), whole.unsteadyFriction()->headLoss(), points))
          << "unsteady loss, step " << step;
    }
  }
  // The run did something: the flow mid-pipe left its initial value.
  EXPECT_NE(stretched.flows()[points / 2], flow);
}

TEST(SphStretches, GiveTheBitsOfOnePassOfEachStageOverTheWholePipe) {
  const std::vector<InstructionSet> versions = testing::availableInstructionSets();
  for (const int reaches : {8, 255, 256, 257, 258, 259, 260, 261, 263, 264, 265, 266, 511, 512, 513, 514, 761}) {
    for (const SteadyFrictionKind steady :
         {SteadyFrictionKind::quasi, SteadyFrictionKind::frozen, SteadyFrictionKind::none}) {
      for (const Unsteady unsteady : {Unsteady::convolution, Unsteady::instantaneous, Unsteady::none}) {
        for (const InstructionSet version : versions) {
          // Every version of the convolution's update; the other models have one.
          if (unsteady != Unsteady::convolution && version != versions.front()) continue;
          compareStretchedWithWhole(reaches, steady, unsteady, SphIntegrator::symplectic_euler, version);
          if (::testing::Test::HasFatalFailure()) return;
        }
      }
    }
  }
  compareStretchedWithWhole(761, SteadyFrictionKind::quasi, Unsteady::convolution, SphIntegrator::ssp_rk3,
                            versions.back());
}

}  // namespace
}  // namespace surge
