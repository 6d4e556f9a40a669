// Names of the enumerations in NetworkDefinition, as they appear in YAML and on the command line.
#include "surge/network_definition.hpp"

#include <numbers>

namespace surge {

const char* solverName(SolverKind solver) {
  switch (solver) {
    case SolverKind::moc: return "moc";
    case SolverKind::sph: return "sph";
  }
  return "?";
}

const char* frictionName(FrictionModel friction) {
  switch (friction) {
    case FrictionModel::none: return "none";
    case FrictionModel::steady: return "steady";
    case FrictionModel::quasi_steady: return "quasi_steady";
    case FrictionModel::zielke: return "zielke";
    case FrictionModel::vardy_brown: return "vardy_brown";
    case FrictionModel::vardy_seed: return "vardy_seed";
    case FrictionModel::iab: return "iab";
  }
  return "?";
}

const char* nodeKindName(NodeKind kind) {
  switch (kind) {
    case NodeKind::reservoir: return "reservoir";
    case NodeKind::junction: return "junction";
    case NodeKind::dead_end: return "dead_end";
    case NodeKind::end_valve: return "end_valve";
    case NodeKind::inline_valve: return "inline_valve";
  }
  return "?";
}

std::optional<SolverKind> solverFromName(const std::string& name) {
  if (name == "moc") return SolverKind::moc;
  if (name == "sph") return SolverKind::sph;
  return std::nullopt;
}

std::optional<FrictionModel> frictionFromName(const std::string& name) {
  for (FrictionModel model : {FrictionModel::none, FrictionModel::steady, FrictionModel::quasi_steady,
                              FrictionModel::zielke, FrictionModel::vardy_brown, FrictionModel::vardy_seed,
                              FrictionModel::iab}) {
    if (name == frictionName(model)) return model;
  }
  return std::nullopt;
}

const char* convolutionUpdateName(ConvolutionUpdate form) {
  switch (form) {
    case ConvolutionUpdate::trikha: return "trikha";
    case ConvolutionUpdate::vitkovsky: return "vitkovsky";
    case ConvolutionUpdate::exact_linear: return "exact_linear";
  }
  return "?";
}

std::optional<ConvolutionUpdate> convolutionUpdateFromName(const std::string& name) {
  for (ConvolutionUpdate form : {ConvolutionUpdate::trikha, ConvolutionUpdate::vitkovsky, ConvolutionUpdate::exact_linear}) {
    if (name == convolutionUpdateName(form)) return form;
  }
  return std::nullopt;
}

std::vector<std::string> knownConvolutionUpdateNames() { return {"trikha", "vitkovsky", "exact_linear"}; }

const char* pipeWallName(PipeWall wall) { return wall == PipeWall::smooth ? "smooth" : "rough"; }

std::optional<PipeWall> pipeWallFromName(const std::string& name) {
  if (name == "smooth") return PipeWall::smooth;
  if (name == "rough") return PipeWall::rough;
  return std::nullopt;
}

std::vector<std::string> knownPipeWallNames() { return {"smooth", "rough"}; }

const char* mocInterpolationName(MocInterpolation interpolation) {
  return interpolation == MocInterpolation::space_line ? "space_line" : "none";
}

std::optional<MocInterpolation> mocInterpolationFromName(const std::string& name) {
  if (name == "none") return MocInterpolation::none;
  if (name == "space_line") return MocInterpolation::space_line;
  return std::nullopt;
}

std::vector<std::string> knownMocInterpolationNames() { return {"none", "space_line"}; }

bool hasSteadyPart(FrictionModel model) { return model != FrictionModel::none; }
bool hasUnsteadyPart(FrictionModel model) { return isConvolution(model) || model == FrictionModel::iab; }
ConvolutionUpdate updateOf(const FrictionDefinition& friction) {
  if (friction.update) return *friction.update;
  return friction.model == FrictionModel::vardy_seed ? ConvolutionUpdate::trikha : ConvolutionUpdate::exact_linear;
}

bool isConvolution(FrictionModel model) {
  return model == FrictionModel::zielke || model == FrictionModel::vardy_brown || model == FrictionModel::vardy_seed;
}

std::vector<std::string> knownSolverNames() { return {"moc", "sph"}; }
std::vector<std::string> knownFrictionNames() {
  return {"none", "steady", "quasi_steady", "zielke", "vardy_brown", "vardy_seed", "iab"};
}

const NodeDefinition* NetworkDefinition::findNode(const std::string& nodeName) const {
  for (const NodeDefinition& node : nodes) {
    if (node.name == nodeName) return &node;
  }
  return nullptr;
}

const PipeDefinition* NetworkDefinition::findPipe(const std::string& pipeName) const {
  for (const PipeDefinition& pipe : pipes) {
    if (pipe.name == pipeName) return &pipe;
  }
  return nullptr;
}

InlineValvePipes NetworkDefinition::inlineValvePipes(const NodeDefinition& node) const {
  std::vector<int> touching;
  for (std::size_t p = 0; p < pipes.size(); ++p) {
    if (pipes[p].startNode == node.name || pipes[p].endNode == node.name) touching.push_back(static_cast<int>(p));
  }
  InlineValvePipes sides;
  if (touching.size() != 2) return sides;
  const bool firstEnds = pipes[touching[0]].endNode == node.name;
  const bool secondEnds = pipes[touching[1]].endNode == node.name;
  // Prefer a pipe that flows into the valve as the upstream one; otherwise file order decides.
  const bool swap = !firstEnds && secondEnds;
  sides.upstreamPipe = touching[swap ? 1 : 0];
  sides.downstreamPipe = touching[swap ? 0 : 1];
  sides.upstreamEndsAtValve = swap ? secondEnds : firstEnds;
  sides.downstreamEndsAtValve = swap ? firstEnds : secondEnds;
  return sides;
}

double NetworkDefinition::valveResistance(const NodeDefinition& node, const PipeDefinition& pipe) const {
  const double diameter = node.valveDiameter.value_or(pipe.diameter);
  const double area = std::numbers::pi * diameter * diameter / 4.0;
  return node.lossCoefficient.value_or(0.0) / (2.0 * fluid.gravity * area * area);
}

}  // namespace surge
