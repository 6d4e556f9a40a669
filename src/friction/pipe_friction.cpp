// Per-pipe friction set-up: which steady policy, which history term, with which coefficients.
#include "friction/pipe_friction.hpp"

#include <cmath>
#include <numbers>

#include "surge/friction.hpp"
#include "surge/weighting.hpp"

namespace surge {
namespace {

const char* steadyKindName(SteadyFrictionKind kind) {
  switch (kind) {
    case SteadyFrictionKind::none: return "none";
    case SteadyFrictionKind::frozen: return "frozen";
    case SteadyFrictionKind::quasi: return "quasi_steady";
  }
  return "?";
}

}  // namespace

SteadyFrictionKind steadyFrictionKindOf(FrictionModel model) {
  if (model == FrictionModel::steady) return SteadyFrictionKind::frozen;
  return hasSteadyPart(model) ? SteadyFrictionKind::quasi : SteadyFrictionKind::none;
}

QuasiSteadyFriction quasiSteadyFriction(const PipeDefinition& pipe, const FluidDefinition& fluid, double length,
                                        FrictionTableCache& tables) {
  const double d = pipe.diameter, nu = fluid.kinematicViscosity, g = fluid.gravity;
  const double area = std::numbers::pi * d * d / 4.0;
  const double relativeRoughness = pipe.roughness / d;
  std::shared_ptr<const FrictionFactorTable>& table = tables[relativeRoughness];
  if (!table) table = std::make_shared<const FrictionFactorTable>(relativeRoughness);
  return {length * nu / (2.0 * g * d * d * area), d / (area * nu), table};
}

PipeFriction buildPipeFriction(const PipeDefinition& pipe, const FrictionDefinition& friction,
                               const FluidDefinition& fluid, const PipeFrictionGrid& grid, double initialFlow,
                               FrictionTableCache& tables) {
  const double d = pipe.diameter, nu = fluid.kinematicViscosity, g = fluid.gravity;
  const double area = std::numbers::pi * d * d / 4.0;
  const double reynolds = std::abs(initialFlow) / area * d / nu;
  const double relativeRoughness = pipe.roughness / d;
  const bool laminar = reynolds < kLaminarReynoldsLimit;
  PipeFriction result;
  PipeFrictionInfo& info = result.info;
  info.model = frictionName(friction.model);

  // Steady part: frozen λ for `steady`; the local λ for `quasi_steady` and under every unsteady term,
  // whose weighting describes the departure from the quasi-steady shear.
  result.steady.kind = steadyFrictionKindOf(friction.model);
  if (result.steady.kind == SteadyFrictionKind::frozen) {
    const SteadyLossCoefficients loss = steadyLossCoefficients(initialFlow, grid.dx, d, pipe.roughness, nu, g);
    result.steady.frozen = {loss.quadratic, loss.linear};
  } else if (result.steady.kind == SteadyFrictionKind::quasi) {
    result.steady.quasi = quasiSteadyFriction(pipe, fluid, grid.dx, tables);
  }
  info.steadyPart = steadyKindName(result.steady.kind);
  if (!hasUnsteadyPart(friction.model)) return result;

  if (friction.model == FrictionModel::iab) {
    const double k = friction.coefficient.value_or(brunoneCoefficient(reynolds));
    auto term = std::make_unique<InstantaneousAccelerationFriction>(k, grid.waveSpeed, grid.dx, grid.dt, area, g, grid.points);
    info.coefficient = k;
    info.unsteadyPart = term->describe();
    result.unsteady = std::move(term);
    return result;
  }

  // Convolution: J_u = 16ν/(g d²) Σ y_k with y_k in velocity; the segment works in flows, so the head
  // loss per reach per unit Σ y (m³/s) is Δx · 16 ν / (g d² A).
  const double stepTau = 4.0 * nu * grid.dt / (d * d);
  const double durationTau = 4.0 * nu * grid.duration / (d * d);
  ExponentialSum weighting;
  if (friction.model == FrictionModel::zielke || laminar) {
    // Vardy–Brown and the seed's table are turbulent fits; a pipe starting laminar uses Zielke's W.
    info.laminarFallback = friction.model != FrictionModel::zielke;
    weighting = *zielkeWeightingSet(friction.weights.empty() ? kDefaultZielkeSet : friction.weights);
  } else if (friction.model == FrictionModel::vardy_brown) {
    const VardyBrownCoefficients coefficients = friction.wall == PipeWall::smooth
                                                    ? vardyBrownSmooth(reynolds)
                                                    : vardyBrownRough(reynolds, relativeRoughness);
    // The fit spans one step (the shortest memory the scheme resolves) to the run, or to where
    // e^(−B* τ) < e^(−30) has removed the rest of the weight.
    const double tauTo = std::max(stepTau, std::min(durationTau, 30.0 / coefficients.bStar));
    weighting = vardyBrownSum(coefficients, inverseSquareRootQuadrature(stepTau, tauTo));
    weighting.name = std::string("vardy_brown_") + pipeWallName(friction.wall);
    info.aStar = coefficients.aStar;
    info.bStar = coefficients.bStar;
  } else {
    weighting = seedTwoTermSum(reynolds, swameeFrictionFactor(reynolds, relativeRoughness));
  }
  auto term = std::make_unique<ConvolutionFriction>(weighting, updateOf(friction), stepTau, grid.points,
                                                    grid.dx * 16.0 * nu / (g * d * d * area));
  info.weighting = weighting.name;
  info.weightingTerms = term->terms();
  info.stateDoubles = term->stateSize();
  info.unsteadyPart = term->describe();
  result.unsteady = std::move(term);
  return result;
}

}  // namespace surge
