// Hard cases in networks (physics.md §8): a very short pipe, series pipes with a strong impedance
// mismatch, a tee with a dead end, two reservoirs at very different heads. MOC at Courant 1 without
// friction is exact, so halving the grid must reproduce every common sample to round-off; SPH pipes
// in the same networks must stay bounded and lose energy.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stability_support.hpp"

namespace surge {
namespace {

using stability::HeadRange;

std::string withDx(std::string text, const std::string& dx) {
  text.replace(text.find("DX"), 2, dx);
  return text;
}
std::string withSolver(std::string text, const std::string& solver) {
  for (std::size_t at; (at = text.find("SOLVER")) != std::string::npos;) text.replace(at, 6, solver);
  return text;
}

// Exactness of frictionless MOC at Courant 1: the run on a grid twice as fine gives the same valve
// head at every common time (round-off only; 1e-9 m on heads of O(100 m)).
void expectGridIndependent(const std::string& network, const std::string& node) {
  Simulation coarse(testing::networkFromText(withDx(network, "1.0")));
  Simulation fine(testing::networkFromText(withDx(network, "0.5")));
  coarse.run();
  fine.run();
  const auto& a = coarse.recording().nodeHead[coarse.nodeIndex(node)];
  const auto& b = fine.recording().nodeHead[fine.nodeIndex(node)];
  ASSERT_EQ(b.size(), 2 * a.size() - 1);
  for (std::size_t n = 0; n < a.size(); ++n) ASSERT_NEAR(b[2 * n], a[n], 1e-9) << "sample " << n;
}

const char* kSeries = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 4.0, time_step: {courant: 1.0}}
defaults: {friction: none, dx: DX}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: wide, from: reservoir, to: joint, length: 100.0, diameter: 0.5, wave_speed: 1000.0}
  - {name: narrow, from: joint, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0, solver: SOLVER}
)";

TEST(StrongImpedanceMismatch, SeriesPipesWithRatioTwentyFiveAreExactWithMoc) {
  // B_narrow / B_wide = (0.5/0.1)² = 25: the junction reflects T − 1 = (B_w − B_n)/(B_w + B_n) =
  // −24/26 back into the narrow pipe and transmits 2/26 (physics.md §7.2); the closed valve doubles
  // the returning wave, so the second valve plateau is H0 + ΔH (1 + 2(T − 1)).
  const std::string network = withSolver(kSeries, "moc");
  expectGridIndependent(network, "valve");
  Simulation simulation(testing::networkFromText(withDx(network, "1.0")));
  const double jump = stability::joukowskyHead(simulation, 1);
  const int valve = simulation.nodeIndex("valve");
  const HeadRange range = stability::runTracking(simulation, [&] {
    const long step = simulation.stepsTaken();
    if (step > 1 && step < 200) {
      ASSERT_NEAR(simulation.nodeHead(valve), 100.0 + jump, 1e-9);
    }
    if (step > 201 && step < 400) {
      ASSERT_NEAR(simulation.nodeHead(valve), 100.0 + jump * (1.0 - 48.0 / 26.0), 1e-9);
    }
  });
  ASSERT_TRUE(range.finite);
  RecordProperty("series_moc_max_over_joukowsky", std::to_string((range.max - 100.0) / jump));
  RecordProperty("series_moc_min_over_joukowsky", std::to_string((range.min - 100.0) / jump));
  // The narrow pipe sees the junction almost as a reservoir (−24/26); what the wide pipe sends back
  // is second order, T_in·T_out = (2/26)(50/26) = 0.15 per return with alternating signs. Measured
  // extremes 1.003 and −1.006 ΔH; 1.05 ΔH leaves room for those returns, nothing for growth.
  EXPECT_LE(range.max, 100.0 + 1.05 * jump);
  EXPECT_GE(range.min, 100.0 - 1.05 * jump);
}

// An all-SPH run of `network` (dx = 1 m) with its head range, the Joukowsky head of pipe 1 and the
// network energy averaged over each 0.4 s window: the trapezoid sum is not the scheme's own invariant
// and moves by O(1/N) while a smeared front crosses a node, which the mean over a window removes.
struct SphWindowedRun {
  HeadRange range;
  double jump = 0.0;
  std::vector<double> energy;
};

SphWindowedRun runSphWithWindowedEnergy(const std::string& network) {
  Simulation simulation(testing::networkFromText(withDx(withSolver(network, "sph"), "1.0")));
  SphWindowedRun run;
  run.jump = stability::joukowskyHead(simulation, 1);
  const double area = stability::pipeArea(simulation.network().pipes[1]);
  double sum = 0.0;
  run.range = stability::runTracking(simulation, [&] {
    sum += stability::networkEnergy(simulation, 100.0, area);
    if (simulation.stepsTaken() % 400 == 0) run.energy.push_back(sum / 400.0), sum = 0.0;
  });
  return run;
}

TEST(StrongImpedanceMismatch, SphNarrowPipeStaysBoundedAndLosesEnergy) {
  const SphWindowedRun run = runSphWithWindowedEnergy(kSeries);
  const HeadRange& range = run.range;
  const std::vector<double>& energy = run.energy;
  const double jump = run.jump;
  ASSERT_TRUE(range.finite);
  RecordProperty("series_sph_max_over_joukowsky", std::to_string((range.max - 100.0) / jump));
  // MOC's 1.05 ΔH plus SPH's step spike at an instantaneous closure: 1.40 ΔH on the first steps
  // (docs/sph.md); measured 1.401. Bound 1.45 ΔH.
  EXPECT_LE(range.max, 100.0 + 1.45 * jump);
  EXPECT_GE(range.min, 100.0 - 1.45 * jump);
  for (std::size_t i = 1; i < energy.size(); ++i) EXPECT_LT(energy[i], energy[i - 1]) << i;
}

const char* kTee = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 4.0, time_step: {courant: 1.0}}
defaults: {friction: none, dx: DX, solver: SOLVER}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: tee, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005, maneuver: {type: instantaneous, time: 0.0}}
  - {name: cap, type: dead_end}
pipes:
  - {name: main, from: reservoir, to: tee, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: branch, from: tee, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: stub, from: tee, to: cap, length: 30.0, diameter: 0.1, wave_speed: 1000.0}
)";

TEST(TeeWithDeadEnd, MocIsExactAndTheDeadEndDoublesTheTransmittedFront) {
  const std::string network = withSolver(kTee, "moc");
  expectGridIndependent(network, "cap");
  Simulation simulation(testing::networkFromText(withDx(network, "1.0")));
  const double jump = stability::joukowskyHead(simulation, 1);
  const int cap = simulation.nodeIndex("cap");
  const HeadRange range = stability::runTracking(simulation, [&] {
    // Three equal pipes: the tee transmits T = 2/3 into the stub, the dead end reflects +1, so the
    // cap sees 2·(2/3)·ΔH from t = (100 + 30)/c until the stub's reflection returns from the tee.
    const long step = simulation.stepsTaken();
    if (step > 130 && step < 190) {
      ASSERT_NEAR(simulation.nodeHead(cap), 100.0 + 4.0 / 3.0 * jump, 1e-9) << step;
    }
  });
  ASSERT_TRUE(range.finite);
  RecordProperty("tee_moc_max_over_joukowsky", std::to_string((range.max - 100.0) / jump));
  // No wave leaving the tee exceeds ΔH (it transmits 2/3 and reflects −1/3 of what arrives) and a
  // closed end at most doubles what arrives: 2ΔH. Measured 1.73 ΔH (4/3 plus the stub's echoes).
  EXPECT_LE(range.max, 100.0 + 2.0 * jump);
  EXPECT_GE(range.min, 100.0 - 2.0 * jump);
}

TEST(TeeWithDeadEnd, SphNetworkStaysBoundedAndLosesEnergy) {
  const SphWindowedRun run = runSphWithWindowedEnergy(kTee);
  const HeadRange& range = run.range;
  const std::vector<double>& energy = run.energy;
  const double jump = run.jump;
  ASSERT_TRUE(range.finite);
  RecordProperty("tee_sph_max_over_joukowsky", std::to_string((range.max - 100.0) / jump));
  // The MOC bound 2ΔH: the SPH valve spike (1.40 ΔH, first steps only) stays below it, and the
  // viscosity rounds the dead-end doubling (measured 1.55 ΔH).
  EXPECT_LE(range.max, 100.0 + 2.0 * jump);
  EXPECT_GE(range.min, 100.0 - 2.0 * jump);
  for (std::size_t i = 1; i < energy.size(); ++i) EXPECT_LT(energy[i], energy[i - 1]) << i;
}

// A 0.3 m pipe between two 100 m pipes (all d = 0.1 m, c = 1000 m/s, dx = 1 m requested).
const char* kShortPipe = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 1.0, time_step: TIMESTEP}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: upper, type: junction}
  - {name: lower, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: first, from: reservoir, to: upper, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: short, from: upper, to: lower, length: 0.3, diameter: 0.1, wave_speed: 1000.0}
  - {name: last, from: lower, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
)";

std::string withTimeStep(const std::string& rule) {
  std::string text = kShortPipe;
  text.replace(text.find("TIMESTEP"), 8, rule);
  return text;
}

TEST(VeryShortPipe, UnderTheCourantRuleItSetsTheTimeStepAndAdjustmentsStayBounded) {
  Simulation simulation(testing::networkFromText(withTimeStep("{courant: 1.0}")));
  const TimeStepPlan& plan = simulation.plan();
  // The short pipe asks for one reach of 0.3 m, so it limits Δt_max = 0.3 m / c = 3e-4 s, where the
  // long pipes would get 333 reaches at +0.1 %; the minimiser (theory.md §4) may take a Δt down to
  // Δt_max/2 that does better, and every adjustment stays within 1/(2N) for every pipe.
  EXPECT_EQ(plan.limitingPipe, "short");
  EXPECT_NEAR(plan.largestAllowedDt, 3e-4, 1e-15);
  EXPECT_LE(plan.dt, plan.largestAllowedDt);
  EXPECT_GE(plan.dt, 0.5 * plan.largestAllowedDt);
  EXPECT_LE(plan.largestAdjustment, 100.0 / (333.0 * 0.3) - 1.0 + 1e-12);  // the old rule: 333 reaches, +0.1 %
  double largest = 0.0;
  for (const PipeGrid& grid : plan.pipes) {
    EXPECT_LE(std::abs(grid.waveSpeedAdjustment), 0.5 / grid.reaches + 1e-12);
    largest = std::max(largest, std::abs(grid.waveSpeedAdjustment));
  }
  EXPECT_LT(largest, 2e-3);
  const double jump = stability::joukowskyHead(simulation, 2);
  const int valve = simulation.nodeIndex("valve");
  const HeadRange range = stability::runTracking(simulation, [&] {
    // Until the front reaches `short` (N_last steps), the valve sees the Joukowsky head of the
    // adjusted impedance B' = c'/(gA): exact at Courant 1.
    const long step = simulation.stepsTaken();
    if (step > 1 && step < plan.pipes[2].reaches) {
      ASSERT_NEAR(simulation.nodeHead(valve), 100.0 + jump * (1.0 + plan.pipes[2].waveSpeedAdjustment), 1e-9);
    }
  });
  ASSERT_TRUE(range.finite);
  // The adjustment makes the three pipes' impedances differ by ≤ 0.1 %; reflections of that size
  // can only move the plateaus by a few times the adjustment.
  RecordProperty("short_pipe_max_over_joukowsky", std::to_string((range.max - 100.0) / jump));
  EXPECT_LE(range.max, 100.0 + jump * (1.0 + 4.0 * largest));
  EXPECT_GE(range.min, 100.0 - jump * (1.0 + 4.0 * largest));
}

TEST(VeryShortPipe, UnderAFixedTimeStepTheAdjustmentIsRefusedNamingThePipe) {
  // With `dt` the short pipe would get one reach and c' = 0.3 m / 1 ms = 300 m/s (−70 %): not the
  // pipe the user described, so the set-up refuses it (bound 5 % by default) at the pipe's line.
  try {
    Simulation simulation(testing::networkFromText(withTimeStep("{dt: 1.0e-3}")));
    ADD_FAILURE() << "a −70 % wave-speed adjustment was accepted";
  } catch (const InputError& error) {
    ASSERT_EQ(error.diagnostics().size(), 1u);
    EXPECT_NE(error.diagnostics()[0].message.find("MOC pipe 'short'"), std::string::npos) << error.diagnostics()[0].message;
    EXPECT_NE(error.diagnostics()[0].message.find("-70 %"), std::string::npos) << error.diagnostics()[0].message;
  }
}

TEST(VeryShortPipe, UnderAFixedTimeStepItIsSlowedDownButStaysStable) {
  // Allowed explicitly (max_wave_speed_adjustment: 1), the −70 % pipe is not a stability problem
  // (MOC at Courant 1 is stable for any c'), but it changes the physics: the slowed, low-impedance
  // pipe lets the valve head reach 1.58 ΔH where the true network stays within 1.001 ΔH (test
  // above). Asserted: finite, the adjustment reported, and the heads within 2ΔH (stability
  // sentinel; the closed end at most doubles a wave ≤ ΔH).
  Simulation simulation(testing::networkFromText(withTimeStep("{dt: 1.0e-3, max_wave_speed_adjustment: 1.0}")));
  EXPECT_NEAR(simulation.plan().pipes[1].waveSpeedAdjustment, -0.7, 1e-12);
  const double jump = stability::joukowskyHead(simulation, 2);
  const HeadRange range = stability::runTracking(simulation);
  ASSERT_TRUE(range.finite);
  RecordProperty("short_pipe_dt_max_over_joukowsky", std::to_string((range.max - 100.0) / jump));
  EXPECT_LE(range.max, 100.0 + 2.0 * jump);
  EXPECT_GE(range.min, 100.0 - 2.0 * jump);
}

// 500 m and 1 m reservoirs joined through a junction (a strong through-flow of ≈ 5 m/s), with a
// branch to a valve that shuts linearly over 0.1 s (< 2L/c = 0.4 s of the branch: full Joukowsky).
const char* kTwoReservoirs = R"(
simulation: {duration: 10.0, time_step: {courant: 1.0}}
defaults: {friction: steady, dx: 5.0}
nodes:
  - {name: high, type: reservoir, head: 500.0}
  - {name: low, type: reservoir, head: 1.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.01, maneuver: {type: linear, start: 1.0, end: 1.1}}
pipes:
  - {name: upstream, from: high, to: joint, length: 1000.0, diameter: 0.3, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: downstream, from: joint, to: low, length: 1000.0, diameter: 0.3, wave_speed: 1000.0, roughness: 1.0e-4}
  - {name: branch, from: joint, to: valve, length: 200.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1.0e-4,
     solver: SOLVER}
)";

TEST(TwoReservoirsAtVeryDifferentHeads, BothSolversHoldTheSteadyStateThenStayBounded) {
  for (const char* solver : {"moc", "sph"}) {
    SCOPED_TRACE(solver);
    Simulation simulation(testing::networkFromText(withSolver(kTwoReservoirs, solver)));
    const SteadyState& steady = simulation.steadyState();
    const int joint = simulation.nodeIndex("joint"), valve = simulation.nodeIndex("valve");
    const double jump = stability::joukowskyHead(simulation, 2);
    double drift = 0.0;
    const HeadRange range = stability::runTracking(simulation, [&] {
      if (simulation.time() < 1.0) {
        drift = std::max({drift, std::abs(simulation.nodeHead(joint) - steady.nodeHead[joint]),
                          std::abs(simulation.nodeHead(valve) - steady.nodeHead[valve])});
      }
    });
    ASSERT_TRUE(range.finite);
    // The discrete steady state is an exact fixed point of both schemes (theory.md §2, sph.md).
    EXPECT_LT(drift, 1e-9 * 500.0);
    // No head above the highest reservoir plus the branch's Joukowsky head (line packing along
    // the branch cannot exceed it), nor below the lowest reservoir minus it.
    RecordProperty(std::string(solver) + "_two_reservoirs_max_m", std::to_string(range.max));
    EXPECT_LE(range.max, 500.0 + jump);
    EXPECT_GE(range.min, 1.0 - jump);
  }
}

}  // namespace
}  // namespace surge
