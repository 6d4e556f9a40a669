// The closed-form node solves of the inline valve and the emitter junction: their roots satisfy the
// node equations to round-off for either flow direction, tiny and huge openings, and the limits
// (closed valve = two dead ends, no emitter flow at or below the node's elevation).
#include <gtest/gtest.h>

#include <cmath>

#include "node/emitter_junction.hpp"
#include "node/inline_valve.hpp"

namespace surge {
namespace {

TEST(InlineValveSolve, RootSatisfiesTheValveLawInBothDirections) {
  for (double drive : {-30.0, -1e-9, 0.0, 1e-9, 2.0, 500.0}) {
    for (double opening : {1e-6, 0.3, 1.0}) {
      EndRelation relations[2] = {{60.0 + drive, 4000.0}, {60.0, 9000.0}};
      EndState states[2];
      const InlineValveNode valve{0, 0, 1, 2.5e-5, nullptr};
      const double head = solveInlineValve(valve, opening, relations, states);
      const double q = states[0].inflow;
      EXPECT_EQ(states[1].inflow, -q);
      EXPECT_EQ(head, states[0].head);
      // ΔH = Q|Q| / (ξ² k²). Heads near 60 m carry round-off of a few 1e-15 m each, so their
      // difference is exact only to ~1e-13 m absolute, plus the relative round-off of the law itself.
      const double law = q * std::abs(q) / (opening * opening * valve.conductanceSquared);
      EXPECT_NEAR(states[0].head - states[1].head, law, 1e-13 + 1e-14 * std::abs(law)) << drive << " " << opening;
      EXPECT_TRUE(drive == 0.0 ? q == 0.0 : (q > 0.0) == (drive > 0.0));
    }
  }
}

TEST(InlineValveSolve, ClosedValveLeavesTwoDeadEnds) {
  EndRelation relations[2] = {{80.0, 4000.0}, {20.0, 9000.0}};
  EndState states[2];
  solveInlineValve({0, 0, 1, 1e-4, nullptr}, 0.0, relations, states);
  EXPECT_EQ(states[0].inflow, 0.0);
  EXPECT_EQ(states[1].inflow, 0.0);
  EXPECT_EQ(states[0].head, 80.0);
  EXPECT_EQ(states[1].head, 20.0);
}

TEST(EmitterJunctionSolve, OutflowIsTheOrificeLawAboveElevationAndZeroBelow) {
  const int ends[3] = {0, 1, 2};
  for (double level : {-5.0, 2.0, 2.0 + 1e-10, 40.0, 1e4}) {
    EndRelation relations[3] = {{level, 3000.0}, {level + 1.0, 5000.0}, {level - 0.5, 8000.0}};
    EndState states[3];
    const EmitterJunctionNode junction{0, 0.001, 0.004, 2.0, 0, 3};
    const double head = solveEmitterJunction(junction, ends, relations, states);
    double inflow = 0.0;
    for (const EndState& state : states) {
      EXPECT_EQ(state.head, head);
      inflow += state.inflow;
    }
    const double emitter = head > 2.0 ? 0.004 * std::sqrt(head - 2.0) : 0.0;
    // Continuity to round-off of the inflows (each ~ C/B ≈ 1e-2 m³/s at most here).
    EXPECT_NEAR(inflow, 0.001 + emitter, 1e-15 * (1.0 + std::abs(level))) << level;
  }
}

}  // namespace
}  // namespace surge
