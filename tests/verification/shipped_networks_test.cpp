// Every network shipped in networks/ (recursively): it loads, runs to its end with finite heads and a
// balanced mass, and, with every maneuver removed, holds its steady state on both solvers (physics.md §8: no drift).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "test_networks.hpp"

namespace surge {
namespace {

class ShippedNetwork : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedNetwork, RunsToTheEndWithFiniteHeadsAndBalancesMass) {
  Simulation simulation(loadNetworkFile(GetParam()));
  simulation.run();
  EXPECT_EQ(simulation.stepsTaken(), simulation.plan().steps);
  // Mass balance, a regression guard rather than a convergence claim: at their shipped grids the MOC
  // networks measure ≤ 5.4e-4 (friction integrated along characteristics is not conservative) and the
  // network with an SPH pipe 1.2e-3 (first order in Δx, mass_balance_test.cpp); 1e-2 flags a real
  // loss of conservation.
  EXPECT_LT(simulation.massBalance().relativeError(), 1e-2);
  EXPECT_GT(simulation.massBalance().evaluations, 0);
  for (const Recording::NodeExtremes& extremes : simulation.recording().nodeExtremes) {
    EXPECT_TRUE(std::isfinite(extremes.headMax) && std::isfinite(extremes.headMin));
  }
}

// Largest head change over `steps` steps from the initial steady state, with no maneuver or head table.
double steadyDrift(NetworkDefinition network, SolverKind solver, long steps) {
  for (NodeDefinition& node : network.nodes) {
    node.maneuver.kind = ManeuverDefinition::Kind::none;
    node.headTable.clear();  // a varying reservoir head is an event too; the steady state uses its t = 0 value
  }
  RunOverrides overrides;
  overrides.solver = solver;
  applyOverrides(network, overrides);
  Simulation simulation(std::move(network));
  std::vector<std::vector<double>> initial;
  for (std::size_t p = 0; p < simulation.network().pipes.size(); ++p) initial.push_back(simulation.pipeHeads(p));
  double drift = 0.0;
  for (long n = 0; n < steps; ++n) simulation.step();
  for (std::size_t p = 0; p < initial.size(); ++p) {
    const std::vector<double>& heads = simulation.pipeHeads(p);
    for (std::size_t i = 0; i < heads.size(); ++i) drift = std::max(drift, std::abs(heads[i] - initial[p][i]));
  }
  return drift;
}

TEST_P(ShippedNetwork, HoldsItsSteadyStateOnBothSolvers) {
  // The initial state is the discrete steady state of both schemes (linear head along each pipe,
  // uniform flow, frozen friction): only the Newton residual and round-off can move it (measured
  // ≤ 1.5e-11 m over 10 000 steps on every shipped network).
  const NetworkDefinition network = loadNetworkFile(GetParam());
  for (SolverKind solver : {SolverKind::moc, SolverKind::sph}) {
    const double drift = steadyDrift(network, solver, 10000);
    EXPECT_LT(drift, 1e-8) << solverName(solver);
    std::ostringstream text;
    text << std::scientific << drift;
    RecordProperty(std::string(solverName(solver)) + "_drift_m", text.str());
  }
}

INSTANTIATE_TEST_SUITE_P(Networks, ShippedNetwork, ::testing::ValuesIn(testing::shippedNetworkFiles()),
                         testing::networkTestName);

TEST(ShippedNetworks, AtLeastTenAreShipped) { EXPECT_GE(testing::shippedNetworkFiles().size(), 10u); }

}  // namespace
}  // namespace surge
