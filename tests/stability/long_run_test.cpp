// Long runs (physics.md §8): 500 periods of a laminar transient with Zielke friction, and 100 000
// steps of a steady state with no event, on both solvers.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stability_support.hpp"
#include "copy_of.hpp"

namespace surge {
namespace {

using stability::HeadRange;

// Reservoir 100 m → 20 m pipe, d = 0.5 m, c = 1000 m/s, U0 = 0.002 m/s (Re = 1000, laminar) → valve
// shut at t = 0. 4L/c = 0.08 s, so 40 s is 500 periods. Laminar friction is weak in a wide pipe: its
// quasi-steady part alone damps the wave energy as exp(−32ν t/d²) = exp(−1.28e-4 t).
std::string laminarRig(const std::string& solver, const std::string& dx) {
  return R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 40.0, time_step: {courant: 1.0}}
defaults: {solver: )" + solver + R"(, friction: zielke, dx: )" + dx + R"(}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: valve, type: end_valve, initial_flow: 3.926990816987241e-04, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: pipe, from: reservoir, to: valve, length: 20.0, diameter: 0.5, wave_speed: 1000.0}
)";
}

struct LaminarRun {
  HeadRange range;
  std::vector<double> periodEnergy;      // at every 4L/c
  std::vector<double> periodAmplitude;   // valve head max − min within each period
  double joukowsky = 0.0;
};

LaminarRun runLaminar(const std::string& solver, const std::string& dx) {
  Simulation simulation(testing::networkFromText(laminarRig(solver, dx)));
  LaminarRun run;
  run.joukowsky = stability::joukowskyHead(simulation, 0);
  const long periodSteps = std::lround(0.08 / simulation.plan().dt);
  const int valve = simulation.nodeIndex("valve");
  double high = -1e300, low = 1e300;
  run.range = stability::runTracking(simulation, [&] {
    high = std::max(high, simulation.nodeHead(valve));
    low = std::min(low, simulation.nodeHead(valve));
    if (simulation.stepsTaken() % periodSteps == 0) {
      run.periodEnergy.push_back(stability::waveEnergy(simulation, 0, 100.0));
      run.periodAmplitude.push_back(high - low);
      high = -1e300, low = 1e300;
    }
  });
  return run;
}

TEST(LaminarFiveHundredPeriods, BothSolversDecayMonotonicallyAndMocConverges) {
  const LaminarRun moc = runLaminar("moc", "1.0"), fine = runLaminar("moc", "0.5"), sph = runLaminar("sph", "0.5");
  for (const LaminarRun* run : {&moc, &fine, &sph}) {
    ASSERT_TRUE(run->range.finite);
    ASSERT_EQ(run->periodEnergy.size(), 500u);
    // Closed valve, reservoir at H_R: friction (and SPH viscosity) can only remove energy; the
    // history term may shift a little between steps, never across a whole period. Once the wave is
    // gone (below 1e-9 of its energy: SPH's viscosity on 40 particles does that within 500 periods)
    // only round-off of the state at rest is left, which need not fall.
    for (std::size_t i = 1; i < run->periodEnergy.size(); ++i) {
      if (run->periodEnergy[i - 1] < 1e-9 * run->periodEnergy.front()) break;
      ASSERT_LT(run->periodEnergy[i], run->periodEnergy[i - 1]) << i;
    }
    // Zielke's laminar solution rises along the first plateau above H0 + cU0/g: the wall shear of
    // the decelerated flow behind the front keeps acting through the history term (line packing
    // by unsteady friction), measured 0.5 % of cU0/g at d = 0.1 m and less in this wider pipe.
    // Margin 1 %; SPH adds its one-step spike at the step closure, 1.40 cU0/g (docs/sph.md).
    const double margin = run == &sph ? 1.45 : 1.01;
    EXPECT_LE(run->range.max, 100.0 + margin * run->joukowsky);
    EXPECT_GE(run->range.min, 100.0 - margin * run->joukowsky);
    // Quasi-steady laminar friction alone removes energy at the rate 2·(32ν/d²)·∫U² ≈ (32ν/d²)·E
    // (equipartition over a period); the unsteady part only adds damping. So after 39.92 s the
    // energy is at most exp(−1.28e-4 · 39.92) = 0.9949 of what it was after the first period.
    EXPECT_LT(run->periodEnergy.back() / run->periodEnergy.front(), std::exp(-32e-6 / 0.25 * 39.92));
  }
  RecordProperty("laminar_moc_last_amplitude_dx1_m", std::to_string(moc.periodAmplitude.back()));
  RecordProperty("laminar_moc_last_amplitude_dx05_m", std::to_string(fine.periodAmplitude.back()));
  RecordProperty("laminar_sph_last_amplitude_dx05_m", std::to_string(sph.periodAmplitude.back()));
  RecordProperty("laminar_moc_energy_ratio", std::to_string(moc.periodEnergy.back() / moc.periodEnergy.front()));
  RecordProperty("laminar_sph_energy_ratio", std::to_string(sph.periodEnergy.back() / sph.periodEnergy.front()));
  // Converged reference: halving dx changes the last period's valve amplitude by 0.5 %; MOC is
  // first order in the explicit history term, so the dx = 1 m error is ≈ 1 %; bound 2 %.
  EXPECT_NEAR(moc.periodAmplitude.back(), fine.periodAmplitude.back(), 0.02 * fine.periodAmplitude.back());
  // SPH's viscosity only adds dissipation to the same friction: it ends with less energy than MOC.
  EXPECT_LT(sph.periodEnergy.back(), fine.periodEnergy.back());
}

// A tee with a demand, a valve held open and a dead-end stub (yaml-reference.md's example without
// its maneuver): steady friction everywhere, so the steady state is non-trivial.
std::string teeAtRest(const std::string& solver) {
  return R"(
simulation: {duration: 454.6, time_step: {courant: 1.0}}
defaults: {friction: steady, dx: 5.0, solver: )" + solver + R"(}
nodes:
  - {name: tank, type: reservoir, head: 60.0}
  - {name: tee, type: junction, demand: 0.002}
  - {name: outlet, type: end_valve, initial_flow: 0.010}
  - {name: stub_end, type: dead_end}
pipes:
  - {name: main, from: tank, to: tee, length: 400.0, diameter: 0.150, wave_speed: 1100.0, roughness: 4.5e-5}
  - {name: branch, from: tee, to: outlet, length: 300.0, diameter: 0.100, wave_speed: 1000.0, roughness: 4.5e-5}
  - {name: stub, from: tee, to: stub_end, length: 50.0, diameter: 0.100, wave_speed: 1000.0, roughness: 4.5e-5}
outputs: {sampling_interval: 1.0}
)";
}

TEST(SteadyStateHeld, HundredThousandStepsWithoutDriftOnBothSolvers) {
  for (const char* solver : {"moc", "sph"}) {
    SCOPED_TRACE(solver);
    Simulation simulation(testing::networkFromText(teeAtRest(solver)));
    ASSERT_GE(simulation.plan().steps, 100000);
    std::vector<std::vector<double>> heads, flows;
    for (std::size_t p = 0; p < simulation.network().pipes.size(); ++p) {
      heads.push_back(testing::copyOf(simulation.pipeHeads(static_cast<int>(p))));
      flows.push_back(testing::copyOf(simulation.pipeFlows(static_cast<int>(p))));
    }
    simulation.run();
    double headDrift = 0.0, flowDrift = 0.0;
    for (std::size_t p = 0; p < heads.size(); ++p) {
      for (std::size_t i = 0; i < heads[p].size(); ++i) {
        headDrift = std::max(headDrift, std::abs(simulation.pipeHeads(static_cast<int>(p))[i] - heads[p][i]));
        flowDrift = std::max(flowDrift, std::abs(simulation.pipeFlows(static_cast<int>(p))[i] - flows[p][i]));
      }
    }
    RecordProperty(std::string(solver) + "_head_drift_m", std::to_string(headDrift));
    RecordProperty(std::string(solver) + "_flow_drift_m3s", std::to_string(flowDrift));
    // The discrete steady state is an exact fixed point of both schemes (a uniform Q and a head
    // falling by the same amount per reach); what is left is round-off of O(1e-16) per step that
    // does not accumulate (it is damped by friction). Bounds: 1e-9 m and 1e-12 m³/s.
    EXPECT_LT(headDrift, 1e-9);
    EXPECT_LT(flowDrift, 1e-12);
  }
}

}  // namespace
}  // namespace surge
