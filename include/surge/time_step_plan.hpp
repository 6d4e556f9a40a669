// One Δt for the whole network and the grid of every pipe (docs/theory.md §Time step).
#pragma once

#include <string>
#include <vector>

#include "surge/network_definition.hpp"

namespace surge {

struct PipeGrid {
  int reaches = 1;                    // reaches (grid points or particles = reaches + 1)
  double dx = 0.0;                    // m, length / reaches
  double waveSpeed = 0.0;             // m/s; Courant-1 MOC: adjusted so that dx = waveSpeed · Δt
  double waveSpeedAdjustment = 0.0;   // -, waveSpeed / input wave speed − 1 (0 for SPH and interpolated MOC)
  double courant = 1.0;               // -, waveSpeed · Δt / dx (1 for Courant-1 MOC)
  bool interpolated = false;          // MOC with space-line interpolation: true wave speed, Courant ≤ 1
};

struct TimeStepPlan {
  double dt = 0.0;   // s
  long steps = 0;    // number of steps to cover the duration
  std::vector<PipeGrid> pipes;  // same order as NetworkDefinition::pipes
  std::string limitingPipe;     // the pipe whose grid set the largest allowed Δt (empty when Δt was given)
  double largestAllowedDt = 0.0;      // s, Cr · min dx_i / c_i: the old rule's Δt (= dt when Δt was given)
  double largestAdjustment = 0.0;     // -, max |wave-speed adjustment| over Courant-1 MOC pipes
  std::string largestAdjustmentPipe;  // the pipe that has it (empty without Courant-1 MOC pipes)
  double adjustmentBound = 0.05;      // -, simulation.time_step.max_wave_speed_adjustment
  int candidatesEvaluated = 1;        // Δt values the minimiser compared (1 when Δt was given)
};

// Δt from the rule in simulation.time_step.
// * `dt`: Δt = dt.
// * Courant rule: Δt_max = Cr · min over pipes of dx_i / c_i with dx_i = L_i / round(L_i / requested dx_i);
//   then Δt ∈ [(1 − r) Δt_max, Δt_max] (r = max_step_reduction, 0.1 by default) is chosen among a bounded set of candidates (Δt_max and the Δt that
//   make one of the shortest Courant-1 MOC pipes exact) to minimise the largest |wave-speed
//   adjustment|, preferring the largest Δt among equals (docs/theory.md §4). Cost O(pipes × 257).
// Each Courant-1 MOC pipe then gets the whole number of reaches N_i ≥ 1 closest to L_i/(c_i Δt) in
// adjustment (floor or ceiling) and the wave speed L_i/(N_i Δt); an interpolated MOC pipe keeps its
// requested grid (under `dt` without one: floor(L_i/(c_i Δt)) reaches) and wave speed; each SPH pipe
// keeps its requested grid and wave speed. Both run at Courant number c_i Δt / dx_i ≤ Cr.
TimeStepPlan planTimeSteps(const NetworkDefinition& network);

// Reaches of a Courant-1 MOC pipe of travel time L/c = `travelTime` at `dt`: the N ≥ 1 that makes
// |L/(N c Δt) − 1| smallest.
int courantOneReaches(double travelTime, double dt);

// The largest Δt' ≤ dt at which a pipe of travel time L/c has a whole number N of reaches with
// |L/(N c Δt') − 1| ≤ bound: dt itself when it already has one, else L/(N* c (1 − bound)) with
// N* = ⌈L/(c Δt (1 − bound))⌉; a pipe too short for one reach (L < c Δt (1 − bound)) gets
// N* = 1: Δt' = L/(c (1 − bound)). Any Δt works when bound ≥ 1.
struct WorkingTimeStep {
  double dt = 0.0;  // s
  int reaches = 1;
};
WorkingTimeStep largestWorkingTimeStep(double travelTime, double dt, double bound);

}  // namespace surge
