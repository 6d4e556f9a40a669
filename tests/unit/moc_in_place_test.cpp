// A MOC pipe with steady friction alone (frozen or quasi-steady λ, in stretches or not) keeps one time level, updated in place: two rows instead of four, the new level
// kMocInPlaceShift points below the old one on a sweep up the pipe and above it on a sweep down
// (MocSegment::advance, mocInteriorKernelInPlace). It must give the bits of the two-level
// segment, which is what the same segment does with `inPlace` off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "friction/friction_factor_table.hpp"
#include "segment/moc_segment.hpp"
#include "stretch_comparison.hpp"

namespace surge {
namespace {

bool sameBits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && testing::sameBits(a.data(), b.data(), a.size());
}

bool startsALine(const double* value) { return reinterpret_cast<std::uintptr_t>(value) % kCacheLineBytes == 0; }

MocSegmentParameters rigPipe(int reaches, SteadyFrictionKind steady) {
  static const auto table = std::make_shared<const FrictionFactorTable>(0.05);
  MocSegmentParameters parameters;
  parameters.reaches = reaches;
  parameters.impedance = 3.25e6;
  parameters.steadyFriction.kind = steady;
  parameters.steadyFriction.frozen = {1.2e9, 3e3};
  parameters.steadyFriction.quasi = {2.0e3, 6.4e7, table};
  return parameters;
}

// 301 steps with end states that change every step, the envelope tracked or not; heads, flows and
// extremes compared after every step, then once more when settled (after an odd count the last
// level is owed). The envelope is tracked from the start (its folds then come on the sweeps down)
// or from the second step (on the sweeps up), so both sweeps fold it.
void compareOneLevelWithTwo(int reaches, SteadyFrictionKind steady, int envelopeFrom) {
  SCOPED_TRACE(std::to_string(reaches) + " reaches, " + testing::steadyFrictionName(steady) +
               (envelopeFrom < 0 ? "" : ", envelope from step " + std::to_string(envelopeFrom)));
  const double flow = 7.17e-5;
  MocSegmentParameters parameters = rigPipe(reaches, steady);
  MocSegment oneLevel(parameters, nullptr, 46.14, 46.0, flow);
  parameters.inPlace = false;
  MocSegment twoLevels(parameters, nullptr, 46.14, 46.0, flow);
  // The rule: steady friction and 48 points or more (two rows of points + 24 at most three quarters
  // of four rows of points). Quasi-steady λ goes in stretches from 258 reaches on (more than 256
  // interior points), one level or two.
  const bool expected = steady != SteadyFrictionKind::none && reaches + 1 >= 48;
  ASSERT_EQ(oneLevel.keepsOneLevel(), expected);
  ASSERT_FALSE(twoLevels.keepsOneLevel());
  ASSERT_EQ(oneLevel.stepsInStretches(), twoLevels.stepsInStretches());
  const std::size_t points = static_cast<std::size_t>(reaches) + 1;
  std::vector<double> extremes[4];
  for (auto& values : extremes) values.assign(points, 46.0);
  testing::RandomEndStates ends(static_cast<unsigned>(reaches), flow);
  for (int step = 0; step < 301; ++step) {
    if (step == envelopeFrom) {
      for (auto& values : extremes) std::copy(oneLevel.heads().begin(), oneLevel.heads().end(), values.begin());
      oneLevel.trackEnvelope(extremes[0].data(), extremes[1].data());
      twoLevels.trackEnvelope(extremes[2].data(), extremes[3].data());
    }
    const auto [start, end] = ends.next();
    // The relations the node solves read come from the current level, whichever layout holds it.
    ASSERT_EQ(oneLevel.startRelation().C, twoLevels.startRelation().C) << "step " << step;
    ASSERT_EQ(oneLevel.endRelation().C, twoLevels.endRelation().C) << "step " << step;
    oneLevel.advance(start, end);
    twoLevels.advance(start, end);
    ASSERT_TRUE(sameBits(oneLevel.heads(), twoLevels.heads())) << "heads, step " << step;
    ASSERT_TRUE(sameBits(oneLevel.flows(), twoLevels.flows())) << "flows, step " << step;
    ASSERT_TRUE(sameBits(extremes[0], extremes[2]) && sameBits(extremes[1], extremes[3])) << "envelope, step " << step;
    if (expected && points >= kPackedRowsBelowPoints) {
      ASSERT_TRUE(startsALine(oneLevel.heads().data() + 1) && startsALine(oneLevel.flows().data() + 1)) << step;
    }
  }
  oneLevel.settleEnvelope();
  twoLevels.settleEnvelope();
  EXPECT_TRUE(sameBits(extremes[0], extremes[2]) && sameBits(extremes[1], extremes[3])) << "envelope, settled";
  if (envelopeFrom >= 0) {  // the settled envelope holds the last level
    for (std::size_t i = 0; i < points; ++i) ASSERT_GE(extremes[0][i], oneLevel.heads()[i]) << i;
  }
  EXPECT_NE(oneLevel.flows()[points / 2], flow);  // the run did something
}

TEST(MocInPlace, OneLevelGivesTheBitsOfTwo) {
  // Pipes that keep two levels (no block of 16, one, up to 46 reaches), around the 48 points from
  // which a pipe keeps one level (47, 48), a large network's 40–70 reaches, around the 128-point
  // threshold of the whole-line layout, interiors whose last block leaves 0, 1 or 15 points alone
  // (129, 130, 144 reaches), one stretch (257 reaches: 256 interior points), two stretches whose
  // last one has 1, 7, 8 and 16 points (258, 264, 265, 273), and the rig.
  for (const int reaches : {1, 2, 3, 16, 17, 18, 40, 46, 47, 48, 55, 70, 126, 127, 128, 129, 130, 143, 144, 200, 256,
                            257, 258, 264, 265, 273, 513, 761}) {
    for (const SteadyFrictionKind steady :
         {SteadyFrictionKind::frozen, SteadyFrictionKind::quasi, SteadyFrictionKind::none}) {
      for (const int envelopeFrom : {-1, 0, 1}) {
        compareOneLevelWithTwo(reaches, steady, envelopeFrom);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

TEST(MocInPlace, LevelMovesBetweenTheTwoPlacesOfEachRow) {
  MocSegment segment(rigPipe(761, SteadyFrictionKind::frozen), nullptr, 46.14, 46.0, 7.17e-5);
  ASSERT_TRUE(segment.keepsOneLevel());
  const double* upper = segment.heads().data();
  const std::ptrdiff_t rows = segment.flows().data() - segment.heads().data();
  EXPECT_EQ(static_cast<std::size_t>(rows), mocInPlaceLevelLayout(762).stride);
  segment.advance({46.14, -7.17e-5}, {46.0, 7.17e-5});
  EXPECT_EQ(segment.heads().data(), upper - kMocInPlaceShift);  // a sweep up writes below
  EXPECT_EQ(segment.flows().data() - segment.heads().data(), rows);
  segment.advance({46.14, -7.17e-5}, {46.0, 7.17e-5});
  EXPECT_EQ(segment.heads().data(), upper);  // and a sweep down back above
}

TEST(MocInPlace, LayoutHasRoomForBothPlacesOnLinesAndKeepsTheRowsApartModulo4KB) {
  for (std::size_t points = kOneLevelFromPoints; points < kPackedRowsBelowPoints; ++points) {  // packed, as two levels are
    const auto [stride, firstRow] = mocInPlaceLevelLayout(points);
    ASSERT_EQ(firstRow, 0u) << points;
    ASSERT_EQ(stride % 2, 0u) << points;
    ASSERT_GE(stride, points + static_cast<std::size_t>(kMocInPlaceShift)) << points;
    ASSERT_LE(stride, points + static_cast<std::size_t>(kMocInPlaceShift) + 1) << points;
  }
  for (std::size_t points = kPackedRowsBelowPoints; points <= 20000; ++points) {
    const auto [stride, firstRow] = mocInPlaceLevelLayout(points);
    ASSERT_EQ(firstRow, kDoublesPerCacheLine - 1) << points;  // point 1 of the lower place on a line
    ASSERT_EQ(kMocInPlaceShift % kDoublesPerCacheLine, 0u);   // and so of the upper one
    ASSERT_EQ(stride % kDoublesPerCacheLine, 0u) << points;
    ASSERT_GE(stride, firstRow + kMocInPlaceShift + points) << points;
    const std::size_t offset = stride * sizeof(double) % 4096;
    ASSERT_GE(std::min(offset, 4096 - offset), 1024u) << points;
  }
}

}  // namespace
}  // namespace surge
