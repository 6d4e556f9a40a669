// Every network shipped in networks/ (recursively): it loads, runs to its end with finite heads and a
// balanced mass, and, with every maneuver removed, holds its steady state on both solvers (physics.md §8: no drift).
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "test_networks.hpp"
#include "copy_of.hpp"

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
  for (std::size_t p = 0; p < simulation.network().pipes.size(); ++p) initial.push_back(testing::copyOf(simulation.pipeHeads(p)));
  double drift = 0.0;
  for (long n = 0; n < steps; ++n) simulation.step();
  for (std::size_t p = 0; p < initial.size(); ++p) {
    const std::span<const double> heads = simulation.pipeHeads(p);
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

// The recorder stores each pipe end's head series as its node's head column (recorder.hpp), which
// holds only while every segment's end heads are, bit for bit, the heads of the nodes they meet:
// at t = 0 and after every step, on both solvers, for every kind of node; the downstream side of an
// inline valve has its own series and is skipped. With the maneuvers as shipped, 400 steps or the
// whole run.
TEST_P(ShippedNetwork, PipeEndHeadsAreTheirNodesHeadsAtEveryStep) {
  const NetworkDefinition shipped = loadNetworkFile(GetParam());
  for (SolverKind solver : {SolverKind::moc, SolverKind::sph}) {
    NetworkDefinition network = shipped;
    RunOverrides overrides;
    overrides.solver = solver;
    applyOverrides(network, overrides);
    Simulation simulation(std::move(network));
    const NetworkDefinition& definition = simulation.network();
    // Per pipe: the node index of each end, or −1 for an inline valve's downstream side.
    std::vector<std::array<int, 2>> nodeOfEnd;
    for (const PipeDefinition& pipe : definition.pipes) {
      nodeOfEnd.push_back({simulation.nodeIndex(pipe.startNode), simulation.nodeIndex(pipe.endNode)});
    }
    int checkedEnds = 0;
    for (const NodeDefinition& node : definition.nodes) {
      if (node.kind != NodeKind::inline_valve) continue;
      const InlineValvePipes sides = definition.inlineValvePipes(node);
      nodeOfEnd[sides.downstreamPipe][sides.downstreamEndsAtValve ? 1 : 0] = -1;
    }
    const long steps = std::min<long>(400, simulation.plan().steps);
    for (long n = 0; n <= steps; ++n) {
      if (n > 0) simulation.step();
      for (std::size_t p = 0; p < nodeOfEnd.size(); ++p) {
        const std::span<const double> heads = simulation.pipeHeads(static_cast<int>(p));
        for (const int side : {0, 1}) {
          const int node = nodeOfEnd[p][side];
          if (node < 0) continue;
          const double end = side == 0 ? heads.front() : heads.back();
          ASSERT_EQ(std::bit_cast<std::uint64_t>(end), std::bit_cast<std::uint64_t>(simulation.nodeHead(node)))
              << solverName(solver) << ", pipe " << definition.pipes[p].name << (side ? " end" : " start")
              << ", step " << n << ": " << end << " against the node's " << simulation.nodeHead(node);
          ++checkedEnds;
        }
      }
    }
    EXPECT_GT(checkedEnds, 0);
  }
}

// The recorded pipe-end flows are taken from the node solves' end states (Recorder::recordPipeEnds),
// not from the segments: they must be the segments' own end flows, bit for bit, at t = 0 and after
// every step, on both solvers (SPH with its default symplectic Euler and with SSP-RK3, whose stages
// set the end particles too). Sampled at every step, 300 steps or the whole run.
TEST_P(ShippedNetwork, RecordedPipeEndFlowsAreTheSegmentsEndFlowsAtEveryStep) {
  const NetworkDefinition shipped = loadNetworkFile(GetParam());
  for (int configuration = 0; configuration < 3; ++configuration) {
    const SolverKind solver = configuration == 0 ? SolverKind::moc : SolverKind::sph;
    NetworkDefinition network = shipped;
    RunOverrides overrides;
    overrides.solver = solver;
    overrides.samplingInterval = 1e-9;
    applyOverrides(network, overrides);
    if (configuration == 2) {
      network.defaultSph.integrator = SphIntegrator::ssp_rk3;
      for (PipeDefinition& pipe : network.pipes) {
        if (pipe.sph) pipe.sph->integrator = SphIntegrator::ssp_rk3;
      }
    }
    SCOPED_TRACE(configuration == 2 ? "sph, ssp_rk3" : solverName(solver));
    Simulation simulation(std::move(network));
    const std::size_t pipes = simulation.network().pipes.size();
    const long steps = std::min<long>(300, simulation.plan().steps);
    std::vector<std::vector<double>> starts(pipes), ends(pipes);  // [pipe][step]
    for (long n = 0; n <= steps; ++n) {
      if (n > 0) simulation.step();
      for (std::size_t p = 0; p < pipes; ++p) {
        starts[p].push_back(simulation.pipeFlows(static_cast<int>(p)).front());
        ends[p].push_back(simulation.pipeFlows(static_cast<int>(p)).back());
      }
    }
    const Recording& recording = simulation.recording();
    for (std::size_t p = 0; p < pipes; ++p) {
      const Recording::PipeEnds& recorded = recording.pipeEnds[p];
      ASSERT_EQ(recorded.flowStart.size(), starts[p].size()) << solverName(solver) << ", pipe " << p;
      for (std::size_t n = 0; n < starts[p].size(); ++n) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(recorded.flowStart[n]), std::bit_cast<std::uint64_t>(starts[p][n]))
            << solverName(solver) << ", pipe " << simulation.network().pipes[p].name << " start, step " << n;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(recorded.flowEnd[n]), std::bit_cast<std::uint64_t>(ends[p][n]))
            << solverName(solver) << ", pipe " << simulation.network().pipes[p].name << " end, step " << n;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Networks, ShippedNetwork, ::testing::ValuesIn(testing::shippedNetworkFiles()),
                         testing::networkTestName);

TEST(ShippedNetworks, AtLeastTenAreShipped) { EXPECT_GE(testing::shippedNetworkFiles().size(), 10u); }

}  // namespace
}  // namespace surge
