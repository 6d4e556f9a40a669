// Graph and physics checks on a NetworkDefinition, all errors at once, each at the offending line.
#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "surge/loader.hpp"
#include "util/format_number.hpp"

namespace surge {
namespace {

std::vector<std::string> nodeNames(const NetworkDefinition& network) {
  std::vector<std::string> names;
  for (const NodeDefinition& node : network.nodes) names.push_back(node.name);
  return names;
}

std::vector<std::string> pipeNames(const NetworkDefinition& network) {
  std::vector<std::string> names;
  for (const PipeDefinition& pipe : network.pipes) names.push_back(pipe.name);
  return names;
}

std::string unknownName(const std::string& kind, const std::string& name, const std::vector<std::string>& known) {
  std::string message = "undefined " + kind + " '" + name + "'";
  const std::string suggestion = closestName(name, known);
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  return message + " (expected the name of a " + kind + " defined in the file)";
}

// Checks run one after another over the whole network; the user reads the result in file order.
[[noreturn]] void throwInInputOrder(const DiagnosticList& diagnostics) {
  std::vector<Diagnostic> sorted = diagnostics.all();
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.location.line, a.location.column) < std::tie(b.location.line, b.location.column);
  });
  throw InputError(std::move(sorted));
}

// Disjoint sets over node indices, for connectivity.
struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t size) : parent(size) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) { return parent[i] == i ? i : parent[i] = find(parent[i]); }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

}  // namespace

void validateNetwork(const NetworkDefinition& network) {
  DiagnosticList diagnostics;
  const std::string& file = network.sourceFile;

  std::map<std::string, std::size_t> nodeIndex;
  for (std::size_t i = 0; i < network.nodes.size(); ++i) {
    const NodeDefinition& node = network.nodes[i];
    if (node.name.empty()) continue;  // already reported by the loader
    auto [it, inserted] = nodeIndex.emplace(node.name, i);
    if (!inserted) {
      diagnostics.error(node.location, "duplicate node name '" + node.name + "', first defined at " +
                                           formatLocation(network.nodes[it->second].location) + " (expected unique names)");
    }
  }
  std::map<std::string, SourceLocation> seenPipes;
  for (const PipeDefinition& pipe : network.pipes) {
    if (pipe.name.empty()) continue;  // already reported by the loader
    auto [it, inserted] = seenPipes.emplace(pipe.name, pipe.location);
    if (!inserted) {
      diagnostics.error(pipe.location, "duplicate pipe name '" + pipe.name + "', first defined at " +
                                           formatLocation(it->second) + " (expected unique names)");
    }
  }
  if (network.nodes.empty()) diagnostics.error({file, 1, 1}, "the network has no nodes (expected at least two)");
  if (network.pipes.empty()) diagnostics.error({file, 1, 1}, "the network has no pipes (expected at least one)");

  const std::vector<std::string> knownNodes = nodeNames(network);
  // Nodes offered as "did you mean" for a misspelt pipe end: they look unconnected only because
  // of that typo, which is already reported.
  std::set<std::string> suggestedNodes;
  for (const PipeDefinition& pipe : network.pipes) {
    for (const std::string* end : {&pipe.startNode, &pipe.endNode}) {
      if (!end->empty() && !nodeIndex.count(*end)) suggestedNodes.insert(closestName(*end, knownNodes));
    }
  }
  std::vector<int> degree(network.nodes.size(), 0);
  DisjointSets components(network.nodes.size());
  const bool gridFromCourant = !network.timeStep.dt.has_value();
  for (const PipeDefinition& pipe : network.pipes) {
    const auto start = nodeIndex.find(pipe.startNode);
    const auto end = nodeIndex.find(pipe.endNode);
    if (!pipe.startNode.empty() && start == nodeIndex.end()) {
      diagnostics.error(pipe.startNodeLocation, "pipe '" + pipe.name + "' starts at an " + unknownName("node", pipe.startNode, knownNodes));
    }
    if (!pipe.endNode.empty() && end == nodeIndex.end()) {
      diagnostics.error(pipe.endNodeLocation, "pipe '" + pipe.name + "' ends at an " + unknownName("node", pipe.endNode, knownNodes));
    }
    if (!pipe.startNode.empty() && pipe.startNode == pipe.endNode) {
      diagnostics.error(pipe.endNodeLocation, "pipe '" + pipe.name + "' runs from node '" + pipe.startNode +
                                                  "' to itself (expected two different nodes)");
      continue;
    }
    if (start != nodeIndex.end()) ++degree[start->second];
    if (end != nodeIndex.end()) ++degree[end->second];
    if (start != nodeIndex.end() && end != nodeIndex.end()) components.unite(start->second, end->second);
    if (!gridFromCourant && network.solverOf(pipe) == SolverKind::sph && !pipe.dx && !pipe.reaches && !network.defaultDx) {
      diagnostics.error(pipe.location, "SPH pipe '" + pipe.name +
                                           "' has no particle spacing (expected 'dx' in m or 'reaches' on the pipe, "
                                           "or 'dx' under defaults; with simulation.time_step.dt only MOC pipes "
                                           "take their grid from Δt)");
    }
    // An interpolated MOC pipe keeps its own grid under `dt` too (without one it takes floor(L/(cΔt))).
    if (!gridFromCourant && network.isCourantOneMoc(pipe) && (pipe.dx || pipe.reaches)) {
      diagnostics.error(pipe.location, "MOC pipe '" + pipe.name + "' gives '" + (pipe.dx ? "dx" : "reaches") +
                                           "', but simulation.time_step.dt sets its grid (N = round(L/(cΔt)) at "
                                           "Courant 1) (expected either time_step.courant with a grid size, or dt "
                                           "without one)");
    }
    if (gridFromCourant && !pipe.dx && !pipe.reaches && !network.defaultDx) {
      diagnostics.error(pipe.location, "pipe '" + pipe.name +
                                           "' has no grid size (expected 'dx' in m or 'reaches' on the pipe, "
                                           "'dx' under defaults, or simulation.time_step.dt)");
    }
  }

  for (std::size_t i = 0; i < network.nodes.size(); ++i) {
    const NodeDefinition& node = network.nodes[i];
    if (node.name.empty() || nodeIndex[node.name] != i) continue;
    if (degree[i] == 0) {
      if (suggestedNodes.count(node.name)) continue;
      diagnostics.error(node.location, "node '" + node.name + "' is not connected to any pipe (expected at least one pipe)");
    } else if ((node.kind == NodeKind::dead_end || node.kind == NodeKind::end_valve) && degree[i] != 1) {
      diagnostics.error(node.location, std::string(nodeKindName(node.kind)) + " '" + node.name + "' has " +
                                           std::to_string(degree[i]) + " pipes (expected exactly one; use a junction)");
    } else if (node.kind == NodeKind::inline_valve && degree[i] != 2) {
      diagnostics.error(node.location, "inline_valve '" + node.name + "' has " + std::to_string(degree[i]) +
                                           " pipe(s) (expected exactly two, one on each side of the valve; use an "
                                           "end_valve at the end of a single pipe)");
    }
  }

  // Every connected part must be reachable from one piece, and some node must fix the head.
  std::map<std::size_t, std::vector<std::size_t>> parts;
  for (std::size_t i = 0; i < network.nodes.size(); ++i) {
    if (degree[i] > 0) parts[components.find(i)].push_back(i);
  }
  if (parts.size() > 1) {
    std::size_t largest = parts.begin()->first;
    for (const auto& [root, members] : parts) {
      if (members.size() > parts[largest].size()) largest = root;
    }
    for (const auto& [root, members] : parts) {
      if (root == largest) continue;
      const NodeDefinition& first = network.nodes[members.front()];
      diagnostics.error(first.location, "node '" + first.name + "' and " + std::to_string(members.size() - 1) +
                                            " other node(s) are not connected to the rest of the network "
                                            "(expected one connected network)");
    }
  }
  bool anyReservoir = false;
  for (const NodeDefinition& node : network.nodes) anyReservoir |= node.kind == NodeKind::reservoir;
  if (!anyReservoir && !network.nodes.empty()) {
    diagnostics.error({file, 1, 1}, "no node fixes the head (expected at least one reservoir)");
  }

  for (const NodeDefinition& node : network.nodes) {
    const ManeuverDefinition& maneuver = node.maneuver;
    if (maneuver.kind == ManeuverDefinition::Kind::table && !maneuver.points.empty() &&
        maneuver.points.front().second != 1.0) {
      // The valve law is written relative to the steady-state opening, so the table starts at ξ = 1.
      diagnostics.error(maneuver.location, "the maneuver table of node '" + node.name + "' starts at opening " +
                                               formatNumber(maneuver.points.front().second) +
                                               " (expected its first point at opening 1, the steady-state opening)");
    }
  }

  const std::vector<std::string> knownPipes = pipeNames(network);
  // Each probe, and each pipe of a profile or envelope list, becomes one HDF5 group in results.h5;
  // a repeated name would pass here and fail only when the run writes its results.
  std::map<std::string, SourceLocation> seenProbes;
  for (const ProbeDefinition& probe : network.outputs.probes) {
    auto [it, inserted] = seenProbes.emplace(probe.name, probe.location);
    if (inserted) continue;
    const bool unnamed = probe.name == probe.pipe + "@" + std::to_string(probe.position);
    diagnostics.error(probe.location, "duplicate probe name '" + probe.name + "', first defined at " +
                                          formatLocation(it->second) + " (expected unique names" +
                                          (unnamed ? "; a probe without 'name' is called PIPE@X" : "") + ")");
  }
  for (const ProbeDefinition& probe : network.outputs.probes) {
    const PipeDefinition* pipe = network.findPipe(probe.pipe);
    if (!pipe && !probe.pipe.empty()) {
      diagnostics.error(probe.location, "probe '" + probe.name + "' is on an " + unknownName("pipe", probe.pipe, knownPipes));
    } else if (pipe && probe.position > pipe->length) {
      diagnostics.error(probe.location, "probe '" + probe.name + "' at x = " + formatNumber(probe.position) +
                                            " m lies beyond the end of pipe '" + pipe->name + "' (expected 0 ≤ x ≤ " +
                                            formatNumber(pipe->length) + " m)");
    }
  }
  const std::pair<const char*, const std::vector<std::pair<std::string, SourceLocation>>*> pipeLists[] = {
      {"outputs.profiles.pipes", &network.outputs.profilePipes}, {"outputs.envelopes", &network.outputs.envelopePipes}};
  for (const auto& [listName, list] : pipeLists) {
    std::map<std::string, SourceLocation> listed;
    for (const auto& [name, location] : *list) {
      if (!network.findPipe(name)) {
        diagnostics.error(location, std::string(listName) + " names an " + unknownName("pipe", name, knownPipes));
        continue;
      }
      auto [it, inserted] = listed.emplace(name, location);
      if (!inserted) {
        diagnostics.error(location, std::string(listName) + " lists pipe '" + name + "' again, first at " +
                                        formatLocation(it->second) + " (expected each pipe once)");
      }
    }
  }
  if (network.duration <= 0.0 && network.durationLocation.line > 0) {
    diagnostics.error(network.durationLocation, "simulation.duration must be positive (expected a time in s)");
  }
  if (!diagnostics.empty()) throwInInputOrder(diagnostics);
}

void applyOverrides(NetworkDefinition& network, const RunOverrides& overrides) {
  for (PipeDefinition& pipe : network.pipes) {
    if (overrides.solver) pipe.solver = overrides.solver;
    if (overrides.friction) {
      // The model changes; options written for the pipe (weights, update form, ...) stay.
      FrictionDefinition friction = network.frictionOf(pipe);
      friction.model = *overrides.friction;
      pipe.friction = friction;
    }
    if (overrides.dx) {
      pipe.dx = overrides.dx;
      pipe.reaches.reset();
    }
  }
  if (overrides.solver) network.defaultSolver = *overrides.solver;
  if (overrides.friction) network.defaultFriction.model = *overrides.friction;
  if (overrides.dx) {
    network.defaultDx = overrides.dx;
    // A grid spacing on the command line means "resolve by dx": it replaces a fixed Δt rule.
    if (network.timeStep.dt) {
      network.timeStep.dt.reset();
      network.timeStep.courant = 1.0;
    }
  }
  if (overrides.duration) network.duration = *overrides.duration;
  if (overrides.samplingInterval) network.outputs.samplingInterval = *overrides.samplingInterval;
  if (overrides.recordAll) {
    // Every grid point of every pipe at every step; the series keep the file's sampling interval
    // (the node heads are the pipes' end points).
    network.outputs.profileEveryPipe = true;
    network.outputs.profilePipes.clear();
    network.outputs.profileInterval = 0.0;
  }
}

}  // namespace surge
