// Choice of the network time step and per-pipe reaches with wave-speed adjustment (docs/theory.md §4).
#include <algorithm>
#include <cmath>
#include <limits>

#include "surge/time_step_plan.hpp"

namespace surge {
namespace {

// The minimiser's candidate set: Δt_max plus, for each of the kShortPipes Courant-1 MOC pipes with the
// fewest reaches at Δt_max (distinct travel times), the Δt = (L/c)/N that make it exact for the
// kZerosPerPipe smallest N ≥ L/(c Δt_max) with Δt ≥ (1 − r) Δt_max. A pipe of N reaches can be off by up to
// 1/(2N+1), so the shortest pipes dominate the largest adjustment; the long ones stay within 1/(2N+1)
// whatever Δt is. At most 1 + 8·32 = 257 candidates, each evaluated over all pipes.
constexpr int kShortPipes = 8;
constexpr int kZerosPerPipe = 32;
// Two candidates whose largest adjustments differ by less than this are equal (round-off of
// L/(N c Δt)); the larger Δt (the cheaper run) wins.
constexpr double kAdjustmentTie = 1e-12;

int reachesFor(double length, double spacing) {
  return static_cast<int>(std::max(1.0, std::round(length / spacing)));
}

// The grid the file asks for: `reaches`, or the spacing dx (pipe, then defaults; the whole pipe when
// neither is given, which only a `dt` rule allows for MOC pipes).
int requestedReaches(const NetworkDefinition& network, const PipeDefinition& pipe) {
  return pipe.reaches ? *pipe.reaches : reachesFor(pipe.length, pipe.dx.value_or(network.defaultDx.value_or(pipe.length)));
}

double adjustmentOf(double travelTime, int reaches, double dt) { return travelTime / (reaches * dt) - 1.0; }

// Largest |adjustment| over the travel times L_i/c_i of the Courant-1 MOC pipes at `dt`.
double largestAdjustmentAt(const std::vector<double>& travelTimes, double dt) {
  double largest = 0.0;
  for (double travel : travelTimes) {
    largest = std::max(largest, std::abs(adjustmentOf(travel, courantOneReaches(travel, dt), dt)));
  }
  return largest;
}

// The candidates Δt ∈ [(1 − r) Δt_max, Δt_max], Δt_max first (see kShortPipes), r = max_step_reduction.
std::vector<double> candidateTimeSteps(std::vector<double> travelTimes, double largestDt, double reduction) {
  std::vector<double> candidates{largestDt};
  std::sort(travelTimes.begin(), travelTimes.end());
  travelTimes.erase(std::unique(travelTimes.begin(), travelTimes.end()), travelTimes.end());
  const std::size_t shortPipes = std::min<std::size_t>(kShortPipes, travelTimes.size());
  for (std::size_t k = 0; k < shortPipes; ++k) {
    const double travel = travelTimes[k];
    int added = 0;
    for (double n = std::max(1.0, std::floor(travel / largestDt)); added < kZerosPerPipe; n += 1.0) {
      const double dt = travel / n;
      if (dt > largestDt) continue;  // the floor itself may lie above Δt_max
      if (dt < (1.0 - reduction) * largestDt) break;
      candidates.push_back(dt);
      ++added;
    }
  }
  return candidates;
}

PipeGrid courantOneGrid(const PipeDefinition& pipe, double dt) {
  PipeGrid grid;
  grid.reaches = courantOneReaches(pipe.length / pipe.waveSpeed, dt);
  grid.dx = pipe.length / grid.reaches;
  grid.waveSpeed = grid.dx / dt;
  grid.waveSpeedAdjustment = grid.waveSpeed / pipe.waveSpeed - 1.0;
  return grid;
}

// SPH and interpolated MOC pipes keep their grid and wave speed and run at Courant c Δt/Δx.
PipeGrid trueWaveSpeedGrid(const PipeDefinition& pipe, int reaches, double dt) {
  PipeGrid grid;
  grid.reaches = reaches;
  grid.dx = pipe.length / reaches;
  grid.waveSpeed = pipe.waveSpeed;
  grid.courant = pipe.waveSpeed * dt / grid.dx;
  return grid;
}

}  // namespace

int courantOneReaches(double travelTime, double dt) {
  const double travelCount = travelTime / dt;  // L/(cΔt): the reaches at exactly Courant 1
  const double lower = std::max(1.0, std::floor(travelCount));
  const double upper = lower + 1.0;
  // |x/N − 1| is x/N − 1 for N ≤ x and 1 − x/N above; the tie falls slightly below N + 1/2.
  return static_cast<int>(travelCount / lower - 1.0 <= 1.0 - travelCount / upper ? lower : upper);
}

WorkingTimeStep largestWorkingTimeStep(double travelTime, double dt, double bound) {
  const int reaches = courantOneReaches(travelTime, dt);
  if (bound >= 1.0 || std::abs(adjustmentOf(travelTime, reaches, dt)) <= bound) return {dt, reaches};
  // Working Δt for N reaches: [L/(N c (1 + b)), L/(N c (1 − b))]; the upper ends fall with N, and the
  // first one not above Δt belongs to N* = ⌈L/(c Δt (1 − b))⌉.
  const int best = static_cast<int>(std::max(1.0, std::ceil(travelTime / (dt * (1.0 - bound)))));
  return {travelTime / (best * (1.0 - bound)), best};
}

TimeStepPlan planTimeSteps(const NetworkDefinition& network) {
  TimeStepPlan plan;
  plan.adjustmentBound = network.timeStep.maxWaveSpeedAdjustment;
  std::vector<double> travelTimes;  // L/c of the Courant-1 MOC pipes
  for (const PipeDefinition& pipe : network.pipes) {
    if (network.isCourantOneMoc(pipe)) travelTimes.push_back(pipe.length / pipe.waveSpeed);
  }
  if (network.timeStep.dt) {
    plan.dt = *network.timeStep.dt;
    plan.largestAllowedDt = plan.dt;
  } else {
    const double courant = network.timeStep.courant.value_or(1.0);
    double smallest = std::numeric_limits<double>::infinity();
    for (const PipeDefinition& pipe : network.pipes) {
      const int reaches = requestedReaches(network, pipe);
      const double travel = pipe.length / reaches / pipe.waveSpeed;
      if (travel < smallest) {
        smallest = travel;
        plan.limitingPipe = pipe.name;
      }
    }
    plan.largestAllowedDt = courant * smallest;
    // Every candidate is ≤ Δt_max, so no pipe is coarser than requested and no SPH or interpolated
    // pipe exceeds Cr; Δt_max comes first and wins ties, so an already exact network keeps it.
    const std::vector<double> candidates = candidateTimeSteps(travelTimes, plan.largestAllowedDt, network.timeStep.maxStepReduction);
    plan.candidatesEvaluated = static_cast<int>(candidates.size());
    plan.dt = candidates.front();
    double best = largestAdjustmentAt(travelTimes, plan.dt);
    for (double dt : candidates) {
      const double largest = largestAdjustmentAt(travelTimes, dt);
      if (largest < best - kAdjustmentTie || (largest <= best + kAdjustmentTie && dt > plan.dt)) {
        best = std::min(best, largest);
        plan.dt = dt;
      }
    }
  }
  for (const PipeDefinition& pipe : network.pipes) {
    PipeGrid grid;
    if (network.solverOf(pipe) == SolverKind::sph) {
      grid = trueWaveSpeedGrid(pipe, requestedReaches(network, pipe), plan.dt);
    } else if (network.isInterpolatedMoc(pipe)) {
      // Under `dt` without a grid of its own: the finest grid at Courant ≤ 1, the least damped.
      const bool ownGrid = !network.timeStep.dt || pipe.dx || pipe.reaches;
      const int reaches = ownGrid ? requestedReaches(network, pipe)
                                  : static_cast<int>(std::max(1.0, std::floor(pipe.length / (pipe.waveSpeed * plan.dt))));
      grid = trueWaveSpeedGrid(pipe, reaches, plan.dt);
      grid.interpolated = true;
    } else {
      grid = courantOneGrid(pipe, plan.dt);
      if (std::abs(grid.waveSpeedAdjustment) >= plan.largestAdjustment) {
        plan.largestAdjustment = std::abs(grid.waveSpeedAdjustment);
        plan.largestAdjustmentPipe = pipe.name;
      }
    }
    plan.pipes.push_back(grid);
  }
  // A tiny tolerance keeps duration = k·Δt from taking one extra step through round-off.
  plan.steps = static_cast<long>(std::ceil(network.duration / plan.dt * (1.0 - 1e-12)));
  return plan;
}

}  // namespace surge
