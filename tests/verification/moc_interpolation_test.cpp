// MOC at Courant < 1 with space-line interpolation (`moc: {interpolation: space_line}`, docs/theory.md
// §4): the Joukowsky plateaus keep their exact value while the fronts smear; first-order convergence
// to the exact (Courant-1) solution on a smooth closure; no drift with friction; wave energy never
// grows; a network mixing Courant-1 and interpolated pipes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "test_networks.hpp"
#include "copy_of.hpp"

namespace surge {
namespace {

constexpr double kFlow = 0.00392699081698724;  // m³/s: U0 = 0.5 m/s in d = 0.1 m

// Reservoir (100 m) → 100 m pipe at c = 1000 m/s → valve, frictionless; Δt = Cr·dx/c.
std::string singlePipe(double courant, double dx, const std::string& maneuver, double duration, bool interpolated = true) {
  std::ostringstream text;
  text.precision(17);
  text << "fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}\n"
       << "simulation: {duration: " << duration << ", time_step: {courant: " << courant << "}}\n"
       << "defaults: {friction: none, dx: " << dx << "}\n"
       << "nodes:\n  - {name: reservoir, type: reservoir, head: 100.0}\n"
       << "  - {name: valve, type: end_valve, initial_flow: " << kFlow << maneuver << "}\n"
       << "pipes:\n  - {name: pipe, from: reservoir, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0"
       << (interpolated ? ", moc: {interpolation: space_line}" : "") << "}\n";
  return text.str();
}

double joukowskyHead() { return 1000.0 / 9.81 * (kFlow / (std::numbers::pi * 0.01 / 4.0)); }

TEST(MocInterpolation, JoukowskyPlateausAreExactAndFrontsSmear) {
  const double jump = joukowskyHead();
  for (double courant : {0.5, 0.7, 0.9}) {
    SCOPED_TRACE(courant);
    Simulation simulation(testing::networkFromText(singlePipe(courant, 1.0, ", maneuver: {type: instantaneous, time: 0.0}", 0.8)));
    ASSERT_TRUE(simulation.plan().pipes[0].interpolated);
    ASSERT_NEAR(simulation.plan().pipes[0].courant, courant, 1e-12);
    EXPECT_EQ(simulation.plan().pipes[0].waveSpeed, 1000.0);  // the true wave speed, no adjustment
    simulation.run();
    const Recording& recording = simulation.recording();
    const int valve = simulation.nodeIndex("valve");
    // Mid-plateau k at t = (2k+1) L/c: the nearest fronts are L away. Space-line interpolation
    // diffuses with D = c Δx (1 − Cr)/2, so a front born at t = 0 has a width
    // σ = √(Δx (1 − Cr) c t) ≤ √(1 m · 0.5 · 700 m) = 18.7 m ≤ L/5.3 by k = 3: its tail at L is
    // erfc(5.3/√2)/2 ≈ 1e-7 of the 2ΔH step. Hence 1e-5 ΔH.
    for (int k = 0; k < 4; ++k) {
      const long step = std::lround((2 * k + 1) * 0.1 / simulation.plan().dt);
      const double expected = 100.0 + (k % 2 == 0 ? jump : -jump);
      EXPECT_NEAR(recording.nodeHead[valve][step], expected, 1e-5 * jump) << "plateau " << k;
    }
    // The front itself is smeared: 5 steps after it reaches the valve (t = 2L/c + 5Δt, ≈ 1σ behind
    // its centre at Cr = 0.9, more at smaller Cr) the head is still > 1 % of ΔH from the new plateau.
    const long afterFront = std::lround(0.2 / simulation.plan().dt) + 5;
    EXPECT_GT(std::abs(recording.nodeHead[valve][afterFront] - (100.0 - jump)), 1e-2 * jump);
    // Never beyond the exact range (no overshoot: the interpolation is a convex combination).
    for (double head : recording.nodeHead[valve]) {
      EXPECT_LE(head, 100.0 + jump * (1.0 + 1e-12));
      EXPECT_GE(head, 100.0 - jump * (1.0 + 1e-12));
    }
  }
}

// Valve head at every step of a run whose valve follows `table` (t s, ξ -).
std::vector<double> valveSeries(const std::string& text, std::vector<std::pair<double, double>> table) {
  NetworkDefinition network = testing::networkFromText(text);
  for (NodeDefinition& node : network.nodes) {
    if (node.kind != NodeKind::end_valve) continue;
    node.maneuver.kind = ManeuverDefinition::Kind::table;
    node.maneuver.points = std::move(table);
  }
  Simulation simulation(std::move(network));
  simulation.run();
  return simulation.recording().nodeHead[simulation.nodeIndex("valve")];
}

TEST(MocInterpolation, ConvergesAtFirstOrderToTheCourantOneSolution) {
  // Smooth closure: ξ = (1 + cos(π t/T))/2 over T = 4L/c = 0.4 s (400 table points, so the table's
  // kinks are O(1e-5) in slope), 0.8 s simulated. The reference is MOC at Courant 1 with dx = 0.05 m:
  // exact at its grid times (frictionless, algebraic boundaries), which contain every time of the
  // interpolated runs (Δt = 0.5·dx/c, dx = 4 … 0.5 m).
  std::vector<std::pair<double, double>> table;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.4 * k / 400.0;
    table.emplace_back(t, 0.5 * (1.0 + std::cos(std::numbers::pi * t / 0.4)));
  }
  const std::vector<double> reference = valveSeries(singlePipe(1.0, 0.05, "", 0.8, false), table);
  std::vector<double> errors;
  for (double dx : {4.0, 2.0, 1.0, 0.5}) {
    const std::vector<double> series = valveSeries(singlePipe(0.5, dx, "", 0.8), table);
    const long stride = std::lround(0.5 * dx / 0.05);  // reference steps per interpolated step
    double sum = 0.0;
    for (std::size_t n = 0; n < series.size(); ++n) {
      const double difference = series[n] - reference[n * stride];
      sum += difference * difference;
    }
    errors.push_back(std::sqrt(sum / series.size()));
  }
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    const double order = std::log2(errors[k] / errors[k + 1]);
    RecordProperty("order_dx_" + std::to_string(k), std::to_string(order));
    RecordProperty("rms_error_m_" + std::to_string(k), std::to_string(errors[k]));
    // Space-line interpolation is first order (modified equation: diffusion c Δx (1 − Cr)/2); the
    // band allows for the pre-asymptotic coarse grids.
    EXPECT_GT(order, 0.8) << k;
    EXPECT_LT(order, 1.3) << k;
  }
}

// Largest head change along the pipe over 5000 steps with no maneuver.
double steadyDrift(const char* friction, bool interpolated) {
  const std::string text = std::string(R"(
simulation: {duration: 5.0, time_step: {courant: 0.6}}
defaults: {dx: 1.0, friction: )") + friction + R"(}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: valve, type: end_valve, initial_flow: 0.01}
pipes:
  - {name: pipe, from: reservoir, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0, roughness: 1.0e-4)" +
                           (interpolated ? ", moc: {interpolation: space_line}}" : "}");
  Simulation simulation(testing::networkFromText(text));
  const std::vector<double> initial = testing::copyOf(simulation.pipeHeads(0));
  EXPECT_GT(initial.front() - initial.back(), 1.0) << friction;  // a real friction gradient
  for (int n = 0; n < 5000; ++n) simulation.step();
  double drift = 0.0;
  for (std::size_t i = 0; i < initial.size(); ++i) drift = std::max(drift, std::abs(simulation.pipeHeads(0)[i] - initial[i]));
  return drift;
}

TEST(MocInterpolation, HoldsTheSteadyStateWithFriction) {
  // Uniform Q and a linear head give the same foot values in both interpolations, so the steady
  // state is the discrete one (theory.md §4). Frozen λ: only the Newton residual and round-off move
  // it, 1e-8 m as for the shipped networks (shipped_networks_test.cpp). Quasi-steady λ comes from a
  // table whose interpolation error the steady solve (direct Swamee) does not share, so the
  // Courant-1 kernel drifts too: the interpolated one may not drift more than twice as far.
  const double frozen = steadyDrift("steady", true);
  EXPECT_LT(frozen, 1e-8);
  const double quasi = steadyDrift("quasi_steady", true), quasiCourantOne = steadyDrift("quasi_steady", false);
  EXPECT_LT(quasi, 1e-8 + 2.0 * quasiCourantOne);
  RecordProperty("drift_m_steady", std::to_string(frozen * 1e9) + "e-9");
  RecordProperty("drift_m_quasi_steady", std::to_string(quasi * 1e9) + "e-9");
  RecordProperty("drift_m_quasi_steady_courant_one", std::to_string(quasiCourantOne * 1e9) + "e-9");
}

TEST(MocInterpolation, WaveEnergyNeverGrowsAndMassBalanceIsStated) {
  // Closed valve, no friction: the exact energy is conserved; the interpolated scheme is a convex
  // combination of neighbouring characteristic values, so it can only lose energy (numerical
  // damping). Slack 1e-12 relative: round-off.
  Simulation simulation(testing::networkFromText(singlePipe(0.7, 1.0, ", maneuver: {type: instantaneous, time: 0.0}", 2.0)));
  simulation.step();
  double previous = testing::waveEnergy(simulation, 0, 100.0);
  const double first = previous;
  while (simulation.stepsTaken() < simulation.plan().steps) {
    simulation.step();
    const double energy = testing::waveEnergy(simulation, 0, 100.0);
    ASSERT_LE(energy, previous * (1.0 + 1e-12)) << simulation.time();
    previous = energy;
  }
  RecordProperty("energy_left_after_5_periods", std::to_string(previous / first));
  EXPECT_LT(previous, first);  // damping is real at Cr = 0.7
  // Mass: interpolation moves volume between reaches, so the balance is no longer exact to round-off;
  // measured ≈ 1e-3 relative here; 1e-2 as for the shipped networks.
  RecordProperty("mass_balance_relative_error", std::to_string(simulation.massBalance().relativeError()));
  EXPECT_LT(simulation.massBalance().relativeError(), 1e-2);
}

TEST(MocInterpolation, NetworkMixingCourantOneAndInterpolatedPipes) {
  // upstream: Courant 1, 100 m at 1000 m/s, limits Δt = 1 ms. downstream: interpolated, 37.3 m at
  // 900 m/s, 37 reaches: Cr = 0.893. Equal diameters, so the front from the valve transmits into
  // upstream with T = 2 c_up/(c_up + c_down) (physics.md §7.2).
  const char* text = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.5, time_step: {courant: 1.0}}
defaults: {friction: none, dx: 1.0}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: joint, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.00392699081698724, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: upstream, from: reservoir, to: joint, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: downstream, from: joint, to: valve, length: 37.3, diameter: 0.1, wave_speed: 900.0,
     moc: {interpolation: space_line}}
)";
  Simulation simulation(testing::networkFromText(text));
  const TimeStepPlan& plan = simulation.plan();
  ASSERT_DOUBLE_EQ(plan.dt, 1e-3);
  EXPECT_EQ(plan.pipes[0].reaches, 100);
  EXPECT_FALSE(plan.pipes[0].interpolated);
  EXPECT_TRUE(plan.pipes[1].interpolated);
  EXPECT_NEAR(plan.pipes[1].courant, 900.0 * 1e-3 / (37.3 / 37), 1e-12);
  EXPECT_EQ(plan.pipes[1].waveSpeedAdjustment, 0.0);
  const double jump = 900.0 / 9.81 * 0.5;  // c_down U0 / g
  const double transmitted = 2.0 * 1000.0 / 1900.0 * jump;
  const int valve = simulation.nodeIndex("valve"), joint = simulation.nodeIndex("joint");
  double worstValve = 0.0, worstJoint = 0.0;
  while (simulation.stepsTaken() < plan.steps) {
    simulation.step();
    const double t = simulation.time();
    // The scheme's domain of dependence grows by one reach per step, so for the first 2 × 37 steps
    // nothing from the junction reaches the valve: the state it sees is uniform and its head is the
    // Joukowsky head of its own pipe, exact to round-off.
    if (t < 0.0735) worstValve = std::max(worstValve, std::abs(simulation.nodeHead(valve) - 100.0 - jump));
    // The junction after the front (41.4 ms, width σ ≈ 2 m ≈ 2.2 ms) and before the valve's
    // reflection (124 ms, σ ≈ 3.9 ms): from 60 to 105 ms at least 4.9σ from either, so 1e-4 ΔH.
    if (t > 0.06 && t < 0.105) worstJoint = std::max(worstJoint, std::abs(simulation.nodeHead(joint) - 100.0 - transmitted));
  }
  EXPECT_LT(worstValve, 1e-9 * jump);
  EXPECT_LT(worstJoint, 1e-4 * jump);
  RecordProperty("junction_plateau_error_over_jump", std::to_string(worstJoint / jump));
}

}  // namespace
}  // namespace surge
