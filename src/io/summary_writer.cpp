// summary.json and the terminal summary of a run.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <sys/resource.h>
#include <vector>

#include "surge/friction.hpp"
#include "surge/results_writer.hpp"

namespace surge {
namespace {

// Where the pressure head H − z fell below the vapour pressure head: the model has no cavitation
// (column separation), so results beyond that point are not physical there; say so, with where and
// when. Nodes from their minimum over every step; pipe interiors where an envelope was recorded
// (elevation linear between the end nodes).
struct VapourWarning {
  std::string element;  // "node 'x'" or "pipe 'x'"
  double where = 0.0;   // s (node: time of the minimum) or m (pipe: position of the minimum)
  double pressureHead = 0.0;
};

std::vector<VapourWarning> vapourWarnings(const Simulation& simulation) {
  const NetworkDefinition& network = simulation.network();
  const Recording& recording = simulation.recording();
  const double vapour = network.fluid.vapourPressureHead();
  std::vector<VapourWarning> warnings;
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    const double pressure = recording.nodeExtremes[n].headMin - network.nodes[n].elevation;
    if (pressure < vapour) warnings.push_back({"node '" + network.nodes[n].name + "'", recording.nodeExtremes[n].timeOfHeadMin, pressure});
  }
  for (const Recording::InlineValve& valve : recording.inlineValves) {
    const double pressure = valve.downstreamExtremes.headMin - network.nodes[valve.node].elevation;
    if (pressure < vapour) {
      warnings.push_back({"node '" + network.nodes[valve.node].name + "' (downstream side)",
                          valve.downstreamExtremes.timeOfHeadMin, pressure});
    }
  }
  for (const Recording::Envelope& envelope : recording.envelopes) {
    const PipeDefinition& pipe = network.pipes[envelope.pipe];
    const double zStart = network.findNode(pipe.startNode)->elevation, zEnd = network.findNode(pipe.endNode)->elevation;
    double lowest = 1e300, at = 0.0;
    for (std::size_t i = 0; i < envelope.position.size(); ++i) {
      const double x = envelope.position[i];
      const double pressure = envelope.headMin[i] - (zStart + (zEnd - zStart) * x / pipe.length);
      if (pressure < lowest) {
        lowest = pressure;
        at = x;
      }
    }
    if (lowest < vapour) warnings.push_back({"pipe '" + pipe.name + "'", at, lowest});
  }
  return warnings;
}

// Bytes: the kernel's high-water mark of this process's resident memory so far (Linux reports
// ru_maxrss in KiB), i.e. loading, set-up and the run with its recording; 0 if unavailable.
long peakResidentBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return usage.ru_maxrss * 1024L;
}

// Appends `key: value` to a JSON object without the linear duplicate search of ordered_json's
// operator[] and emplace; node and pipe names are unique (validateNetwork), so none is needed.
void appendMember(nlohmann::ordered_json& object, const std::string& key, nlohmann::ordered_json value) {
  object.get_ref<nlohmann::ordered_json::object_t&>().emplace_back(key, std::move(value));
}

}  // namespace

std::string summaryJson(const Simulation& simulation) {
  const NetworkDefinition& network = simulation.network();
  const TimeStepPlan& plan = simulation.plan();
  const Recording& recording = simulation.recording();
  const SteadyState& steady = simulation.steadyState();
  nlohmann::ordered_json summary;
  summary["surge_version"] = SURGE_VERSION;
  summary["network"] = network.name;
  summary["network_file"] = network.sourceFile;
  summary["units"] = {{"time", "s"}, {"head", "m"}, {"flow", "m^3/s"}, {"length", "m"}, {"wave_speed", "m/s"},
                      {"wave_speed_adjustment", "fraction (c_used / c_input - 1)"},
                      {"wall_seconds", "s, wall-clock time of the time-stepping loop"},
                      {"stage_wall_seconds", "s, wall-clock time of each stage of the run, in the order they ran"},
                      {"peak_rss_bytes", "bytes, peak resident memory of the process (getrusage ru_maxrss)"}};
  summary["duration"] = simulation.time();
  summary["time_step"] = plan.dt;
  summary["steps"] = simulation.stepsTaken();
  summary["limiting_pipe"] = plan.limitingPipe;
  // How Δt was chosen and how far the Courant-1 MOC pipes are from their input wave speeds
  // (docs/theory.md §4, docs/cli.md).
  summary["time_step_plan"] = {{"rule", network.timeStep.dt ? "dt" : "courant"},
                               {"largest_allowed_time_step", plan.largestAllowedDt},
                               {"candidates_evaluated", plan.candidatesEvaluated},
                               {"largest_wave_speed_adjustment", plan.largestAdjustment},
                               {"largest_wave_speed_adjustment_pipe", plan.largestAdjustmentPipe},
                               {"max_wave_speed_adjustment", plan.adjustmentBound}};
  summary["wall_seconds"] = simulation.wallSeconds();
  // In the order a `surge run` goes through them (loading is noted after the set-up it precedes),
  // then any others in the order they were noted.
  static const char* const kStageOrder[] = {"load", "time_step_plan", "steady_state", "segments_and_nodes",
                                            "results_file_attach", "results_file_create", "results_file_wait", "stepping", "results_file_finish"};
  const std::vector<std::pair<std::string, double>>& noted = simulation.stageSeconds();
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const char* stage : kStageOrder) {
    for (const auto& [name, seconds] : noted) {
      if (name == stage) appendMember(stages, name, seconds);
    }
  }
  for (const auto& [name, seconds] : noted) {
    if (std::find(std::begin(kStageOrder), std::end(kStageOrder), name) == std::end(kStageOrder)) appendMember(stages, name, seconds);
  }
  summary["stage_wall_seconds"] = std::move(stages);
  summary["threads"] = simulation.threads();
  summary["peak_rss_bytes"] = peakResidentBytes();
  const MassBalanceReport& balance = simulation.massBalance();
  // Stored-volume change against integrated net inflow over the run (docs/theory.md §Verification).
  summary["mass_balance"] = {{"largest_error_m3", balance.largestError},
                             {"largest_stored_change_m3", balance.largestStoredChange},
                             {"relative_error", balance.relativeError()}};
  summary["vapour_pressure_head"] = network.fluid.vapourPressureHead();
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  for (const VapourWarning& warning : vapourWarnings(simulation)) {
    const bool atNode = warning.element.rfind("node", 0) == 0;
    warnings.push_back({{"element", warning.element}, {atNode ? "time" : "position", warning.where},
                        {"pressure_head_min", warning.pressureHead}});
  }
  summary["vapour_pressure_warnings"] = warnings;
  summary["steady_state"] = {{"iterations", steady.iterations},
                             {"head_residual", steady.headResidual},
                             {"flow_residual", steady.flowResidual}};
  // One entry per node, keyed by index while they are filled: looking a key up in an ordered_json
  // object is a linear search, which made this quadratic (0.4 s for a 10 000-pipe network).
  std::vector<nlohmann::ordered_json> nodeEntries(network.nodes.size());
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    const Recording::NodeExtremes& extremes = recording.nodeExtremes[n];
    nodeEntries[n] = {{"type", nodeKindName(network.nodes[n].kind)},
                                    {"initial_head", steady.nodeHead[n]},
                                    {"head_max", extremes.headMax},
                                    {"time_of_head_max", extremes.timeOfHeadMax},
                                    {"head_min", extremes.headMin},
                                    {"time_of_head_min", extremes.timeOfHeadMin},
                                    {"elevation", network.nodes[n].elevation},
                                    {"pressure_head_min", extremes.headMin - network.nodes[n].elevation}};
  }
  for (const Recording::InlineValve& valve : recording.inlineValves) {
    const std::size_t n = static_cast<std::size_t>(valve.node);
    const Recording::NodeExtremes& extremes = valve.downstreamExtremes;
    nlohmann::ordered_json& entry = nodeEntries[n];
    entry["upstream_pipe"] = network.pipes[valve.upstreamPipe].name;
    entry["downstream_pipe"] = network.pipes[valve.downstreamPipe].name;
    entry["downstream"] = {{"initial_head", steady.downstreamHead[n]},
                           {"head_max", extremes.headMax},
                           {"time_of_head_max", extremes.timeOfHeadMax},
                           {"head_min", extremes.headMin},
                           {"time_of_head_min", extremes.timeOfHeadMin},
                           {"pressure_head_min", extremes.headMin - network.nodes[n].elevation}};
  }
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    const NodeKind kind = network.nodes[n].kind;
    if (kind == NodeKind::end_valve || kind == NodeKind::inline_valve) nodeEntries[n]["initial_flow"] = steady.valveFlow[n];
    if (network.nodes[n].emitterCoefficient > 0.0) nodeEntries[n]["initial_emitter_outflow"] = steady.valveFlow[n];
  }
  nlohmann::ordered_json nodes = nlohmann::ordered_json::object();
  for (std::size_t n = 0; n < network.nodes.size(); ++n) appendMember(nodes, network.nodes[n].name, std::move(nodeEntries[n]));
  summary["nodes"] = std::move(nodes);
  nlohmann::ordered_json pipes = nlohmann::ordered_json::object();
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    const PipeDefinition& pipe = network.pipes[p];
    const PipeGrid& grid = plan.pipes[p];
    const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
    const double reynolds = std::abs(steady.pipeFlow[p]) / area * pipe.diameter / network.fluid.kinematicViscosity;
    nlohmann::ordered_json entry = {{"solver", solverName(network.solverOf(pipe))},
                                    {"friction", frictionName(network.frictionOf(pipe).model)},
                                    {"reaches", grid.reaches},
                                    {"dx", grid.dx},
                                    {"wave_speed_input", pipe.waveSpeed},
                                    {"wave_speed", grid.waveSpeed},
                                    {"wave_speed_adjustment", grid.waveSpeedAdjustment},
                                    {"courant", grid.courant},
                                    {"initial_flow", steady.pipeFlow[p]},
                                    {"initial_reynolds_number", reynolds}};
    if (network.solverOf(pipe) == SolverKind::moc) entry["moc_interpolation"] = mocInterpolationName(pipe.interpolation);
    const PipeFrictionInfo& friction = simulation.pipeFriction(static_cast<int>(p));
    if (reynolds >= 1.0 && friction.steadyPart != "none") {
      entry["initial_friction_factor"] = swameeFrictionFactor(reynolds, pipe.roughness / pipe.diameter);
    }
    nlohmann::ordered_json details = {{"steady_part", friction.steadyPart}};
    if (!friction.unsteadyPart.empty()) details["unsteady_part"] = friction.unsteadyPart;
    if (!friction.weighting.empty()) {
      details["weighting"] = friction.weighting;
      details["weighting_terms"] = friction.weightingTerms;
      details["update"] = convolutionUpdateName(updateOf(network.frictionOf(pipe)));
    }
    if (friction.bStar > 0.0) details["vardy_brown"] = {{"a_star", friction.aStar}, {"b_star", friction.bStar}};
    if (friction.coefficient > 0.0) details["iab_coefficient"] = friction.coefficient;
    if (friction.laminarFallback) details["laminar_fallback"] = "initial flow laminar: Zielke weighting used";
    details["state_doubles"] = friction.stateDoubles;
    entry["friction_details"] = details;
    if (network.solverOf(pipe) == SolverKind::sph) {
      const SphSettings& sph = network.sphOf(pipe);
      entry["sph"] = {{"smoothing_ratio", sph.smoothingRatio}, {"alpha", sph.alpha}, {"beta", sph.beta},
                      {"integrator", sphIntegratorName(sph.integrator)}, {"forced", sph.force},
                      {"presmoothing_steps", sph.presmoothingSteps}};
    }
    appendMember(pipes, pipe.name, std::move(entry));
  }
  summary["pipes"] = std::move(pipes);
  return summary.dump(2);
}

std::string summaryText(const Simulation& simulation) {
  const NetworkDefinition& network = simulation.network();
  const Recording& recording = simulation.recording();
  std::size_t highest = 0, lowest = 0;
  for (std::size_t n = 0; n < network.nodes.size(); ++n) {
    if (recording.nodeExtremes[n].headMax > recording.nodeExtremes[highest].headMax) highest = n;
    if (recording.nodeExtremes[n].headMin < recording.nodeExtremes[lowest].headMin) lowest = n;
  }
  double largestAdjustment = 0.0;
  std::string adjustedPipe;
  for (std::size_t p = 0; p < network.pipes.size(); ++p) {
    const double adjustment = std::abs(simulation.plan().pipes[p].waveSpeedAdjustment);
    if (adjustment >= largestAdjustment) {
      largestAdjustment = adjustment;
      adjustedPipe = network.pipes[p].name;
    }
  }
  std::ostringstream out;
  out.precision(6);
  out << "network " << (network.name.empty() ? network.sourceFile : network.name) << ": " << network.nodes.size()
      << " nodes, " << network.pipes.size() << " pipes, " << simulation.stepsTaken() << " steps of "
      << simulation.plan().dt << " s to t = " << simulation.time() << " s\n";
  out << "  peak head    " << recording.nodeExtremes[highest].headMax << " m at node '" << network.nodes[highest].name
      << "', t = " << recording.nodeExtremes[highest].timeOfHeadMax << " s\n";
  out << "  minimum head " << recording.nodeExtremes[lowest].headMin << " m at node '" << network.nodes[lowest].name
      << "', t = " << recording.nodeExtremes[lowest].timeOfHeadMin << " s\n";
  out << "  largest wave-speed adjustment " << 100.0 * largestAdjustment << " % (pipe '" << adjustedPipe << "')\n";
  for (const VapourWarning& warning : vapourWarnings(simulation)) {
    const bool atNode = warning.element.rfind("node", 0) == 0;
    out << "  warning: pressure head " << warning.pressureHead << " m below the vapour pressure head ("
        << network.fluid.vapourPressureHead() << " m) at " << warning.element << (atNode ? ", t = " : ", x = ")
        << warning.where << (atNode ? " s" : " m") << ": cavitation is not modelled, results there are not physical\n";
  }
  out << "  run time " << simulation.wallSeconds() << " s on " << simulation.threads() << " thread(s), peak memory "
      << static_cast<double>(peakResidentBytes()) / (1024.0 * 1024.0) << " MiB\n";
  return out.str();
}

}  // namespace surge
