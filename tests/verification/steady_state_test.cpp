// The steady state: Darcy–Weisbach with Swamee's λ along a pipe, and no drift when nothing happens.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "surge/friction.hpp"
#include "test_networks.hpp"
#include "copy_of.hpp"

namespace surge {
namespace {

NetworkDefinition referenceWithoutManeuver() {
  NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/martins2016_test1.yaml"));
  for (NodeDefinition& node : network.nodes) node.maneuver.kind = ManeuverDefinition::Kind::none;
  return network;
}

// Swamee's formula written out again from physics.md §2, independently of src/friction.
double swameeByHand(double re, double relativeRoughness) {
  const double a = std::pow(64.0 / re, 8.0);
  const double b = std::log(relativeRoughness / 3.7 + 5.74 / std::pow(re, 0.9)) - std::pow(2500.0 / re, 6.0);
  return std::pow(a + 9.5 * std::pow(b, -16.0), 1.0 / 8.0);
}

TEST(SteadyState, HeadLossEqualsDarcyWeisbachWithSwamee) {
  Simulation simulation(referenceWithoutManeuver());
  const double d = 0.020, length = 15.22, q = 0.717e-4, nu = 1.040e-6, g = 9.806, roughness = 1.0e-3;
  const double area = std::numbers::pi * d * d / 4.0;
  const double u = q / area;
  const double lambda = swameeByHand(u * d / nu, roughness / d);
  const double expectedLoss = lambda * length / d * u * u / (2.0 * g);
  const SteadyState& steady = simulation.steadyState();
  const double loss = steady.nodeHead[simulation.nodeIndex("reservoir")] - steady.nodeHead[simulation.nodeIndex("valve")];
  // The Newton solve converges to round-off; 1e-12 m is well above it and far below any modelling effect.
  EXPECT_NEAR(loss, expectedLoss, 1e-12);
  EXPECT_NEAR(steady.pipeFlow[0], q, 1e-18);
  // Along the pipe the discrete steady profile is linear: every reach loses the same head.
  const std::span<const double> heads = simulation.pipeHeads(0);
  const double perReach = expectedLoss / (heads.size() - 1);
  for (std::size_t i = 1; i < heads.size(); ++i) ASSERT_NEAR(heads[i - 1] - heads[i], perReach, 1e-12) << i;
}

TEST(SteadyState, SwameeAgreesWithColebrook) {
  // An independent oracle for the formula itself: Swamee's explicit λ approximates Colebrook–White
  // in turbulent flow; over this range its own deviation peaks at 2.1 % (Re = 1e4, ε/d = 1e-2, the
  // same for Swamee–Jain's turbulent form), so 2.5 % bounds the formula, not our code.
  for (double re : {4e3, 1e4, 1e5, 1e6}) {
    for (double relativeRoughness : {0.0, 1e-4, 1e-2, 0.05}) {
      double lambda = 0.02;
      for (int i = 0; i < 100; ++i) {
        lambda = std::pow(-2.0 * std::log10(relativeRoughness / 3.7 + 2.51 / (re * std::sqrt(lambda))), -2.0);
      }
      EXPECT_NEAR(swameeFrictionFactor(re, relativeRoughness), lambda, 0.025 * lambda) << re << " " << relativeRoughness;
    }
  }
  // Laminar: 64 / Re.
  EXPECT_NEAR(swameeFrictionFactor(500.0, 0.01), 64.0 / 500.0, 1e-9);
}

TEST(SteadyState, ValveLeftOpenHoldsForTenThousandSteps) {
  Simulation simulation(referenceWithoutManeuver());
  const std::vector<double> initialHeads = testing::copyOf(simulation.pipeHeads(0));
  const std::vector<double> initialFlows = testing::copyOf(simulation.pipeFlows(0));
  for (int n = 0; n < 10000; ++n) simulation.step();
  // The discrete steady state is an exact fixed point of the scheme; only round-off may move it.
  const std::span<const double> heads = simulation.pipeHeads(0);
  const std::span<const double> flows = simulation.pipeFlows(0);
  for (std::size_t i = 0; i < heads.size(); ++i) {
    ASSERT_NEAR(heads[i], initialHeads[i], 1e-9) << "point " << i;
    ASSERT_NEAR(flows[i], initialFlows[i], 1e-15) << "point " << i;
  }
}

TEST(SteadyState, SeriesAndParallelPipesMatchHandComputation) {
  // Two reservoirs 10 m apart joined by two parallel pipes of different diameter: each carries the
  // flow that loses exactly 10 m, found here by bisection on Darcy–Weisbach with Swamee.
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.01, time_step: {dt: 0.001}}
defaults: {friction: steady}
nodes:
  - {name: upper, type: reservoir, head: 60.0}
  - {name: lower, type: reservoir, head: 50.0}
  - {name: split, type: junction}
  - {name: merge, type: junction}
pipes:
  - {name: inlet, from: upper, to: split, length: 50.0, diameter: 0.3, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: a, from: split, to: merge, length: 400.0, diameter: 0.15, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: b, from: split, to: merge, length: 300.0, diameter: 0.10, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: outlet, from: merge, to: lower, length: 50.0, diameter: 0.3, wave_speed: 1000.0, roughness: 1.0e-4}
)";
  Simulation simulation(testing::networkFromText(yaml));
  const SteadyState& steady = simulation.steadyState();
  auto loss = [](double q, double length, double d) {
    const double area = std::numbers::pi * d * d / 4.0, u = q / area;
    return swameeByHand(u * d / 1.0e-6, 1.0e-4 / d) * length / d * u * u / (2.0 * 9.81);
  };
  auto flowFor = [&](double headLoss, double length, double d) {
    double low = 0.0, high = 10.0;
    for (int i = 0; i < 200; ++i) {
      const double middle = 0.5 * (low + high);
      (loss(middle, length, d) < headLoss ? low : high) = middle;
    }
    return 0.5 * (low + high);
  };
  // Solve the series–parallel system by hand: bisection on the total flow.
  auto totalLoss = [&](double q) {
    double low = 0.0, high = 50.0;  // head drop across the parallel pair
    for (int i = 0; i < 200; ++i) {
      const double middle = 0.5 * (low + high);
      (flowFor(middle, 400.0, 0.15) + flowFor(middle, 300.0, 0.10) < q ? low : high) = middle;
    }
    return loss(q, 50.0, 0.3) * 2.0 + 0.5 * (low + high);
  };
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double middle = 0.5 * (low + high);
    (totalLoss(middle) < 10.0 ? low : high) = middle;
  }
  const double total = 0.5 * (low + high);
  EXPECT_NEAR(steady.pipeFlow[0], total, 1e-6 * total);
  EXPECT_NEAR(steady.pipeFlow[3], total, 1e-6 * total);
  EXPECT_NEAR(steady.pipeFlow[1] + steady.pipeFlow[2], total, 1e-6 * total);
  const double drop = steady.nodeHead[simulation.nodeIndex("split")] - steady.nodeHead[simulation.nodeIndex("merge")];
  EXPECT_NEAR(steady.pipeFlow[1], flowFor(drop, 400.0, 0.15), 1e-6 * total);
  EXPECT_NEAR(steady.pipeFlow[2], flowFor(drop, 300.0, 0.10), 1e-6 * total);
}

// Darcy–Weisbach head loss with Swamee's λ written out by hand (ν = 1e-6, ε = 1e-4 m, g = 9.81).
double handLoss(double q, double length, double d) {
  const double area = std::numbers::pi * d * d / 4.0, u = q / area;
  return swameeByHand(std::abs(u) * d / 1.0e-6, 1.0e-4 / d) * length / d * u * std::abs(u) / (2.0 * 9.81);
}

// The root of an increasing function on [low, high] by bisection: 200 halvings reach round-off.
template <class Function>
double bisect(Function&& f, double low, double high) {
  for (int i = 0; i < 200; ++i) {
    const double middle = 0.5 * (low + high);
    (f(middle) < 0.0 ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

// The hand solutions below are exact up to bisection round-off; the Newton solve converges to
// residuals of 1e-12 m, so 1e-6 relative (the issue's bound) leaves a wide margin for both.
constexpr double kHandRelative = 1e-6;

TEST(SteadyState, InlineValveInSeriesMatchesHandSolution) {
  // upper —a— valve(K = 12, d = 0.1 m) —b— lower: H_up − H_low = h_a(Q) + K Q²/(2 g A_v²) + h_b(Q).
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.01, time_step: {dt: 0.001}}
defaults: {friction: steady}
nodes:
  - {name: upper, type: reservoir, head: 80.0}
  - {name: lower, type: reservoir, head: 50.0}
  - {name: valve, type: inline_valve, loss_coefficient: 12.0, diameter: 0.1}
pipes:
  - {name: a, from: upper, to: valve, length: 300.0, diameter: 0.15, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: b, from: lower, to: valve, length: 200.0, diameter: 0.2, wave_speed: 1000.0, roughness: 1.0e-4}
)";
  // Pipe b points into the valve as well: the rule takes the first such pipe (a) as upstream, and b
  // carries the flow against its own direction (negative pipe flow).
  Simulation simulation(testing::networkFromText(yaml));
  const SteadyState& steady = simulation.steadyState();
  const double valveArea = std::numbers::pi * 0.1 * 0.1 / 4.0;
  auto valveLoss = [&](double q) { return 12.0 * q * q / (2.0 * 9.81 * valveArea * valveArea); };
  const double q = bisect([&](double flow) { return handLoss(flow, 300.0, 0.15) + valveLoss(flow) + handLoss(flow, 200.0, 0.2) - 30.0; },
                          0.0, 1.0);
  const int valve = simulation.nodeIndex("valve");
  EXPECT_NEAR(steady.pipeFlow[0], q, kHandRelative * q);
  EXPECT_NEAR(steady.pipeFlow[1], -q, kHandRelative * q);
  EXPECT_NEAR(steady.valveFlow[valve], q, kHandRelative * q);
  EXPECT_NEAR(steady.nodeHead[valve], 80.0 - handLoss(q, 300.0, 0.15), kHandRelative * 80.0);
  EXPECT_NEAR(steady.downstreamHead[valve], 50.0 + handLoss(q, 200.0, 0.2), kHandRelative * 80.0);
  EXPECT_NEAR(steady.nodeHead[valve] - steady.downstreamHead[valve], valveLoss(q), kHandRelative * 30.0);
  // The pipes start from their own side's head: a at its end, b at its end (both touch the valve).
  EXPECT_DOUBLE_EQ(steady.pipeEndHead[0], steady.nodeHead[valve]);
  EXPECT_DOUBLE_EQ(steady.pipeEndHead[1], steady.downstreamHead[valve]);
}

TEST(SteadyState, InlineValveWithInitialFlowFixesTheFlow) {
  // initial_flow Q0 fixes the flow (seed style); the head loss across the valve follows.
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.01, time_step: {dt: 0.001}}
defaults: {friction: steady}
nodes:
  - {name: upper, type: reservoir, head: 80.0}
  - {name: lower, type: reservoir, head: 50.0}
  - {name: valve, type: inline_valve, initial_flow: 0.02}
pipes:
  - {name: a, from: upper, to: valve, length: 300.0, diameter: 0.15, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: b, from: valve, to: lower, length: 200.0, diameter: 0.2, wave_speed: 1000.0, roughness: 1.0e-4}
)";
  Simulation simulation(testing::networkFromText(yaml));
  const SteadyState& steady = simulation.steadyState();
  const int valve = simulation.nodeIndex("valve");
  EXPECT_NEAR(steady.pipeFlow[0], 0.02, 1e-15);
  EXPECT_NEAR(steady.pipeFlow[1], 0.02, 1e-15);
  EXPECT_NEAR(steady.nodeHead[valve], 80.0 - handLoss(0.02, 300.0, 0.15), kHandRelative * 80.0);
  EXPECT_NEAR(steady.downstreamHead[valve], 50.0 + handLoss(0.02, 200.0, 0.2), kHandRelative * 80.0);
}

TEST(SteadyState, EndValveFlowFollowsFromItsLossCoefficient) {
  // tank —pipe— valve at z = 5 m with K = 2.5 on a 0.05 m bore: H_R − z = h(Q) + K Q²/(2 g A_v²).
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.01, time_step: {dt: 0.001}}
defaults: {friction: steady}
nodes:
  - {name: tank, type: reservoir, head: 40.0}
  - {name: valve, type: end_valve, loss_coefficient: 2.5, diameter: 0.05, elevation: 5.0}
pipes:
  - {name: main, from: tank, to: valve, length: 500.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1.0e-4}
)";
  Simulation simulation(testing::networkFromText(yaml));
  const SteadyState& steady = simulation.steadyState();
  const double valveArea = std::numbers::pi * 0.05 * 0.05 / 4.0;
  const double q = bisect(
      [&](double flow) { return handLoss(flow, 500.0, 0.1) + 2.5 * flow * flow / (2.0 * 9.81 * valveArea * valveArea) - 35.0; },
      0.0, 1.0);
  EXPECT_NEAR(steady.pipeFlow[0], q, kHandRelative * q);
  EXPECT_NEAR(steady.valveFlow[simulation.nodeIndex("valve")], q, kHandRelative * q);
  EXPECT_NEAR(steady.nodeHead[simulation.nodeIndex("valve")], 40.0 - handLoss(q, 500.0, 0.1), kHandRelative * 40.0);
}

TEST(SteadyState, EmitterJunctionMatchesHandSolution) {
  // tank —main— junction (z = 3 m, demand 2 L/s, emitter k = 0.004 m^2.5/s) —stub— dead end:
  // Q = d + k √(H_j − z), H_j = H_R − h_main(Q).
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.01, time_step: {dt: 0.001}}
defaults: {friction: steady}
nodes:
  - {name: tank, type: reservoir, head: 45.0}
  - {name: district, type: junction, elevation: 3.0, demand: 0.002, emitter_coefficient: 0.004}
  - {name: cap, type: dead_end}
pipes:
  - {name: main, from: tank, to: district, length: 800.0, diameter: 0.12, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: stub, from: district, to: cap, length: 50.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1.0e-4}
)";
  Simulation simulation(testing::networkFromText(yaml));
  const SteadyState& steady = simulation.steadyState();
  const double q = bisect(
      [&](double flow) { return flow - 0.002 - 0.004 * std::sqrt(45.0 - handLoss(flow, 800.0, 0.12) - 3.0); }, 0.0, 0.05);
  const int district = simulation.nodeIndex("district");
  EXPECT_NEAR(steady.pipeFlow[0], q, kHandRelative * q);
  EXPECT_NEAR(steady.pipeFlow[1], 0.0, 1e-15);
  EXPECT_NEAR(steady.nodeHead[district], 45.0 - handLoss(q, 800.0, 0.12), kHandRelative * 45.0);
  EXPECT_NEAR(steady.valveFlow[district], q - 0.002, kHandRelative * q);
}

TEST(SteadyState, ReservoirWithHeadTableStartsAtItsHeadAtTimeZero) {
  const char* yaml = R"(
simulation: {duration: 0.01, time_step: {dt: 0.001}}
defaults: {friction: none}
nodes:
  - {name: tank, type: reservoir, head: [[0.0, 42.0], [1.0, 50.0]]}
  - {name: cap, type: dead_end}
pipes:
  - {name: main, from: tank, to: cap, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
)";
  Simulation simulation(testing::networkFromText(yaml));
  EXPECT_DOUBLE_EQ(simulation.steadyState().nodeHead[simulation.nodeIndex("cap")], 42.0);
}

}  // namespace
}  // namespace surge
