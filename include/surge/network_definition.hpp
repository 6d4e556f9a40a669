// The network as the user described it: immutable after loading, SI units, every entity with its
// source location so later checks can point at the line that caused a problem.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "surge/diagnostics.hpp"
#include "surge/sph_settings.hpp"

namespace surge {

enum class SolverKind { moc, sph };
// Wall-friction models (docs/friction.md). `steady` freezes λ at the initial Reynolds number;
// `quasi_steady` re-evaluates it from the local flow; the unsteady models add a term to quasi-steady.
enum class FrictionModel { none, steady, quasi_steady, zielke, vardy_brown, vardy_seed, iab };
// How the exponential-sum convolution advances its states over one step (physics.md §3.1).
enum class ConvolutionUpdate { trikha, vitkovsky, exact_linear };
// Vardy–Brown's two fits: smooth pipe (2003) and fully rough pipe (2004).
enum class PipeWall { smooth, rough };
// How an MOC pipe meets the network's Δt: `none` runs it at Courant 1 with its wave speed adjusted to
// L/(NΔt); `space_line` keeps its wave speed and runs at Courant c Δt/Δx ≤ 1, interpolating the feet
// of the characteristics linearly between grid points (Wylie & Streeter; docs/theory.md §4).
enum class MocInterpolation { none, space_line };

const char* solverName(SolverKind solver);
const char* frictionName(FrictionModel friction);
std::optional<SolverKind> solverFromName(const std::string& name);
std::optional<FrictionModel> frictionFromName(const std::string& name);
std::vector<std::string> knownSolverNames();
std::vector<std::string> knownFrictionNames();
const char* convolutionUpdateName(ConvolutionUpdate form);
std::optional<ConvolutionUpdate> convolutionUpdateFromName(const std::string& name);
std::vector<std::string> knownConvolutionUpdateNames();
const char* pipeWallName(PipeWall wall);
std::optional<PipeWall> pipeWallFromName(const std::string& name);
std::vector<std::string> knownPipeWallNames();
const char* mocInterpolationName(MocInterpolation interpolation);
std::optional<MocInterpolation> mocInterpolationFromName(const std::string& name);
std::vector<std::string> knownMocInterpolationNames();

// The friction of one pipe: a model and the options that model reads (ignored by the others, and
// rejected in YAML where they do not apply).
struct FrictionDefinition {
  FrictionModel model = FrictionModel::steady;
  std::string weights;  // zielke: an exponential-sum set; empty = the default set
  std::optional<ConvolutionUpdate> update;  // zielke, vardy_brown, vardy_seed; see updateOf
  PipeWall wall = PipeWall::smooth;                            // vardy_brown
  std::optional<double> coefficient;                           // iab: k (-); default from Vardy's C*
  SourceLocation location;
};
// Models with a steady (wall-shear at the local flow) part, and with an unsteady (history) part.
bool hasSteadyPart(FrictionModel model);
bool hasUnsteadyPart(FrictionModel model);
bool isConvolution(FrictionModel model);
// The update form in effect: as written, else the seed's own (Trikha) form for `vardy_seed`, which
// exists to reproduce the seed, and `exact_linear` for the others (docs/friction.md).
ConvolutionUpdate updateOf(const FrictionDefinition& friction);

struct FluidDefinition {
  double density = 998.2;                // kg/m³, water at 20 °C
  double kinematicViscosity = 1.004e-6;  // m²/s, water at 20 °C
  double gravity = 9.80665;              // m/s², standard gravity
  double vapourPressure = 2339.0;        // Pa (absolute), water at 20 °C
  double atmosphericPressure = 101325.0; // Pa, standard atmosphere
  // Vapour pressure as a gauge pressure head, m: pressure heads H − z below it mean cavitation.
  double vapourPressureHead() const { return (vapourPressure - atmosphericPressure) / (density * gravity); }
};

// Valve opening ξ(t) as a function of time; ξ = 1 is the initial (steady-state) opening.
struct ManeuverDefinition {
  enum class Kind { none, instantaneous, linear, power, table };
  Kind kind = Kind::none;
  double startTime = 0.0;  // s; the closure time for `instantaneous`
  double endTime = 0.0;    // s
  double exponent = 1.0;   // -, power law ξ = 1 − ((t − t_i)/(t_c − t_i))^m
  double finalOpening = 0.0;                      // -, opening reached at endTime (linear, power)
  std::vector<std::pair<double, double>> points;  // (t s, ξ -) for `table`
  SourceLocation location;
};

enum class NodeKind { reservoir, junction, dead_end, end_valve, inline_valve };
const char* nodeKindName(NodeKind kind);

struct NodeDefinition {
  std::string name;
  NodeKind kind = NodeKind::junction;
  double head = 0.0;         // m, reservoir head (at t = 0 when headTable is given)
  std::vector<std::pair<double, double>> headTable;  // (t s, H m): a time-varying reservoir head; empty = fixed
  double demand = 0.0;       // m³/s, constant junction withdrawal (positive leaves the network)
  double emitterCoefficient = 0.0;  // m^2.5/s, k of a junction's pressure-dependent outflow k √(H − z)
  // Valves (end and inline): either Q0 fixed by the user (initialFlow, the seed's style) or a loss
  // coefficient K, ΔH = K Q|Q| / (2 g A²) at ξ = 1 with A from valveDiameter, so Q0 follows from the
  // steady state. Exactly one of the two is given (the loader checks).
  double initialFlow = 0.0;                // m³/s, valve discharge Q0 at opening ξ = 1
  std::optional<double> lossCoefficient;   // K, -
  std::optional<double> valveDiameter;     // m; default: the diameter of the valve's (upstream) pipe
  double elevation = 0.0;    // m, z of the node: pressure head is H − z (an end valve discharges at z)
  ManeuverDefinition maneuver;
  SourceLocation location;
};

// The two pipes of an inline valve: the upstream one is a pipe ending at the valve (`to:`), the
// first in file order when both or neither do; positive valve flow runs upstream → downstream.
struct InlineValvePipes {
  int upstreamPipe = -1, downstreamPipe = -1;
  bool upstreamEndsAtValve = true;     // the upstream pipe's end side touches the valve (else its start)
  bool downstreamEndsAtValve = false;  // the downstream pipe's end side touches the valve
};

struct PipeDefinition {
  std::string name;
  std::string startNode;
  std::string endNode;
  double length = 0.0;     // m
  double diameter = 0.0;   // m
  double waveSpeed = 0.0;  // m/s
  double roughness = 0.0;  // m, absolute (equivalent sand-grain) roughness
  std::optional<SolverKind> solver;      // falls back to defaults.solver
  std::optional<FrictionDefinition> friction;  // falls back to defaults.friction
  std::optional<SphSettings> sph;              // SPH options; falls back to defaults.sph
  std::optional<double> dx;               // m, requested grid spacing
  std::optional<int> reaches;             // or the number of reaches directly
  MocInterpolation interpolation = MocInterpolation::none;  // `moc: {interpolation: ...}`
  SourceLocation interpolationLocation;   // of that key (unset when not given)
  SourceLocation location;
  SourceLocation startNodeLocation;
  SourceLocation endNodeLocation;
};

// A point along a pipe whose head and flow are recorded.
struct ProbeDefinition {
  std::string name;
  std::string pipe;
  double position = 0.0;  // m from the pipe's start node
  SourceLocation location;
};

struct OutputDefinition {
  std::optional<double> samplingInterval;  // s; every step when absent
  std::vector<ProbeDefinition> probes;
  std::vector<std::pair<std::string, SourceLocation>> profilePipes;
  bool profileEveryPipe = false;  // `profiles: {pipes: all}` or `surge run --record-all`: every pipe, file order
  std::optional<double> profileInterval;  // s; 0 (only from `--record-all`, never a file): every step
  std::vector<std::pair<std::string, SourceLocation>> envelopePipes;
};

struct TimeStepDefinition {
  std::optional<double> courant;  // Δt = Cr · min over pipes of dx / c
  std::optional<double> dt;       // s, or Δt directly
  double maxWaveSpeedAdjustment = 0.05;  // -, largest |c'/c − 1| accepted for an MOC pipe
  // -, how far below Δt_max the Courant rule may go to reduce the adjustments: Δt ≥ (1 − r) Δt_max,
  // so a run costs at most 1/(1 − r) times the steps (docs/theory.md §4).
  double maxStepReduction = 0.1;
  SourceLocation location;
};

struct NetworkDefinition {
  std::string sourceFile;  // path as given, for messages
  std::string sourceText;  // the YAML text, stored in results as metadata
  std::string name;
  std::string description;
  FluidDefinition fluid;
  double duration = 0.0;  // s
  SourceLocation durationLocation;
  TimeStepDefinition timeStep;
  SolverKind defaultSolver = SolverKind::moc;
  FrictionDefinition defaultFriction;
  SphSettings defaultSph;
  std::optional<double> defaultDx;  // m
  std::vector<NodeDefinition> nodes;
  std::vector<PipeDefinition> pipes;
  OutputDefinition outputs;

  const NodeDefinition* findNode(const std::string& nodeName) const;
  const PipeDefinition* findPipe(const std::string& pipeName) const;
  SolverKind solverOf(const PipeDefinition& pipe) const { return pipe.solver.value_or(defaultSolver); }
  // An MOC pipe at Courant 1 whose wave speed is adjusted to the network's Δt.
  bool isCourantOneMoc(const PipeDefinition& pipe) const {
    return solverOf(pipe) == SolverKind::moc && pipe.interpolation == MocInterpolation::none;
  }
  bool isInterpolatedMoc(const PipeDefinition& pipe) const {
    return solverOf(pipe) == SolverKind::moc && pipe.interpolation != MocInterpolation::none;
  }
  const SphSettings& sphOf(const PipeDefinition& pipe) const { return pipe.sph ? *pipe.sph : defaultSph; }
  const FrictionDefinition& frictionOf(const PipeDefinition& pipe) const {
    return pipe.friction ? *pipe.friction : defaultFriction;
  }
  // The pipes of the inline valve `node` (both −1 unless exactly two pipes touch it).
  InlineValvePipes inlineValvePipes(const NodeDefinition& node) const;
  // Resistance R (s²/m⁵) of a valve given by its loss coefficient: ΔH = R Q|Q| at ξ = 1,
  // R = K / (2 g A²), A from the valve's diameter or else that of `pipe`.
  double valveResistance(const NodeDefinition& node, const PipeDefinition& pipe) const;
};

}  // namespace surge
