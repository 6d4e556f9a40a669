// SPH pipes inside networks: beside MOC pipes at junctions, on the seed's rig against MOC, with every
// friction model, and the stability limits reported with their location.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <numbers>

#include "test_networks.hpp"

namespace surge {
namespace {

double impedance(double waveSpeed, double diameter, double gravity) {
  return waveSpeed / (gravity * std::numbers::pi * diameter * diameter / 4.0);
}

TEST(SphInNetworks, SphPipeBetweenMocPipesTransmitsWithTheExactCoefficients) {
  // reservoir —wide (MOC, 0.2 m)— upper —middle (SPH, 0.14 m)— lower —narrow (MOC, 0.1 m)— valve.
  // The closure front ΔH = B_narrow Q0 crosses `lower` into the SPH pipe (T1) and `upper` into the
  // MOC pipe (T2). Exact plateaus: lower H0 + T1 ΔH for 0.1–0.3 s, upper H0 + T1 T2 ΔH for 0.2–0.4 s.
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.5, time_step: {courant: 1.0}}
defaults: {friction: none, dx: 0.5}
nodes:
  - {name: reservoir, type: reservoir, head: 100.0}
  - {name: upper, type: junction}
  - {name: lower, type: junction}
  - {name: valve, type: end_valve, initial_flow: 0.005, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: wide, from: reservoir, to: upper, length: 100.0, diameter: 0.2, wave_speed: 1000.0}
  - {name: middle, from: upper, to: lower, length: 100.0, diameter: 0.14, wave_speed: 1000.0, solver: sph}
  - {name: narrow, from: lower, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0}
)";
  Simulation simulation(testing::networkFromText(yaml));
  simulation.run();
  const Recording& recording = simulation.recording();
  const double Ba = impedance(1000.0, 0.2, 9.81), Bb = impedance(1000.0, 0.14, 9.81), Bc = impedance(1000.0, 0.1, 9.81);
  const double front = Bc * 0.005;
  const double intoSph = 2.0 * (1.0 / Bc) / (1.0 / Bc + 1.0 / Bb), outOfSph = 2.0 * (1.0 / Bb) / (1.0 / Bb + 1.0 / Ba);
  // Windows start 50 particle transits after each front's arrival, when the SPH front's smeared
  // tail has passed, and end before the next reflection. The front itself is smeared over a few
  // particles and overshoots; the plateau behind it carries the exact jump (mass and momentum are
  // conserved across the pipe), measured within 3e-4 at every sample and 1e-5 on average.
  auto checkPlateau = [&](const std::string& node, double from, double to, double jump) {
    const int index = simulation.nodeIndex(node);
    const double initial = recording.nodeHead[index][0];
    double sum = 0.0, worst = 0.0;
    int count = 0;
    for (std::size_t n = 0; n < recording.time.size(); ++n) {
      if (recording.time[n] < from || recording.time[n] > to) continue;
      const double rise = recording.nodeHead[index][n] - initial;
      sum += rise;
      worst = std::max(worst, std::abs(rise - jump) / jump);
      ++count;
    }
    ASSERT_GT(count, 100);
    EXPECT_NEAR(sum / count, jump, 1e-4 * jump) << node;
    EXPECT_LT(worst, 1e-3) << node;
    RecordProperty(node + "_worst_relative_deviation", std::to_string(worst));
  };
  checkPlateau("lower", 0.15, 0.28, intoSph * front);
  checkPlateau("upper", 0.25, 0.38, intoSph * outOfSph * front);
}

// Deviation of a node's head rise from `jump` over the samples in [from, to], relative to `scale`:
// of the mean rise, and the worst sample.
struct PlateauDeviation {
  double mean = 0.0, worst = 0.0;
  int samples = 0;
};
PlateauDeviation plateauDeviation(const Simulation& simulation, const std::string& node, double from, double to,
                                  double jump, double scale) {
  const Recording& recording = simulation.recording();
  const int index = simulation.nodeIndex(node);
  const double initial = recording.nodeHead[index][0];
  PlateauDeviation deviation;
  double sum = 0.0;
  for (std::size_t n = 0; n < recording.time.size(); ++n) {
    if (recording.time[n] < from || recording.time[n] > to) continue;
    const double rise = recording.nodeHead[index][n] - initial;
    sum += rise;
    deviation.worst = std::max(deviation.worst, std::abs(rise - jump) / scale);
    ++deviation.samples;
  }
  deviation.mean = deviation.samples ? std::abs(sum / deviation.samples - jump) / scale : 1.0;
  return deviation;
}

// Width (s) over which a node's head goes from 10 % to 90 % of a front of height `jump` above
// `base` (relative to the initial head) that arrives after `after` s: the SPH front smearing, measured.
double frontRiseTime(const Simulation& simulation, const std::string& node, double after, double jump, double base) {
  const Recording& recording = simulation.recording();
  const int index = simulation.nodeIndex(node);
  const double initial = recording.nodeHead[index][0];
  double t10 = -1.0, t90 = -1.0;
  for (std::size_t n = 0; n < recording.time.size(); ++n) {
    if (recording.time[n] < after) continue;
    const double fraction = (recording.nodeHead[index][n] - initial - base) / jump;
    if (t10 < 0.0 && fraction >= 0.1) t10 = recording.time[n];
    if (t90 < 0.0 && fraction >= 0.9) t90 = recording.time[n];
  }
  return t90 - t10;
}

TEST(SphInNetworks, TeeOfSphPipesTransmitsAndReflectsWithTheExactCoefficients) {
  // Every pipe SPH: reservoir —main (0.2 m, 200 m)— tee; tee —branch (0.1 m, 150 m)— dead end;
  // tee —feed (0.15 m, 100 m)— valve, shut at t = 0. The closure front ΔH = B_feed Q0 reaches the tee
  // at 0.1 s: T = 2(1/B_feed)/Σ(1/B_i) into main and branch, T − 1 back up the feed.
  const char* yaml = R"(
fluid: {density: 1000, kinematic_viscosity: 1.0e-6, gravity: 9.81}
simulation: {duration: 0.45, time_step: {courant: 1.0}}
defaults: {friction: none, dx: 0.5, solver: sph}
nodes:
  - {name: reservoir, type: reservoir, head: 80.0}
  - {name: tee, type: junction}
  - {name: closed, type: dead_end}
  - {name: valve, type: end_valve, initial_flow: 0.01, maneuver: {type: instantaneous, time: 0.0}}
pipes:
  - {name: main, from: reservoir, to: tee, length: 200.0, diameter: 0.2, wave_speed: 1000.0}
  - {name: branch, from: tee, to: closed, length: 150.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: feed, from: tee, to: valve, length: 100.0, diameter: 0.15, wave_speed: 1000.0}
)";
  Simulation simulation(testing::networkFromText(yaml));
  simulation.run();
  const double Bmain = impedance(1000.0, 0.2, 9.81), Bbranch = impedance(1000.0, 0.1, 9.81);
  const double Bfeed = impedance(1000.0, 0.15, 9.81);
  const double front = Bfeed * 0.01;
  const double transmission = 2.0 * (1.0 / Bfeed) / (1.0 / Bmain + 1.0 / Bbranch + 1.0 / Bfeed);
  // Plateaus, each closing before the next front reaches the node:
  //  tee     from 0.1 s:  H0 + T ΔH                    (the feed's re-reflection returns at 0.3 s)
  //  closed  from 0.25 s: H0 + 2 T ΔH                  (the tee's change at 0.3 s arrives at 0.45 s)
  //  valve   from 0.2 s:  H0 + ΔH + 2 (T − 1) ΔH      (the tee's change at 0.3 s arrives at 0.4 s)
  const struct {
    const char* node;
    double arrival, end, jump;
  } plateaus[] = {{"tee", 0.1, 0.3, transmission * front},
                  {"closed", 0.25, 0.45, 2.0 * transmission * front},
                  {"valve", 0.2, 0.4, (2.0 * transmission - 1.0) * front}};
  for (const auto& plateau : plateaus) {
    // The measured smearing of this front (10–90 % rise time, from the step at its arrival).
    const double start = plateau.node == std::string("valve") ? front : 0.0;  // the valve sits at H0 + ΔH before
    const double rise = frontRiseTime(simulation, plateau.node, plateau.arrival - 0.02, plateau.jump - start, start);
    // Windows open 4 rise times after the nominal arrival, where a diffusive front (10–90 % width
    // 2.56σ) is 10σ past, and close 10 ms before the next front. Errors are relative to the
    // incident front ΔH: what remains there is the ringing of SPH's fronts, whose first overshoot
    // (3.9 % of the jump, physics.md §5) does not shrink with dx. Measured (dx = 0.5 m): rise times
    // 0.0135 / 0.0215 / 0.014 s; mean deviation 2.6e-4 / 1.1e-3 / 8.4e-4, worst sample 1.1e-2 /
    // 3.0e-2 / 2.7e-2 of ΔH at tee / dead end / valve. Bounds: the mean within 2e-3 of ΔH (the
    // plateau carries the exact jump, mass and momentum being conserved at the node; a wrong
    // coefficient, e.g. one impedance left out, is off by > 10 %), every sample within the 5 % the
    // overshoot allows.
    const PlateauDeviation deviation = plateauDeviation(simulation, plateau.node, plateau.arrival + 4.0 * rise,
                                                        plateau.end - 0.01, plateau.jump, front);
    RecordProperty(std::string(plateau.node) + "_front_rise_s", std::to_string(rise));
    RecordProperty(std::string(plateau.node) + "_worst_deviation_of_front", std::to_string(deviation.worst));
    RecordProperty(std::string(plateau.node) + "_mean_deviation_of_front", std::to_string(deviation.mean));
    EXPECT_LT(deviation.mean, 2e-3) << plateau.node;
    EXPECT_LT(deviation.worst, 5e-2) << plateau.node;
    ASSERT_GT(deviation.samples, 100);
  }
}

// Valve head of the seed's rig, test 1, with every pipe on `solver` at `dx`.
Recording rigRecording(const std::string& solver, double dx, FrictionModel friction = FrictionModel::steady) {
  NetworkDefinition network = loadNetworkFile(testing::sourcePath("networks/martins2016_test1.yaml"));
  RunOverrides overrides;
  overrides.solver = solverFromName(solver);
  overrides.dx = dx;
  overrides.friction = friction;
  applyOverrides(network, overrides);
  Simulation simulation(std::move(network));
  simulation.run();
  return simulation.recording();
}

// Relative L2 of the valve head's change from its initial value (the seed's eq. 19 applied to the
// transient part, stricter than on absolute heads, where the 46 m offset dominates).
double relativeL2OfChange(const Recording& run, const Recording& reference, int valve) {
  const std::vector<double>& t = reference.time;
  const std::vector<double>& h = reference.nodeHead[valve];
  double error = 0.0, norm = 0.0;
  for (std::size_t n = 0; n < run.time.size(); ++n) {
    const double time = run.time[n];
    const std::size_t k = std::min<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin(), t.size() - 1);
    const double w = k == 0 ? 0.0 : (time - t[k - 1]) / (t[k] - t[k - 1]);
    const double value = k == 0 ? h[0] : h[k - 1] + w * (h[k] - h[k - 1]);
    error += std::pow(run.nodeHead[valve][n] - value, 2);
    norm += std::pow(value - h[0], 2);
  }
  return std::sqrt(error / norm);
}

TEST(SphInNetworks, SphOnTheReferenceRigConvergesToMoc) {
  // MOC at Courant 1 with steady friction is nearly grid-independent; its dx = 0.005 m run is the
  // reference. Issue #3: L2 < 0.10 at dx = 0.005 m and the peak within 3 % of MOC's. Measured
  // 0.053, 0.033, 0.021 (order ≈ 0.7: the 8th-power closure is nearly a step at its end).
  const Recording reference = rigRecording("moc", 0.005);
  const int valve = 1;
  std::vector<double> errors;
  for (double dx : {0.02, 0.01, 0.005}) {
    const Recording sph = rigRecording("sph", dx);
    errors.push_back(relativeL2OfChange(sph, reference, valve));
    const double peak = sph.nodeExtremes[valve].headMax, referencePeak = reference.nodeExtremes[valve].headMax;
    EXPECT_NEAR(peak, referencePeak, 0.03 * referencePeak) << dx;
    RecordProperty("relative_l2_dx_" + std::to_string(dx), std::to_string(errors.back()));
    RecordProperty("peak_dx_" + std::to_string(dx), std::to_string(peak));
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.10);
  RecordProperty("observed_order", std::to_string(std::log2(errors[1] / errors[2])));
}

TEST(SphInNetworks, EveryFrictionModelRunsOnSphPipesAndDampsInOrder) {
  // Same friction objects as MOC: the last-period valve-head range falls from none to steady to the
  // unsteady models, as on MOC pipes (friction_rig_test.cpp), here at dx = 0.04 m to stay quick.
  std::map<FrictionModel, double> range;
  for (FrictionModel model : {FrictionModel::none, FrictionModel::steady, FrictionModel::quasi_steady, FrictionModel::zielke,
                              FrictionModel::vardy_brown, FrictionModel::vardy_seed, FrictionModel::iab}) {
    const Recording run = rigRecording("sph", 0.04, model);
    double highest = -1e300, lowest = 1e300;
    for (std::size_t n = 0; n < run.time.size(); ++n) {
      if (run.time[n] < 1.0 - 4.0 * 15.22 / 1250.0) continue;
      highest = std::max(highest, run.nodeHead[1][n]);
      lowest = std::min(lowest, run.nodeHead[1][n]);
    }
    ASSERT_TRUE(std::isfinite(highest) && std::isfinite(lowest)) << frictionName(model);
    range[model] = highest - lowest;
    RecordProperty(std::string(frictionName(model)) + "_last_period_range_m", std::to_string(range[model]));
  }
  EXPECT_LT(range[FrictionModel::steady], range[FrictionModel::none]);
  for (FrictionModel model : {FrictionModel::zielke, FrictionModel::vardy_brown, FrictionModel::iab}) {
    EXPECT_LT(range[model], range[FrictionModel::steady] - 10.0) << frictionName(model);
  }
}

TEST(SphInNetworks, SettingsOutsideTheStableRangeAreLocatedErrorsUnlessForced) {
  const std::string yaml = R"(
simulation: {duration: 0.01, time_step: {courant: 1.0}}
defaults: {dx: 1.0, friction: none}
nodes:
  - {name: tank, type: reservoir, head: 50.0}
  - {name: valve, type: end_valve, initial_flow: 0.001}
pipes:
  - {name: main, from: tank, to: valve, length: 100.0, diameter: 0.1, wave_speed: 1000.0, solver: sph,
     sph: {alpha: 3.0}}
)";
  try {
    Simulation simulation(testing::networkFromText(yaml));
    ADD_FAILURE() << "α·Cr = 3 was accepted";
  } catch (const InputError& error) {
    ASSERT_EQ(error.diagnostics().size(), 1u);
    EXPECT_EQ(error.diagnostics()[0].location.line, 8);
    EXPECT_NE(error.diagnostics()[0].message.find("SPH pipe 'main'"), std::string::npos) << error.diagnostics()[0].message;
    EXPECT_NE(error.diagnostics()[0].message.find("force: true"), std::string::npos);
  }
  std::string forced = yaml;
  forced.replace(forced.find("{alpha: 3.0}"), 12, "{alpha: 3.0, force: true}");
  EXPECT_NO_THROW(Simulation(testing::networkFromText(forced)));
}

}  // namespace
}  // namespace surge
