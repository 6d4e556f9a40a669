// Time step planning: Δt from the limiting pipe and the adjustment minimiser, reaches and wave-speed
// adjustment per pipe, the largest working Δt of a pipe beyond the bound (docs/theory.md §4).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "surge/time_step_plan.hpp"
#include "test_networks.hpp"

namespace surge {
namespace {

// Round-off of L/(N c Δt) − 1 for the lengths and speeds used here.
constexpr double kRoundOff = 1e-12;

const char* kTwoPipes = R"(
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {dx: 1.0, friction: none}
nodes:
  - {name: r, type: reservoir, head: 10}
  - {name: j, type: junction}
  - {name: e, type: dead_end}
pipes:
  - {name: short, from: r, to: j, length: 10.0, diameter: 0.1, wave_speed: 1000.0}
  - {name: long, from: j, to: e, length: 95.5, diameter: 0.1, wave_speed: 1100.0}
)";

// The rule before the minimiser: Δt = Δt_max, N_i = max(1, round(L_i/(c_i Δt))); its largest |adjustment|.
double oldRuleLargestAdjustment(const NetworkDefinition& network, double dt) {
  double largest = 0.0;
  for (const PipeDefinition& pipe : network.pipes) {
    if (!network.isCourantOneMoc(pipe)) continue;
    const double reaches = std::max(1.0, std::round(pipe.length / (pipe.waveSpeed * dt)));
    largest = std::max(largest, std::abs(pipe.length / reaches / dt / pipe.waveSpeed - 1.0));
  }
  return largest;
}

// What every plan under the Courant rule must satisfy: Δt in [(1 − r) Δt_max, Δt_max], no pipe coarser
// than requested, SPH and interpolated pipes at Courant ≤ Cr, never worse than the old rule.
void expectPlanProperties(const NetworkDefinition& network, const TimeStepPlan& plan) {
  EXPECT_LE(plan.dt, plan.largestAllowedDt);
  EXPECT_GE(plan.dt, (1.0 - network.timeStep.maxStepReduction) * plan.largestAllowedDt);
  const double courant = network.timeStep.courant.value_or(1.0);
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    const PipeDefinition& pipe = network.pipes[p];
    const PipeGrid& grid = plan.pipes[p];
    const double requested = pipe.reaches ? *pipe.reaches : std::max(1.0, std::round(pipe.length / pipe.dx.value_or(*network.defaultDx)));
    EXPECT_GE(grid.reaches, requested) << pipe.name;
    if (!network.isCourantOneMoc(pipe)) {
      EXPECT_LE(grid.courant, courant * (1.0 + kRoundOff)) << pipe.name;
    }
  }
  EXPECT_LE(plan.largestAdjustment, oldRuleLargestAdjustment(network, plan.largestAllowedDt) + kRoundOff);
}

TEST(TimeStepPlan, LimitingPipeBoundsTheStepAndTheMinimiserBeatsTheOldRule) {
  const NetworkDefinition network = testing::networkFromText(kTwoPipes);
  const TimeStepPlan plan = planTimeSteps(network);
  // long: dx 95.5/96 m at 1100 m/s → 0.9044 ms, shorter than short's 1 ms.
  EXPECT_EQ(plan.limitingPipe, "long");
  EXPECT_DOUBLE_EQ(plan.largestAllowedDt, 95.5 / 96.0 / 1100.0);
  // The old rule left `short` at 11 reaches, +0.55 %; a smaller Δt does better.
  EXPECT_NEAR(oldRuleLargestAdjustment(network, plan.largestAllowedDt), 10.0 / 11.0 / plan.largestAllowedDt / 1000.0 - 1.0, 1e-15);
  expectPlanProperties(network, plan);
  EXPECT_LT(plan.largestAdjustment, 0.5 * oldRuleLargestAdjustment(network, plan.largestAllowedDt));
  for (std::size_t p = 0; p < 2; ++p) {
    const PipeGrid& grid = plan.pipes[p];
    EXPECT_NEAR(grid.waveSpeed, network.pipes[p].length / grid.reaches / plan.dt, 1e-9);
    EXPECT_NEAR(grid.waveSpeedAdjustment, grid.waveSpeed / network.pipes[p].waveSpeed - 1.0, 1e-15);
    EXPECT_LE(std::abs(grid.waveSpeedAdjustment), plan.largestAdjustment);
  }
  RecordProperty("old_rule_largest_adjustment", std::to_string(oldRuleLargestAdjustment(network, plan.largestAllowedDt)));
  RecordProperty("minimiser_largest_adjustment", std::to_string(plan.largestAdjustment));
  EXPECT_EQ(plan.steps, static_cast<long>(std::ceil(1.0 / plan.dt * (1 - 1e-12))));
}

TEST(TimeStepPlan, ASlightlySmallerStepMakesEveryPipeExact) {
  // main: 100 m, 10 reaches at 1000 m/s → Δt_max = 10 ms. side: 200/11 m, x = 1.818 at Δt_max: the
  // old rule gives it 2 reaches at −9.1 % (beyond the 5 % bound). At Δt = 1/110 s (main with 11
  // reaches) side has exactly 2: both exact.
  const char* text = R"(
simulation: {duration: 1.0, time_step: {courant: 1.0}}
defaults: {friction: none}
nodes:
  - {name: r, type: reservoir, head: 10}
  - {name: j, type: junction}
  - {name: e, type: dead_end}
pipes:
  - {name: main, from: r, to: j, length: 100.0, diameter: 0.1, wave_speed: 1000.0, reaches: 10}
  - {name: side, from: j, to: e, length: 18.181818181818182, diameter: 0.1, wave_speed: 1000.0, reaches: 1}
)";
  const NetworkDefinition network = testing::networkFromText(text);
  const TimeStepPlan plan = planTimeSteps(network);
  EXPECT_NEAR(oldRuleLargestAdjustment(network, plan.largestAllowedDt), 1.0 / 11.0, 1e-12);
  expectPlanProperties(network, plan);
  EXPECT_NEAR(plan.dt, 1.0 / 110.0, 1e-15);
  EXPECT_EQ(plan.pipes[0].reaches, 11);
  EXPECT_EQ(plan.pipes[1].reaches, 2);
  EXPECT_LT(plan.largestAdjustment, kRoundOff);
}

TEST(TimeStepPlan, TheStepReductionBoundsTheSearch) {
  // kTwoPipes: at r = 0 the plan is Δt_max (the old rule); a deeper bracket can only do better, and
  // every plan stays inside its own bracket.
  NetworkDefinition network = testing::networkFromText(kTwoPipes);
  double previous = std::numeric_limits<double>::infinity();
  for (double reduction : {0.0, 0.1, 0.5}) {
    network.timeStep.maxStepReduction = reduction;
    const TimeStepPlan plan = planTimeSteps(network);
    expectPlanProperties(network, plan);
    if (reduction == 0.0) {
      EXPECT_EQ(plan.dt, plan.largestAllowedDt);
    }
    EXPECT_LE(plan.largestAdjustment, previous + kRoundOff) << reduction;
    previous = plan.largestAdjustment;
  }
}

TEST(TimeStepPlan, ASinglePipeKeepsItsStepBitwise) {
  // The reference rigs' grid: Δt = Cr·dx/c exactly, whatever the minimiser compares.
  for (const char* courant : {"1.0", "0.5"}) {
    std::string text = R"(
simulation: {duration: 1.0, time_step: {courant: COURANT}}
defaults: {friction: none, dx: 0.02}
nodes:
  - {name: r, type: reservoir, head: 10}
  - {name: e, type: dead_end}
pipes:
  - {name: pipe, from: r, to: e, length: 15.22, diameter: 0.02, wave_speed: 1250.0}
)";
    text.replace(text.find("COURANT"), 7, courant);
    const TimeStepPlan plan = planTimeSteps(testing::networkFromText(text));
    EXPECT_EQ(plan.dt, std::stod(courant) * (15.22 / 761 / 1250.0)) << courant;
    EXPECT_EQ(plan.pipes[0].reaches, static_cast<int>(std::lround(761 / std::stod(courant))));
  }
}

TEST(TimeStepPlan, FixedStepGivesReachesFromTravelTime) {
  NetworkDefinition network = testing::networkFromText(kTwoPipes);
  network.timeStep.courant.reset();
  network.timeStep.dt = 0.002;
  const TimeStepPlan plan = planTimeSteps(network);
  EXPECT_EQ(plan.pipes[0].reaches, 5);
  EXPECT_EQ(plan.pipes[1].reaches, 43);  // 95.5 / 2.2 = 43.4: 43 (+0.95 %) beats 44 (−1.34 %)
  EXPECT_EQ(plan.steps, 500);
  EXPECT_EQ(plan.dt, 0.002);
  EXPECT_EQ(plan.candidatesEvaluated, 1);
  EXPECT_TRUE(plan.limitingPipe.empty());
}

TEST(TimeStepPlan, ReachesMinimiseTheAdjustmentNotTheRoundingError) {
  // x = L/(cΔt) = 5.47: 5 reaches give +9.4 %, 6 give −8.8 %; round() would take 5.
  EXPECT_EQ(courantOneReaches(5.47, 1.0), 6);
  EXPECT_EQ(courantOneReaches(5.44, 1.0), 5);  // +8.8 % against −9.3 %
  EXPECT_EQ(courantOneReaches(0.2, 1.0), 1);   // never below one reach
  EXPECT_EQ(courantOneReaches(7.0, 1.0), 7);
}

TEST(TimeStepPlan, LargestWorkingStepOfAPipeTooShortForOneReach) {
  // L/c = 0.3 ms at Δt = 1 ms: one reach at −70 %. The largest Δt within 5 %: L/(c·0.95).
  const WorkingTimeStep working = largestWorkingTimeStep(3e-4, 1e-3, 0.05);
  EXPECT_EQ(working.reaches, 1);
  EXPECT_NEAR(working.dt, 3e-4 / 0.95, 1e-18);
  EXPECT_NEAR(3e-4 / working.dt - 1.0, -0.05, kRoundOff);  // exactly on the bound
}

TEST(TimeStepPlan, LargestWorkingStepIsTheLargestBelowTheGivenOne) {
  // L/c = 1.5 ms at Δt = 1 ms: 1 reach +50 %, 2 reaches −25 %. N* = ⌈1.5/0.95⌉ = 2, Δt' = 1.5/1.9 ms.
  const double travel = 1.5e-3, bound = 0.05;
  const WorkingTimeStep working = largestWorkingTimeStep(travel, 1e-3, bound);
  EXPECT_EQ(working.reaches, 2);
  EXPECT_NEAR(working.dt, travel / 1.9, 1e-18);
  // Brute force: no Δt in (Δt', 1 ms] has a whole N within the bound; Δt' itself has one.
  auto works = [&](double dt) {
    const int n = courantOneReaches(travel, dt);
    return std::abs(travel / (n * dt) - 1.0) <= bound + kRoundOff;
  };
  EXPECT_TRUE(works(working.dt));
  for (int k = 1; k <= 10000; ++k) {
    const double dt = working.dt + (1e-3 - working.dt) * k / 10000.0;
    ASSERT_FALSE(works(dt)) << dt;
  }
  // Within the bound already: Δt itself.
  EXPECT_EQ(largestWorkingTimeStep(travel, travel / 2.02, bound).dt, travel / 2.02);
}

TEST(TimeStepPlan, ScalesToTenThousandPipes) {
  // The minimiser costs O(pipes × candidates): the scaling is the bound of at most 257 candidates,
  // asserted on 10 000 pipes of random lengths (5–500 m, 1 m reaches). Their time is recorded
  // (about 20 ms here), not asserted: a timed test fails on a loaded CI machine and proves nothing
  // on a fast one.
  NetworkDefinition network;
  network.timeStep.courant = 1.0;
  network.defaultDx = 1.0;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> length(5.0, 500.0), speed(900.0, 1400.0);
  for (int p = 0; p < 10000; ++p) {
    PipeDefinition pipe;
    pipe.name = "p";
    pipe.name += std::to_string(p);  // not "p" + …: GCC 12 warns falsely (-Wrestrict, its bug 105329)
    pipe.length = length(random);
    pipe.waveSpeed = speed(random);
    network.pipes.push_back(pipe);
  }
  network.duration = 1.0;
  const auto begin = std::chrono::steady_clock::now();
  const TimeStepPlan plan = planTimeSteps(network);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_LE(plan.candidatesEvaluated, 257);
  expectPlanProperties(network, plan);
  RecordProperty("plan_seconds_10000_pipes", std::to_string(seconds));
  RecordProperty("largest_adjustment_10000_pipes", std::to_string(plan.largestAdjustment));
  RecordProperty("old_rule_largest_adjustment_10000_pipes",
                 std::to_string(oldRuleLargestAdjustment(network, plan.largestAllowedDt)));
}

class ShippedNetworkPlan : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedNetworkPlan, AdjustmentsWithinTheBoundAndNeverWorseThanTheOldRule) {
  const NetworkDefinition network = loadNetworkFile(GetParam());
  const TimeStepPlan plan = planTimeSteps(network);
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    if (network.isCourantOneMoc(network.pipes[p])) {
      EXPECT_LE(std::abs(plan.pipes[p].waveSpeedAdjustment), plan.adjustmentBound) << network.pipes[p].name;
    } else {
      EXPECT_EQ(plan.pipes[p].waveSpeedAdjustment, 0.0) << network.pipes[p].name;
    }
  }
  if (!network.timeStep.dt) {
    expectPlanProperties(network, plan);
    RecordProperty("old_rule_largest_adjustment", std::to_string(oldRuleLargestAdjustment(network, plan.largestAllowedDt)));
  }
  RecordProperty("largest_adjustment", std::to_string(plan.largestAdjustment));
  RecordProperty("dt_over_largest_allowed", std::to_string(plan.dt / plan.largestAllowedDt));
}

INSTANTIATE_TEST_SUITE_P(Networks, ShippedNetworkPlan, ::testing::ValuesIn(testing::shippedNetworkFiles()),
                         testing::networkTestName);

TEST(TimeStepPlan, CommandLineDxOverridesEveryPipe) {
  NetworkDefinition network = testing::networkFromText(kTwoPipes);
  RunOverrides overrides;
  overrides.dx = 0.5;
  overrides.duration = 2.0;
  applyOverrides(network, overrides);
  const TimeStepPlan plan = planTimeSteps(network);
  EXPECT_GE(plan.pipes[1].reaches, 191);
  expectPlanProperties(network, plan);
  EXPECT_DOUBLE_EQ(network.duration, 2.0);
}

}  // namespace
}  // namespace surge
