// Builds the friction of one pipe from its definition: the steady policy its kernel is compiled for
// and, only for the unsteady models, the history term with its state (docs/friction.md).
#pragma once

#include <map>
#include <memory>

#include "friction/steady_friction.hpp"
#include "friction/unsteady_friction.hpp"
#include "surge/network_definition.hpp"
#include "surge/simulation.hpp"

namespace surge {

struct PipeFrictionGrid {
  double dx = 0.0;         // m, reach length
  double dt = 0.0;         // s
  double waveSpeed = 0.0;  // m/s, as used by the solver
  double duration = 0.0;   // s, simulated time (the longest memory a weighting must cover)
  int points = 0;          // grid points (reaches + 1)
};

struct PipeFriction {
  SteadyFriction steady;
  std::unique_ptr<UnsteadyFriction> unsteady;  // null: no unsteady effect and no state
  PipeFrictionInfo info;
};

// Quasi-steady tables shared by the pipes of one simulation with the same relative roughness.
using FrictionTableCache = std::map<double, std::shared_ptr<const FrictionFactorTable>>;

// How a model's steady part is evaluated: none (frictionless), frozen at the initial flow (`steady`),
// or quasi-steady λ for `quasi_steady` and under every unsteady model.
SteadyFrictionKind steadyFrictionKindOf(FrictionModel model);

// The quasi-steady λ of `pipe` as a loss over `length` (a reach for the segments, the whole pipe for
// the steady state), its λ·Re table taken from or added to `tables`.
QuasiSteadyFriction quasiSteadyFriction(const PipeDefinition& pipe, const FluidDefinition& fluid, double length,
                                        FrictionTableCache& tables);

PipeFriction buildPipeFriction(const PipeDefinition& pipe, const FrictionDefinition& friction,
                               const FluidDefinition& fluid, const PipeFrictionGrid& grid, double initialFlow,
                               FrictionTableCache& tables);

}  // namespace surge
