// Newton solve of the steady network: unknowns are every pipe flow and every head not fixed by a
// reservoir. The full (flow, head) system is used rather than the Schur-complement form of the global
// gradient algorithm because frictionless pipes have zero loss derivative, which the full system
// tolerates (a tiny regularisation only matters for loops made entirely of frictionless pipes).
#include <Eigen/SparseLU>
#include <cmath>
#include <map>
#include <numbers>

#include "surge/friction.hpp"
#include "surge/steady_state.hpp"

namespace surge {
namespace {

struct PipeLoss {
  bool hasFriction = false;
  double diameter = 0.0, roughness = 0.0, viscosity = 0.0, scale = 0.0;  // scale = L / (2 g d A²)

  double headLoss(double flow) const {
    if (!hasFriction) return 0.0;
    return scale * frictionFactorTimesFlow(flow, diameter, roughness, viscosity) * flow;
  }
  double derivative(double flow, double flowScale) const {
    if (!hasFriction) return 0.0;
    const double delta = 1e-7 * std::max(std::abs(flow), flowScale);
    return (headLoss(flow + delta) - headLoss(flow - delta)) / (2.0 * delta);
  }
};

}  // namespace

SteadyState solveSteadyState(const NetworkDefinition& network) {
  const std::size_t pipeCount = network.pipes.size();
  const std::size_t nodeCount = network.nodes.size();
  std::map<std::string, std::size_t> nodeIndex;
  for (std::size_t i = 0; i < nodeCount; ++i) nodeIndex[network.nodes[i].name] = i;

  // Unknown numbering: flows 0..P-1, then the free heads.
  std::vector<long> headUnknown(nodeCount, -1);
  long unknownCount = static_cast<long>(pipeCount);
  for (std::size_t i = 0; i < nodeCount; ++i) {
    if (network.nodes[i].kind != NodeKind::reservoir) headUnknown[i] = unknownCount++;
  }

  std::vector<PipeLoss> losses(pipeCount);
  std::vector<std::size_t> startOf(pipeCount), endOf(pipeCount);
  double flowScale = 0.0;  // typical flow, for finite differences and convergence
  for (std::size_t p = 0; p < pipeCount; ++p) {
    const PipeDefinition& pipe = network.pipes[p];
    const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
    losses[p] = {hasSteadyPart(network.frictionOf(pipe).model), pipe.diameter, pipe.roughness,
                 network.fluid.kinematicViscosity, pipe.length / (2.0 * network.fluid.gravity * pipe.diameter * area * area)};
    startOf[p] = nodeIndex.at(pipe.startNode);
    endOf[p] = nodeIndex.at(pipe.endNode);
    flowScale = std::max(flowScale, 1e-3 * area);  // 1 mm/s
  }
  std::vector<double> withdrawal(nodeCount, 0.0);  // flow leaving the network at each node
  for (std::size_t i = 0; i < nodeCount; ++i) {
    const NodeDefinition& node = network.nodes[i];
    if (node.kind == NodeKind::junction) withdrawal[i] = node.demand;
    if (node.kind == NodeKind::end_valve) withdrawal[i] = node.initialFlow;
    flowScale = std::max(flowScale, std::abs(withdrawal[i]));
  }

  SteadyState state;
  state.pipeFlow.assign(pipeCount, 0.0);
  state.nodeHead.assign(nodeCount, 0.0);
  double meanReservoirHead = 0.0;
  int reservoirs = 0;
  for (std::size_t i = 0; i < nodeCount; ++i) {
    if (network.nodes[i].kind == NodeKind::reservoir) {
      state.nodeHead[i] = network.nodes[i].head;
      meanReservoirHead += network.nodes[i].head;
      ++reservoirs;
    }
  }
  meanReservoirHead /= std::max(1, reservoirs);
  for (std::size_t i = 0; i < nodeCount; ++i) {
    if (headUnknown[i] >= 0) state.nodeHead[i] = meanReservoirHead;
  }

  // Regularisation of a zero loss derivative; far below any physical resistance (s/m²).
  const double minimumDerivative = 1e-9;
  Eigen::VectorXd residual(unknownCount), step(unknownCount);
  Eigen::SparseMatrix<double> jacobian(unknownCount, unknownCount);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  constexpr int kMaxIterations = 100;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    std::vector<Eigen::Triplet<double>> entries;
    residual.setZero();
    for (std::size_t p = 0; p < pipeCount; ++p) {
      const long row = static_cast<long>(p);
      const double flow = state.pipeFlow[p];
      // Energy: H_start − H_end − h(Q) = 0.
      residual[row] = state.nodeHead[startOf[p]] - state.nodeHead[endOf[p]] - losses[p].headLoss(flow);
      entries.emplace_back(row, row, -std::max(losses[p].derivative(flow, flowScale), minimumDerivative));
      if (headUnknown[startOf[p]] >= 0) entries.emplace_back(row, headUnknown[startOf[p]], 1.0);
      if (headUnknown[endOf[p]] >= 0) entries.emplace_back(row, headUnknown[endOf[p]], -1.0);
      // Continuity rows of the free nodes: inflow − outflow − withdrawal = 0.
      if (headUnknown[endOf[p]] >= 0) {
        residual[headUnknown[endOf[p]]] += flow;
        entries.emplace_back(headUnknown[endOf[p]], row, 1.0);
      }
      if (headUnknown[startOf[p]] >= 0) {
        residual[headUnknown[startOf[p]]] -= flow;
        entries.emplace_back(headUnknown[startOf[p]], row, -1.0);
      }
    }
    for (std::size_t i = 0; i < nodeCount; ++i) {
      if (headUnknown[i] >= 0) residual[headUnknown[i]] -= withdrawal[i];
    }
    state.headResidual = 0.0;
    state.flowResidual = 0.0;
    for (long row = 0; row < unknownCount; ++row) {
      double& worst = row < static_cast<long>(pipeCount) ? state.headResidual : state.flowResidual;
      worst = std::max(worst, std::abs(residual[row]));
    }
    state.iterations = iteration - 1;
    // A continuity residual cannot fall below the rounding of the flows it sums (a few ulps of the
    // largest one), so the flow tolerance grows with the largest flow: a fixed 1e-14 · flowScale is
    // unreachable in a large network whose supply main carries thousands of demands.
    double largestFlow = flowScale;
    for (double flow : state.pipeFlow) largestFlow = std::max(largestFlow, std::abs(flow));
    if (state.headResidual < 1e-12 * std::max(1.0, std::abs(meanReservoirHead)) &&
        state.flowResidual < 1e-14 * largestFlow && iteration > 1) {
      return state;
    }
    jacobian.setFromTriplets(entries.begin(), entries.end());
    solver.compute(jacobian);
    if (solver.info() != Eigen::Success) {
      DiagnosticList diagnostics;
      diagnostics.error({network.sourceFile, 1, 1},
                        "the steady state cannot be solved: the network equations are singular (" +
                            solver.lastErrorMessage() + "); check for parts whose heads nothing fixes");
      diagnostics.throwIfAny();
    }
    step = solver.solve(-residual);
    for (std::size_t p = 0; p < pipeCount; ++p) state.pipeFlow[p] += step[static_cast<long>(p)];
    for (std::size_t i = 0; i < nodeCount; ++i) {
      if (headUnknown[i] >= 0) state.nodeHead[i] += step[headUnknown[i]];
    }
  }
  DiagnosticList diagnostics;
  diagnostics.error({network.sourceFile, 1, 1},
                    "the steady state did not converge in " + std::to_string(kMaxIterations) +
                        " Newton iterations (head residual " + std::to_string(state.headResidual) + " m)");
  diagnostics.throwIfAny();
  return state;
}

}  // namespace surge
