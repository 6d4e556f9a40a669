// A MOC pipe of more than one stretch (256 interior points) with convolution friction or quasi-steady
// λ runs its quasi-steady lookup, interior and convolution update stretch by stretch, every other
// step backward (MocSegment::advanceInStretches). It must give the bits of one pass of each over the
// whole pipe, which is what the same segment does with `stretches` off; for steady friction alone,
// with one time level (the default) and with two.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "friction/friction_factor_table.hpp"
#include "segment/moc_segment.hpp"
#include "stretch_comparison.hpp"

namespace surge {
namespace {

bool sameBits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

using Unsteady = testing::StretchedUnsteady;

std::string caseName(int reaches, SteadyFrictionKind steady, Unsteady unsteady, bool envelope) {
  return std::to_string(reaches) + " reaches, " + testing::steadyFrictionName(steady) + ", " +
         testing::stretchedUnsteadyName(unsteady) + (envelope ? ", envelope" : "");
}

// The rig's pipe (d = 20 mm, c = 1250 m/s, Δx = 2 cm, B = 3.25e6 s/m²) with Kagawa's 10 terms or the
// instantaneous-acceleration model, on quasi-steady λ, a frozen law or none; 200 steps with end
// states that change every step, so that the history and both directions see real work; with and
// without the envelope, which the kernel updates per stretch too. Reaches around the 256-point
// stretches and their 16-point blocks (a last stretch of 1, 2, 6, 7, 8, 15, 16 and 17 points), and
// the rig's 761. The convolution runs in every version this processor has (the interior kernel in
// the selected one): a stretch's bounds split the pipe into other blocks of the update than the
// whole pipe's, which must round alike. The envelope is compared at every step. One call, one case.
void compareStretchedWithWhole(int reaches, SteadyFrictionKind steady, Unsteady unsteady, bool envelope,
                               InstructionSet version, bool inPlace) {
  SCOPED_TRACE(caseName(reaches, steady, unsteady, envelope) + ", update " + instructionSetName(version) +
               (inPlace ? "" : ", two levels"));
  const double impedance = 3.25e6, flow = 7.17e-5;
  const double dx = 0.02, waveSpeed = 1250.0, area = std::numbers::pi * 0.01 * 0.01;
  static const auto table = std::make_shared<const FrictionFactorTable>(0.05);
  MocSegmentParameters parameters;
  parameters.reaches = reaches;
  parameters.impedance = impedance;
  parameters.steadyFriction.kind = steady;
  parameters.steadyFriction.frozen = {1.2e9, 3e3};
  parameters.steadyFriction.quasi = {2.0e3, 6.4e7, table};
  parameters.inPlace = inPlace;
  const int points = reaches + 1;
  auto friction = [&] {
    return testing::stretchedUnsteadyFriction(unsteady, version, points, waveSpeed, dx, dx / waveSpeed, area);
  };
  MocSegment stretched(parameters, friction(), 46.14, 46.0, flow);
  parameters.stretches = false;
  MocSegment whole(parameters, friction(), 46.14, 46.0, flow);
  // The rule: more than one stretch, and a convolution or quasi-steady λ to run in them.
  const bool expected =
      reaches - 1 > 256 && (unsteady == Unsteady::convolution || steady == SteadyFrictionKind::quasi);
  ASSERT_EQ(stretched.stepsInStretches(), expected);
  ASSERT_FALSE(whole.stepsInStretches());
  std::vector<double> extremes[4];
  for (auto& values : extremes) values.assign(points, 46.0);
  if (envelope) {
    stretched.trackEnvelope(extremes[0].data(), extremes[1].data());
    whole.trackEnvelope(extremes[2].data(), extremes[3].data());
  }
  testing::RandomEndStates ends(reaches, flow);
  for (int step = 0; step < 200; ++step) {
    const auto [start, end] = ends.next();
    stretched.advance(start, end);
    whole.advance(start, end);
    ASSERT_TRUE(sameBits(stretched.heads(), whole.heads())) << "heads, step " << step;
    ASSERT_TRUE(sameBits(stretched.flows(), whole.flows())) << "flows, step " << step;
    if (unsteady != Unsteady::none) {
      const double* a = stretched.unsteadyFriction()->headLoss();
      const double* b = whole.unsteadyFriction()->headLoss();
      ASSERT_TRUE(sameBits({a, a + points}, {b, b + points})) << "unsteady loss, step " << step;
    }
    ASSERT_TRUE(sameBits(extremes[0], extremes[2]) && sameBits(extremes[1], extremes[3])) << "envelope, step " << step;
  }
  stretched.settleEnvelope();
  whole.settleEnvelope();
  EXPECT_TRUE(sameBits(extremes[0], extremes[2]) && sameBits(extremes[1], extremes[3])) << "envelope, settled";
  // The run did something: the flow mid-pipe left its initial value.
  EXPECT_NE(stretched.flows()[points / 2], flow);
}

TEST(MocStretches, GiveTheBitsOfOnePassOfEachStageOverTheWholePipe) {
  const std::vector<InstructionSet> versions = testing::availableInstructionSets();
  for (const int reaches :
       {1, 2, 3, 16, 17, 255, 256, 257, 258, 259, 263, 264, 265, 272, 273, 274, 511, 512, 513, 514, 761}) {
    for (const SteadyFrictionKind steady :
         {SteadyFrictionKind::quasi, SteadyFrictionKind::frozen, SteadyFrictionKind::none}) {
      for (const Unsteady unsteady : {Unsteady::convolution, Unsteady::instantaneous, Unsteady::none}) {
        for (const bool envelope : {false, true}) {
          // Every version of the convolution's update; the other models have one.
          for (const InstructionSet version : versions) {
            if (unsteady != Unsteady::convolution && version != versions.front()) continue;
            // A pipe with steady friction alone keeps one level unless told not to (moc_segment.hpp),
            // so quasi-steady λ in stretches runs both ways.
            for (const bool inPlace : {true, false}) {
              if (!inPlace && (unsteady != Unsteady::none || steady == SteadyFrictionKind::none)) continue;
              compareStretchedWithWhole(reaches, steady, unsteady, envelope, version, inPlace);
              if (::testing::Test::HasFatalFailure()) return;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace surge
