// Newton solve of the steady network: unknowns are every link flow (pipes, then inline valves) and
// every head not fixed by a reservoir. Heads live at "head points": one per node, plus one for the
// downstream side of each inline valve (its upstream side is the node's own head), so an inline
// valve is a zero-length link between two head points. The full (flow, head) system is used rather
// than the Schur-complement form of the global gradient algorithm because frictionless pipes have
// zero loss derivative, which the full system tolerates (a tiny regularisation only matters for
// loops made entirely of frictionless pipes).
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>

#include "friction/pipe_friction.hpp"
#include "surge/friction.hpp"
#include "surge/steady_state.hpp"

namespace surge {
namespace {

// A pipe's steady head loss h(Q) = L/(2 g d A²) λ Q|Q|, with λ as the transient evaluates it, so that
// the initial state is the discrete steady state of the scheme: Swamee's λ for `steady` (frozen at
// this Q), and for quasi-steady λ and every unsteady model on top of it the λ·Re table the segments
// look up at every step (FrictionFactorTable, within 2e-6 of Swamee; with Swamee here such a pipe
// drifted by 2.8e-7 m from its initial state on the seed's rig, tests/verification/
// shipped_networks_test.cpp): the segments' quasi-steady impedance over the whole pipe, times Q.
struct PipeLoss {
  bool hasFriction = false;
  double diameter = 0.0, roughness = 0.0, viscosity = 0.0, scale = 0.0;  // scale = L / (2 g d A²)
  std::optional<QuasiSteadyFriction> quasi{};                            // quasi-steady λ, else Swamee

  double headLoss(double flow) const {
    if (!hasFriction) return 0.0;
    if (quasi) return quasi->impedance(flow) * flow;
    return scale * frictionFactorTimesFlow(flow, diameter, roughness, viscosity) * flow;
  }
  double derivative(double flow, double flowScale) const {
    if (!hasFriction) return 0.0;
    const double delta = 1e-7 * std::max(std::abs(flow), flowScale);
    return (headLoss(flow + delta) - headLoss(flow - delta)) / (2.0 * delta);
  }
};

// A pipe or an inline valve between two head points. Valves: ΔH = R Q|Q| (fixedFlow false) or Q = Q0.
struct Link {
  long from = 0, to = 0;  // head points
  bool isPipe = true;
  PipeLoss pipe;
  bool fixedFlow = false;
  double resistance = 0.0, fixedValue = 0.0;  // s²/m⁵; m³/s
  std::size_t owner = 0;                      // pipe index, or the valve's node index
};

// What leaves the network at a head point: a fixed withdrawal plus an orifice k √(H − z) for H > z.
struct Outflow {
  double fixed = 0.0, orifice = 0.0, elevation = 0.0;
  double at(double head) const { return fixed + (head > elevation ? orifice * std::sqrt(head - elevation) : 0.0); }
  // dQ/dH; the pressure head is floored at 1 µm so Newton's slope stays finite at H = z.
  double derivative(double head) const {
    if (orifice == 0.0 || head <= elevation) return 0.0;
    return 0.5 * orifice / std::sqrt(std::max(head - elevation, 1e-6));
  }
};

struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t size) : parent(size) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) { return parent[i] == i ? i : parent[i] = find(parent[i]); }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

std::string formatValue(double value) {
  std::ostringstream text;
  text.precision(3);
  text << value;
  return text.str();
}

std::string listNames(const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 8;
  std::string text;
  for (std::size_t i = 0; i < std::min(names.size(), kShown); ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > kShown) text += " and " + std::to_string(names.size() - kShown) + " more";
  return text;
}

class SteadySystem {
 public:
  explicit SteadySystem(const NetworkDefinition& network) : network_(network) {
    const std::size_t nodeCount = network.nodes.size();
    std::map<std::string, std::size_t> nodeIndex;
    for (std::size_t i = 0; i < nodeCount; ++i) nodeIndex[network.nodes[i].name] = i;
    pointNode_.resize(nodeCount);
    std::iota(pointNode_.begin(), pointNode_.end(), 0);
    downstreamPoint_.resize(nodeCount);
    std::iota(downstreamPoint_.begin(), downstreamPoint_.end(), 0);
    for (std::size_t i = 0; i < nodeCount; ++i) {
      if (network.nodes[i].kind != NodeKind::inline_valve) continue;
      downstreamPoint_[i] = static_cast<long>(pointNode_.size());
      pointNode_.push_back(i);
    }
    const std::size_t pointCount = pointNode_.size();
    outflow_.resize(pointCount);

    std::vector<long> pipeStart(network.pipes.size()), pipeEnd(network.pipes.size());
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      pipeStart[p] = static_cast<long>(nodeIndex.at(network.pipes[p].startNode));
      pipeEnd[p] = static_cast<long>(nodeIndex.at(network.pipes[p].endNode));
    }
    for (std::size_t i = 0; i < nodeCount; ++i) {
      const NodeDefinition& node = network.nodes[i];
      if (node.kind != NodeKind::inline_valve) continue;
      const InlineValvePipes sides = network.inlineValvePipes(node);
      (sides.downstreamEndsAtValve ? pipeEnd : pipeStart)[sides.downstreamPipe] = downstreamPoint_[i];
    }
    FrictionTableCache tables;
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      const PipeDefinition& pipe = network.pipes[p];
      const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
      Link link;
      link.from = pipeStart[p];
      link.to = pipeEnd[p];
      const SteadyFrictionKind kind = steadyFrictionKindOf(network.frictionOf(pipe).model);
      link.pipe = {kind != SteadyFrictionKind::none, pipe.diameter, pipe.roughness, network.fluid.kinematicViscosity,
                   pipe.length / (2.0 * network.fluid.gravity * pipe.diameter * area * area)};
      if (kind == SteadyFrictionKind::quasi) link.pipe.quasi = quasiSteadyFriction(pipe, network.fluid, pipe.length, tables);
      link.owner = p;
      links_.push_back(link);
      flowScale_ = std::max(flowScale_, 1e-3 * area);  // 1 mm/s
    }
    for (std::size_t i = 0; i < nodeCount; ++i) {
      const NodeDefinition& node = network.nodes[i];
      Outflow& out = outflow_[i];
      out.elevation = node.elevation;
      if (node.kind == NodeKind::junction) {
        out.fixed = node.demand;
        out.orifice = node.emitterCoefficient;
      }
      if (node.kind == NodeKind::end_valve) {
        // An end valve with a loss coefficient is an orifice to atmosphere: Q = √(h / R), k = 1/√R.
        if (node.lossCoefficient) out.orifice = 1.0 / std::sqrt(network.valveResistance(node, network.pipes[onlyPipe(i)]));
        else out.fixed = node.initialFlow;
      }
      if (node.kind == NodeKind::inline_valve) {
        const InlineValvePipes sides = network.inlineValvePipes(node);
        Link link;
        link.isPipe = false;
        link.from = static_cast<long>(i);
        link.to = downstreamPoint_[i];
        link.fixedFlow = !node.lossCoefficient;
        link.fixedValue = node.initialFlow;
        if (node.lossCoefficient) link.resistance = network.valveResistance(node, network.pipes[sides.upstreamPipe]);
        link.owner = i;
        links_.push_back(link);
        flowScale_ = std::max(flowScale_, node.initialFlow);
      }
      flowScale_ = std::max(flowScale_, std::abs(out.fixed));
    }

    headUnknown_.assign(pointCount, -1);
    long unknowns = static_cast<long>(links_.size());
    for (std::size_t k = 0; k < pointCount; ++k) {
      if (isReservoir(k)) continue;
      headUnknown_[k] = unknowns++;
    }
    unknownCount_ = unknowns;
  }

  // Every set of head points tied by pipes and loss-coefficient valves needs a reservoir: otherwise
  // nothing fixes its heads (a fixed-flow valve ties flows, not heads) and the equations are singular.
  void checkEveryPartHasAReservoir() const {
    DisjointSets parts(pointNode_.size());
    for (const Link& link : links_) {
      if (!link.fixedFlow) parts.unite(static_cast<std::size_t>(link.from), static_cast<std::size_t>(link.to));
    }
    std::map<std::size_t, bool> fixed;
    for (std::size_t k = 0; k < pointNode_.size(); ++k) fixed[parts.find(k)] = fixed[parts.find(k)] || isReservoir(k);
    DiagnosticList diagnostics;
    for (const auto& [root, hasReservoir] : fixed) {
      if (hasReservoir) continue;
      std::vector<std::string> nodes, pipes;
      const NodeDefinition* first = nullptr;
      for (std::size_t k = 0; k < pointNode_.size(); ++k) {
        if (parts.find(k) != root) continue;
        const NodeDefinition& node = network_.nodes[pointNode_[k]];
        if (!first) first = &node;
        nodes.push_back(pointName(k));
      }
      for (const Link& link : links_) {
        if (link.isPipe && parts.find(static_cast<std::size_t>(link.from)) == root) pipes.push_back("'" + network_.pipes[link.owner].name + "'");
      }
      diagnostics.error(first->location,
                        "no reservoir fixes the heads of the part of the network made of node(s) " + listNames(nodes) +
                            (pipes.empty() ? std::string() : " and pipe(s) " + listNames(pipes)) +
                            ", so its steady state has no unique solution (expected a reservoir in every connected "
                            "part; an inline valve with 'initial_flow' fixes its flow, not its head loss, and so "
                            "separates the parts on its two sides: give it a 'loss_coefficient' instead)");
    }
    diagnostics.throwIfAny();
  }

  SteadyState solve() {
    const std::size_t pointCount = pointNode_.size();
    std::vector<double> head(pointCount, 0.0), flow(links_.size(), 0.0);
    double meanReservoirHead = 0.0;
    int reservoirs = 0;
    for (std::size_t k = 0; k < pointCount; ++k) {
      if (!isReservoir(k)) continue;
      head[k] = network_.nodes[pointNode_[k]].head;
      meanReservoirHead += head[k];
      ++reservoirs;
    }
    meanReservoirHead /= std::max(1, reservoirs);
    for (std::size_t k = 0; k < pointCount; ++k) {
      if (headUnknown_[k] >= 0) head[k] = meanReservoirHead;
    }
    // A valve's loss R Q|Q| has zero slope at Q = 0: start its flow away from zero.
    for (std::size_t l = 0; l < links_.size(); ++l) {
      if (!links_[l].isPipe) flow[l] = links_[l].fixedFlow ? links_[l].fixedValue : flowScale_;
    }

    // Regularisation of a zero loss derivative; far below any physical resistance (s/m²).
    const double minimumDerivative = 1e-9;
    const long linkCount = static_cast<long>(links_.size());
    Eigen::VectorXd residual(unknownCount_), step(unknownCount_);
    Eigen::SparseMatrix<double> jacobian(unknownCount_, unknownCount_);
    Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
    SteadyState state;
    constexpr int kMaxIterations = 100;
    for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
      std::vector<Eigen::Triplet<double>> entries;
      residual.setZero();
      for (long row = 0; row < linkCount; ++row) {
        const Link& link = links_[row];
        const double q = flow[row];
        const long from = headUnknown_[link.from], to = headUnknown_[link.to];
        if (link.fixedFlow) {
          residual[row] = q - link.fixedValue;  // Q − Q0 = 0
          entries.emplace_back(row, row, 1.0);
        } else {
          // Energy: H_from − H_to − h(Q) = 0.
          const double loss = link.isPipe ? link.pipe.headLoss(q) : link.resistance * q * std::abs(q);
          const double slope = link.isPipe ? link.pipe.derivative(q, flowScale_) : 2.0 * link.resistance * std::abs(q);
          residual[row] = head[link.from] - head[link.to] - loss;
          entries.emplace_back(row, row, -std::max(slope, minimumDerivative));
          if (from >= 0) entries.emplace_back(row, from, 1.0);
          if (to >= 0) entries.emplace_back(row, to, -1.0);
        }
        // Continuity rows of the free heads: inflow − outflow − withdrawal = 0.
        if (to >= 0) {
          residual[to] += q;
          entries.emplace_back(to, row, 1.0);
        }
        if (from >= 0) {
          residual[from] -= q;
          entries.emplace_back(from, row, -1.0);
        }
      }
      for (std::size_t k = 0; k < pointCount; ++k) {
        const long row = headUnknown_[k];
        if (row < 0) continue;
        residual[row] -= outflow_[k].at(head[k]);
        if (const double slope = outflow_[k].derivative(head[k]); slope > 0.0) entries.emplace_back(row, row, -slope);
      }
      state.headResidual = 0.0;
      state.flowResidual = 0.0;
      long worstRow = 0;
      double worstScaled = -1.0;
      for (long row = 0; row < unknownCount_; ++row) {
        const bool energyRow = row < linkCount && !links_[row].fixedFlow;
        double& worst = energyRow ? state.headResidual : state.flowResidual;
        worst = std::max(worst, std::abs(residual[row]));
        // Compare heads and flows on one scale: a flow error over the typical flow against 1 m.
        const double scaled = std::abs(residual[row]) / (energyRow ? 1.0 : flowScale_);
        if (scaled > worstScaled) worstScaled = scaled, worstRow = row;
      }
      state.iterations = iteration - 1;
      // Flow round-off scales with the largest flow, which orifices (emitters, valves with a loss
      // coefficient) only reveal during the solve.
      double largestFlow = flowScale_;
      for (double q : flow) largestFlow = std::max(largestFlow, std::abs(q));
      if (state.headResidual < 1e-12 * std::max(1.0, std::abs(meanReservoirHead)) &&
          state.flowResidual < 1e-14 * largestFlow && iteration > 1) {
        fillState(state, head, flow);
        return state;
      }
      jacobian.setFromTriplets(entries.begin(), entries.end());
      solver.compute(jacobian);
      if (solver.info() != Eigen::Success) {
        failAt(worstRow, "the steady-state equations are singular (" + solver.lastErrorMessage() + "); the largest residual, " +
                             describeResidual(worstRow, residual[worstRow]) +
                             " (expected a network whose heads reservoirs fix through pipes and valves of non-zero "
                             "resistance)");
      }
      step = solver.solve(-residual);
      for (long l = 0; l < linkCount; ++l) flow[l] += step[l];
      for (std::size_t k = 0; k < pointCount; ++k) {
        if (headUnknown_[k] >= 0) head[k] += step[headUnknown_[k]];
      }
      if (!step.allFinite()) {
        failAt(worstRow, "the steady-state Newton iteration produced non-finite values; the largest residual before, " +
                             describeResidual(worstRow, residual[worstRow]) + " (expected finite demands and coefficients)");
      }
      lastWorstRow_ = worstRow;
      lastWorstResidual_ = residual[worstRow];
    }
    failAt(lastWorstRow_, "the steady state did not converge in " + std::to_string(kMaxIterations) +
                              " Newton iterations; the largest residual, " +
                              describeResidual(lastWorstRow_, lastWorstResidual_) +
                              " (expected demands the reservoirs can supply; check demands, emitter and loss "
                              "coefficients there)");
  }

 private:
  bool isReservoir(std::size_t point) const {
    return point < network_.nodes.size() && network_.nodes[point].kind == NodeKind::reservoir;
  }
  std::size_t onlyPipe(std::size_t node) const {
    for (std::size_t p = 0; p < network_.pipes.size(); ++p) {
      if (network_.pipes[p].startNode == network_.nodes[node].name || network_.pipes[p].endNode == network_.nodes[node].name) return p;
    }
    return 0;
  }
  std::string pointName(std::size_t point) const {
    const std::string& name = network_.nodes[pointNode_[point]].name;
    return "'" + name + "'" + (point < network_.nodes.size() ? "" : " (downstream side)");
  }

  // "X m in the energy equation of pipe 'p'" / "X m³/s in the continuity of node 'n'".
  std::string describeResidual(long row, double value) const {
    const long linkCount = static_cast<long>(links_.size());
    if (row < linkCount) {
      const Link& link = links_[row];
      if (link.isPipe) return formatValue(value) + " m in the head loss of pipe '" + network_.pipes[link.owner].name + "'";
      return formatValue(value) + (link.fixedFlow ? " m³/s in the flow" : " m in the head loss") +
             " of inline valve '" + network_.nodes[link.owner].name + "'";
    }
    for (std::size_t k = 0; k < headUnknown_.size(); ++k) {
      if (headUnknown_[k] != row) continue;
      const std::string& name = network_.nodes[pointNode_[k]].name;
      return formatValue(value) + " m³/s in the continuity of node '" + name + "'" +
             (k < network_.nodes.size() ? "" : " (downstream side)");
    }
    return formatValue(value);
  }
  [[noreturn]] void failAt(long row, const std::string& message) const {
    SourceLocation where{network_.sourceFile, 1, 1};
    if (row < static_cast<long>(links_.size())) {
      const Link& link = links_[row];
      where = link.isPipe ? network_.pipes[link.owner].location : network_.nodes[link.owner].location;
    } else {
      for (std::size_t k = 0; k < headUnknown_.size(); ++k) {
        if (headUnknown_[k] == row) where = network_.nodes[pointNode_[k]].location;
      }
    }
    DiagnosticList diagnostics;
    diagnostics.error(where, message);
    diagnostics.throwIfAny();
    throw InputError(diagnostics.all());
  }

  void fillState(SteadyState& state, const std::vector<double>& head, const std::vector<double>& flow) const {
    const std::size_t nodeCount = network_.nodes.size(), pipeCount = network_.pipes.size();
    state.nodeHead.assign(head.begin(), head.begin() + static_cast<long>(nodeCount));
    state.downstreamHead.resize(nodeCount);
    state.valveFlow.assign(nodeCount, 0.0);
    for (std::size_t i = 0; i < nodeCount; ++i) {
      state.downstreamHead[i] = head[static_cast<std::size_t>(downstreamPoint_[i])];
      // End valves: their whole discharge; junctions: the emitter part of their outflow.
      const NodeKind kind = network_.nodes[i].kind;
      if (kind == NodeKind::end_valve) state.valveFlow[i] = outflow_[i].at(head[i]);
      if (kind == NodeKind::junction) state.valveFlow[i] = outflow_[i].at(head[i]) - outflow_[i].fixed;
    }
    state.pipeFlow.assign(flow.begin(), flow.begin() + static_cast<long>(pipeCount));
    for (std::size_t l = pipeCount; l < links_.size(); ++l) state.valveFlow[links_[l].owner] = flow[l];
    state.pipeStartHead.resize(pipeCount);
    state.pipeEndHead.resize(pipeCount);
    for (std::size_t p = 0; p < pipeCount; ++p) {
      state.pipeStartHead[p] = head[static_cast<std::size_t>(links_[p].from)];
      state.pipeEndHead[p] = head[static_cast<std::size_t>(links_[p].to)];
    }
  }

  const NetworkDefinition& network_;
  std::vector<std::size_t> pointNode_;  // [head point] → node
  std::vector<long> downstreamPoint_;   // [node] → head point of its downstream side (itself if not a valve)
  std::vector<Outflow> outflow_;        // [head point]
  std::vector<Link> links_;             // pipes [0, P), then inline valves
  std::vector<long> headUnknown_;       // [head point] → unknown, −1 for reservoirs
  long unknownCount_ = 0;
  double flowScale_ = 0.0;  // typical flow, for finite differences and convergence
  long lastWorstRow_ = 0;
  double lastWorstResidual_ = 0.0;
};

}  // namespace

namespace {

// A steady state whose pressure head H − z falls below the vapour pressure head somewhere is not a
// steady state the water can have: the column would part there (infeasible demands or elevations).
// Every such node is reported, at its own line.
void checkPressureAboveVapour(const NetworkDefinition& network, const SteadyState& state) {
  DiagnosticList diagnostics;
  const double vapour = network.fluid.vapourPressureHead();
  for (std::size_t i = 0; i < network.nodes.size(); ++i) {
    const NodeDefinition& node = network.nodes[i];
    if (node.kind == NodeKind::reservoir) continue;
    // An inline valve has a head on each side; every other node one.
    const double heads[2] = {state.nodeHead[i], state.downstreamHead[i]};
    const int sides = node.kind == NodeKind::inline_valve ? 2 : 1;
    for (int side = 0; side < sides; ++side) {
      const double head = heads[side];
      const double pressureHead = head - node.elevation;
      if (pressureHead >= vapour) continue;
      diagnostics.error(node.location,
                        "node '" + node.name + "' would have a steady-state pressure head H − z of " +
                            formatValue(pressureHead) + " m (H = " + formatValue(head) + " m, z = " +
                            formatValue(node.elevation) + " m), below the vapour pressure head of " +
                            formatValue(vapour) + " m: the network cannot deliver its demands there (expected "
                            "smaller demands or emitter coefficients, lower elevations or higher reservoir heads)");
      break;
    }
  }
  diagnostics.throwIfAny();
}

}  // namespace

SteadyState solveSteadyState(const NetworkDefinition& network) {
  SteadySystem system(network);
  system.checkEveryPartHasAReservoir();
  SteadyState state = system.solve();
  checkPressureAboveVapour(network, state);
  return state;
}

}  // namespace surge
