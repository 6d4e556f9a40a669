// Transients through the node types of issue #5 against exact results: an inline valve closing
// instantly between two frictionless MOC pipes (Joukowsky rise upstream, drop downstream), and a
// reservoir whose head follows a table sending a ramp into a pipe closed at its far end (the dead
// end doubles it). Frictionless MOC at Courant 1 carries grid values exactly along characteristics,
// so both are exact to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "surge/valve_maneuver.hpp"
#include "test_networks.hpp"

namespace surge {
namespace {

constexpr double kExact = 1e-9;  // m; exact at Cr = 1 up to round-off of heads ~ 500 m

TEST(InlineValveTransient, InstantClosureGivesJoukowskyOnBothSides) {
  // upper (100 m) —a, 100 m— valve (K = 10) —b, 150 m— lower (90 m); the valve shuts at t = 0.
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.4, time_step: {courant: 1.0}}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: upper, type: reservoir, head: 100.0}
  - {name: lower, type: reservoir, head: 90.0}
  - {name: valve, type: inline_valve, loss_coefficient: 10.0, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: a, from: upper, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: b, from: valve, to: lower, length: 150.0, diameter: 0.1, wave_speed: 1000.0}
)";
  Simulation simulation(testing::networkFromText(yaml));
  const int valve = simulation.nodeIndex("valve");
  const double area = std::numbers::pi * 0.1 * 0.1 / 4.0;
  const double u0 = simulation.steadyState().valveFlow[valve] / area;
  // Frictionless: the whole 10 m is lost across the valve, U0 = √(2 g ΔH / K).
  ASSERT_NEAR(u0, std::sqrt(2.0 * 9.81 * 10.0 / 10.0), 1e-9);
  const double joukowsky = 1000.0 * u0 / 9.81;
  simulation.run();
  const Recording& recording = simulation.recording();
  ASSERT_EQ(recording.inlineValves.size(), 1u);
  const Recording::InlineValve& series = recording.inlineValves.front();
  // Δt = 1 ms: the upstream front is back from its reservoir (2L/c = 0.2 s) at step 200, the
  // downstream one at step 300; before that both sides hold their plateaus.
  for (long n = 1; n < 200; ++n) ASSERT_NEAR(recording.nodeHead[valve][n], 100.0 + joukowsky, kExact) << n;
  for (long n = 1; n < 300; ++n) {
    ASSERT_NEAR(series.headDownstream[n], 90.0 - joukowsky, kExact) << n;
    ASSERT_EQ(series.flow[n], 0.0) << n;
  }
  // The reservoir's −1 reflection: the upstream side drops to 100 − c U0 / g for the next 2L/c.
  for (long n = 201; n < 400; ++n) ASSERT_NEAR(recording.nodeHead[valve][n], 100.0 - joukowsky, kExact) << n;
  EXPECT_NEAR(recording.nodeExtremes[valve].headMax, 100.0 + joukowsky, kExact);
  EXPECT_NEAR(series.downstreamExtremes.headMin, 90.0 - joukowsky, kExact);
}

TEST(ReservoirHeadTable, RampArrivesDoubledAtADeadEnd) {
  // The tank's head ramps by 3 m over 0.1 s from t = 0.05 s; L/c = 0.1 s. At the dead end
  // H(t) = H0 + 2 Σ_n (−1)^n f(t − (2n + 1) L/c), f the rise of the tank head (the tank reflects −1).
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: tank, type: reservoir, head: [[0.0, 50.0], [0.05, 50.0], [0.15, 53.0], [5.0, 53.0]]}
  - {name: cap, type: dead_end}
pipes:
  - {name: main, from: tank, to: cap, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
)";
  Simulation simulation(testing::networkFromText(yaml));
  const std::vector<std::pair<double, double>>& table = simulation.network().nodes[0].headTable;
  simulation.run();
  const Recording& recording = simulation.recording();
  const int cap = simulation.nodeIndex("cap"), tank = simulation.nodeIndex("tank");
  const double travel = 0.1;  // s, L/c
  double largestRise = 0.0;
  for (std::size_t n = 0; n < recording.time.size(); ++n) {
    const double t = recording.time[n];
    ASSERT_NEAR(recording.nodeHead[tank][n], interpolateTable(table, t), kExact) << t;
    double expected = 50.0;
    for (int k = 0; (2 * k + 1) * travel <= t + 1e-12; ++k) {
      expected += 2.0 * (k % 2 == 0 ? 1.0 : -1.0) * (interpolateTable(table, t - (2 * k + 1) * travel) - 50.0);
    }
    ASSERT_NEAR(recording.nodeHead[cap][n], expected, kExact) << t;
    largestRise = std::max(largestRise, recording.nodeHead[cap][n] - 50.0);
  }
  EXPECT_NEAR(largestRise, 6.0, kExact);  // the 3 m ramp, doubled
}

}  // namespace
}  // namespace surge
