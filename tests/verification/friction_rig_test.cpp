// Friction models on the seed's reference rig (test 1): damping order, energy, and that each pipe
// holds exactly the state its model needs (issue #4, "only the effects the scene calls for").
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "test_networks.hpp"
#include "friction/unsteady_friction.hpp"
#include "util/cache_aligned_array.hpp"

namespace surge {
namespace {

struct RigRun {
  double lastPeriodAmplitude = 0.0;  // m, valve head max − min over the last 4L/c
  std::vector<double> periodEnergy;  // at every 4L/c after the closure, see below
  double largestStepRise = 0.0;      // largest one-step increase of the energy, relative to its start
  PipeFrictionInfo friction;
};

// Energy of the wave relative to rest at the reservoir head, per unit ρA/2:
// E = ∫ ((g/c)² (H − H_R)² + U²) dx (trapezoid over the grid points). physics.md §7.5 prints
// g H'²/c², which is not dimensionally an energy; (g H'/c)² is (elastic and kinetic energy density).
// Once the valve is shut (t ≥ 0.304 s) the pipe is closed but for the reservoir end, where H = H_R
// carries no power, so E can only fall by friction.
RigRun runRig(FrictionModel model) {
  NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/martins2016_test1.yaml"));
  RunOverrides overrides;
  overrides.friction = model;
  applyOverrides(network, overrides);
  Simulation simulation(std::move(network));
  const PipeDefinition& pipe = simulation.network().pipes[0];
  const PipeGrid& grid = simulation.plan().pipes[0];
  const double reservoirHead = simulation.network().nodes[0].head;
  const double period = 4.0 * pipe.length / grid.waveSpeed;
  const int valve = simulation.nodeIndex("valve");
  RigRun run;
  run.friction = simulation.pipeFriction(0);
  double firstEnergy = 0.0, previous = -1.0, lastMax = -1e300, lastMin = 1e300, nextPeriod = 0.304;
  while (simulation.stepsTaken() < simulation.plan().steps) {
    simulation.step();
    const double time = simulation.time();
    if (time > simulation.network().duration - period) {
      lastMax = std::max(lastMax, simulation.nodeHead(valve));
      lastMin = std::min(lastMin, simulation.nodeHead(valve));
    }
    if (time < 0.304) continue;
    const double energy = testing::waveEnergy(simulation, 0, reservoirHead);
    if (previous < 0.0) firstEnergy = energy;
    else run.largestStepRise = std::max(run.largestStepRise, (energy - previous) / firstEnergy);
    previous = energy;
    if (time >= nextPeriod) {
      run.periodEnergy.push_back(energy);
      nextPeriod += period;
    }
  }
  run.lastPeriodAmplitude = lastMax - lastMin;
  return run;
}

const std::map<FrictionModel, RigRun>& rigRuns() {
  static const std::map<FrictionModel, RigRun> runs = [] {
    std::map<FrictionModel, RigRun> result;
    for (FrictionModel model : {FrictionModel::none, FrictionModel::steady, FrictionModel::quasi_steady, FrictionModel::zielke,
                                FrictionModel::vardy_brown, FrictionModel::vardy_seed, FrictionModel::iab}) {
      result[model] = runRig(model);
    }
    return result;
  }();
  return runs;
}

TEST(FrictionOnTheRig, LastPeriodAmplitudeFallsFromNoneToSteadyToUnsteady) {
  const auto& runs = rigRuns();
  const double joukowskyTwice = 2.0 * 1250.0 * (0.717e-4 / (std::numbers::pi * 0.0001)) / 9.806;
  // Frictionless at Courant 1 keeps the full ±cU0/g swing to round-off (the closure is over in 2L/c).
  EXPECT_NEAR(runs.at(FrictionModel::none).lastPeriodAmplitude, joukowskyTwice, 0.01 * joukowskyTwice);
  EXPECT_LT(runs.at(FrictionModel::steady).lastPeriodAmplitude, runs.at(FrictionModel::none).lastPeriodAmplitude);
  // Unsteady friction is what damps this rig (physics.md §6): clearly below steady, by > 10 m.
  for (FrictionModel model : {FrictionModel::zielke, FrictionModel::vardy_brown, FrictionModel::iab}) {
    EXPECT_LT(runs.at(model).lastPeriodAmplitude, runs.at(FrictionModel::steady).lastPeriodAmplitude - 10.0)
        << frictionName(model);
  }
  for (const auto& [model, run] : runs) {
    RecordProperty(std::string(frictionName(model)) + "_last_period_amplitude_m", std::to_string(run.lastPeriodAmplitude));
  }
}

TEST(FrictionOnTheRig, EnergyNeverGrowsOnceTheValveIsShut) {
  for (const auto& [model, run] : rigRuns()) {
    SCOPED_TRACE(frictionName(model));
    ASSERT_GT(run.periodEnergy.size(), 10u);
    if (model == FrictionModel::none) {
      // Exact transport at Courant 1: conserved to round-off.
      EXPECT_NEAR(run.periodEnergy.back(), run.periodEnergy.front(), 1e-12 * run.periodEnergy.front());
      continue;
    }
    // Energy after every period below the one before.
    for (std::size_t i = 1; i < run.periodEnergy.size(); ++i) EXPECT_LT(run.periodEnergy[i], run.periodEnergy[i - 1]) << i;
    if (!hasUnsteadyPart(model)) {
      // A wall shear that depends on the local flow only always opposes it: no step may add energy.
      EXPECT_LE(run.largestStepRise, 0.0);
    } else {
      // A history term stores energy in its states and gives part of it back a step later, so E alone
      // may rise within a step; measured ≤ 1.6e-5 of E, bounded here at 1e-4 (a growing mode would
      // exceed any such bound within a few periods).
      EXPECT_LT(run.largestStepRise, 1e-4);
    }
  }
  // More dissipation with unsteady friction: the energy left after 1 s orders the same way.
  const auto& runs = rigRuns();
  EXPECT_LT(runs.at(FrictionModel::vardy_brown).periodEnergy.back(), 0.5 * runs.at(FrictionModel::steady).periodEnergy.back());
  EXPECT_LT(runs.at(FrictionModel::vardy_seed).periodEnergy.back(), runs.at(FrictionModel::quasi_steady).periodEnergy.back());
}

TEST(FrictionOnTheRig, EachPipeHoldsOnlyTheStateItsModelNeeds) {
  const auto& runs = rigRuns();
  const int points = 762;  // 761 reaches of 0.02 m
  for (FrictionModel model : {FrictionModel::none, FrictionModel::steady, FrictionModel::quasi_steady, FrictionModel::iab}) {
    EXPECT_EQ(runs.at(model).friction.stateDoubles, 0u) << frictionName(model);
    EXPECT_EQ(runs.at(model).friction.weightingTerms, 0) << frictionName(model);
  }
  EXPECT_EQ(runs.at(FrictionModel::none).friction.steadyPart, "none");
  EXPECT_EQ(runs.at(FrictionModel::steady).friction.steadyPart, "frozen");
  EXPECT_EQ(runs.at(FrictionModel::quasi_steady).friction.steadyPart, "quasi_steady");
  EXPECT_TRUE(runs.at(FrictionModel::none).friction.unsteadyPart.empty());
  EXPECT_TRUE(runs.at(FrictionModel::quasi_steady).friction.unsteadyPart.empty());
  // Convolution: one state per term and grid point, nothing more than each term's row padded to an odd
  // number of 64-byte cache lines (fewer than sixteen doubles a row; friction/unsteady_friction.hpp).
  for (FrictionModel model : {FrictionModel::zielke, FrictionModel::vardy_brown, FrictionModel::vardy_seed}) {
    const PipeFrictionInfo& info = runs.at(model).friction;
    EXPECT_GT(info.weightingTerms, 0) << frictionName(model);
    EXPECT_EQ(info.stateDoubles, static_cast<std::size_t>(info.weightingTerms) * convolutionRowStride(points))
        << frictionName(model);
  }
  EXPECT_EQ(runs.at(FrictionModel::zielke).friction.weighting, "surge14");
  EXPECT_EQ(runs.at(FrictionModel::vardy_seed).friction.weightingTerms, 2);
  // B* frozen at Re0 = U0 d / ν = 4388 (ν = 1.04e-6 as the seed states; 291 at its Re0 = 4540).
  const double reynolds = 0.717e-4 / (std::numbers::pi * 0.0001) * 0.020 / 1.040e-6;
  EXPECT_NEAR(runs.at(FrictionModel::vardy_brown).friction.bStar,
              std::pow(reynolds, std::log10(15.29 / std::pow(reynolds, 0.0567))) / 12.86, 1e-9);
  EXPECT_NEAR(runs.at(FrictionModel::vardy_brown).friction.bStar, 283.5, 0.1);
}

TEST(FrictionOnTheRig, PipesOfOneNetworkMixModels) {
  // Per-pipe friction beside a network-wide default, with options in mapping form.
  const NetworkDefinition network = testing::networkFromText(R"(
simulation: {duration: 0.05, time_step: {courant: 1.0}}
defaults: {dx: 1.0, friction: {model: zielke, weights: kagawa, update: trikha}}
nodes:
  - {name: tank, type: reservoir, head: 50.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.001}
pipes:
  - {name: first, from: tank, to: joint, length: 100.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1e-5}
  - {name: second, from: joint, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1e-5,
     friction: {model: vardy_brown, wall: rough}}
)");
  Simulation simulation(network);
  simulation.run();
  EXPECT_EQ(simulation.pipeFriction(0).weighting, "kagawa");
  EXPECT_EQ(simulation.network().frictionOf(simulation.network().pipes[0]).update, ConvolutionUpdate::trikha);
  EXPECT_EQ(simulation.pipeFriction(1).weighting, "vardy_brown_rough");
  EXPECT_EQ(simulation.pipeFriction(1).stateDoubles,
            static_cast<std::size_t>(simulation.pipeFriction(1).weightingTerms) * roundUpToCacheLines(101));
}

}  // namespace
}  // namespace surge
