// Compilation of a NetworkDefinition into segments and nodes, and the fixed list of stages per step:
// valve openings → end relations → node solves → segment advance → failure check → record.
#include "surge/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "node/dead_end.hpp"
#include "node/emitter_junction.hpp"
#include "node/end_valve.hpp"
#include "node/inline_valve.hpp"
#include "node/junction.hpp"
#include "node/reservoir.hpp"
#include "friction/pipe_friction.hpp"
#include "segment/moc_interpolating_segment.hpp"
#include "segment/moc_segment.hpp"
#include "segment/sph_segment.hpp"
#include "simulation/mass_balance.hpp"
#include "simulation/recorder.hpp"
#include "simulation/state_scan.hpp"
#include "simulation/thread_pool.hpp"
#include "simulation/work_partition.hpp"
#include "util/format_number.hpp"
#include "util/stopwatch.hpp"
#include "surge/friction.hpp"
#include "surge/valve_maneuver.hpp"

namespace surge {

struct Simulation::Impl {
  NetworkDefinition network;
  TimeStepPlan plan;
  SteadyState steady;
  std::vector<std::unique_ptr<PipeSegment>> segments;
  std::vector<PipeFrictionInfo> frictionInfo;  // [pipe]
  struct PresmoothingWindow {
    int pipe;
    long firstStep, lastStep;
  };
  std::vector<PresmoothingWindow> presmoothing;
  FrictionTableCache frictionTables;
  std::vector<EndRelation> relations;  // [endIndex]
  std::vector<EndState> endStates;     // [endIndex]
  std::vector<int> nodeEnds;           // flat lists of end indices for reservoirs and junctions
  std::vector<ReservoirNode> reservoirs;
  std::vector<JunctionNode> junctions;
  std::vector<DeadEndNode> deadEnds;
  std::vector<EndValveNode> valves;
  std::vector<InlineValveNode> inlineValves;
  std::vector<EmitterJunctionNode> emitterJunctions;
  struct HeadTable {  // a reservoir whose head follows a (t, H) table
    std::size_t reservoir;  // into reservoirs
    const std::vector<std::pair<double, double>>* points;
  };
  std::vector<HeadTable> headTables;
  std::vector<double> nodeHead;
  std::unique_ptr<Recorder> recorder;
  std::unique_ptr<MassBalance> massBalance;
  // Threads (docs/performance.md §Threads): what each worker computes in the parallel stages of a
  // step. One block holding everything when the run is serial; no pool then.
  struct WorkerBlock {
    IndexRange pipes, reservoirs, junctions, emitterJunctions, deadEnds, valves, inlineValves;
    IndexRange recordedNodes;  // node indices this worker records and checks (any worker may read any node)
  };
  // Per worker, set in the pipe stage: its nodes or pipes failed the fast failure scan this step.
  // One cache line each, so that workers do not share one.
  struct alignas(64) SuspectFlag {
    bool suspect = false;
  };
  std::vector<SuspectFlag> suspects;
  std::vector<WorkerBlock> blocks;
  std::unique_ptr<ThreadPool> pool;
  long step = 0;
  double wallSeconds = 0.0;
  std::vector<std::pair<std::string, double>> stageSeconds;
  double headBound = 0.0;  // m, runaway bound of checkFinite

  explicit Impl(NetworkDefinition definition) : network(std::move(definition)) {
    Stopwatch stopwatch;
    plan = planTimeSteps(network);
    noteStage("time_step_plan", stopwatch.lap());
    steady = solveSteadyState(network);
    noteStage("steady_state", stopwatch.lap());
    buildSegments();
    buildNodes();
    partitionWork(1);
    nodeHead = steady.nodeHead;
    headBound = runawayHeadBound();
    recorder = std::make_unique<Recorder>(network, plan);
    std::vector<double> storage;  // g A Δx / c² per pipe: stored volume per metre of head and reach
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      const double d = network.pipes[p].diameter, c = plan.pipes[p].waveSpeed;
      storage.push_back(network.fluid.gravity * std::numbers::pi * d * d / 4.0 * plan.pipes[p].dx / (c * c));
    }
    massBalance = std::make_unique<MassBalance>(std::move(storage), segments, plan.dt);
    recorder->record(0, 0.0, nodeHead, segments);
    recorder->attachEnvelopes(segments);  // after step 0, whose heads the recorder took itself
    for (std::size_t p = 0; p < segments.size(); ++p) {  // the first step's; each step forms the next's
      relations[2 * p] = segments[p]->startRelation();
      relations[2 * p + 1] = segments[p]->endRelation();
    }
    noteStage("segments_and_nodes", stopwatch.lap());
  }

  void noteStage(const std::string& stage, double seconds) {
    for (auto& [name, total] : stageSeconds) {
      if (name == stage) {
        total += seconds;
        return;
      }
    }
    stageSeconds.emplace_back(stage, seconds);
  }

  // Seed §6 ("the first seven time steps after commencing the valve maneuver, two steps before valve
  // closure, and seven steps after"): for every valve maneuver, the flow of an SPH pipe is smoothed
  // on the `steps` steps after it starts and from 2 steps before it ends to `steps` steps after.
  void planPresmoothing(int pipe, int steps) {
    for (const NodeDefinition& node : network.nodes) {
      const bool valve = node.kind == NodeKind::end_valve || node.kind == NodeKind::inline_valve;
      if (!valve || node.maneuver.kind == ManeuverDefinition::Kind::none) continue;
      const long start = static_cast<long>(std::ceil(node.maneuver.startTime / plan.dt));
      const long end = static_cast<long>(std::ceil(node.maneuver.endTime / plan.dt));
      presmoothing.push_back({pipe, std::max(1L, start + 1), start + steps});
      presmoothing.push_back({pipe, std::max(1L, end - 2), end + steps});
    }
  }

  // A Courant-1 MOC pipe runs with its wave speed adjusted to L/(NΔt); beyond the bound that is no
  // longer the pipe the user described (a slowed pipe changes impedance and timing), so refuse it with
  // the pipe's location, the largest Δt that would work for it and the alternatives. An interpolated
  // MOC pipe keeps its wave speed but needs Courant ≤ 1 and a friction model without history state.
  void checkWaveSpeedAdjustments(DiagnosticList& diagnostics) const {
    const double bound = network.timeStep.maxWaveSpeedAdjustment;
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      const PipeDefinition& pipe = network.pipes[p];
      const PipeGrid& grid = plan.pipes[p];
      if (network.isInterpolatedMoc(pipe)) {
        checkInterpolatedPipe(pipe, grid, diagnostics);
        continue;
      }
      if (!network.isCourantOneMoc(pipe) || std::abs(grid.waveSpeedAdjustment) <= bound) continue;
      const double travel = pipe.length / pipe.waveSpeed;  // s, L/c: Δt of a single exact reach
      const WorkingTimeStep working = largestWorkingTimeStep(travel, plan.dt, bound);
      std::ostringstream message;
      message << "MOC pipe '" << pipe.name << "' (L = " << pipe.length << " m, c = " << pipe.waveSpeed
              << " m/s, L/c = " << travel << " s) ";
      if (travel < plan.dt * (1.0 - bound)) {
        message << "is too short for one reach at Δt = " << plan.dt << " s: L/c < Δt·(1 − " << bound
                << "), so its one reach would run at c' = L/Δt = " << grid.waveSpeed << " m/s, a wave-speed adjustment of "
                << 100.0 * grid.waveSpeedAdjustment << " %, beyond the bound of " << 100.0 * bound
                << " % (expected Δt ≤ L/(c·(1 − " << bound << ")) = " << working.dt
                << " s, the largest Δt that keeps one reach within the bound; or the Courant rule (time_step: "
                   "{courant: 1}), which lets the shortest pipe set Δt; or max_wave_speed_adjustment ≥ "
                << -grid.waveSpeedAdjustment << "; 'moc: {interpolation: space_line}' would need Δt ≤ L/c too)";
      } else {
        message << "would need its wave speed adjusted by " << 100.0 * grid.waveSpeedAdjustment << " % ("
                << grid.reaches << " reach(es) at Δt = " << plan.dt << " s), beyond the bound of " << 100.0 * bound
                << " % (expected a Δt at which L/(N c Δt) is within the bound for a whole N: the largest is Δt = "
                << working.dt << " s with " << working.reaches << " reach(es)"
                << (plan.limitingPipe.empty() ? "" : ", e.g. through a smaller dx on the limiting pipe '" + plan.limitingPipe + "'")
                << "; or 'moc: {interpolation: space_line}' on the pipe to keep its wave speed at Courant < 1; or a "
                   "larger simulation.time_step.max_wave_speed_adjustment)";
      }
      diagnostics.error(pipe.location, message.str());
    }
  }

  // Space-line interpolation needs the feet of the characteristics within one reach (Courant ≤ 1),
  // and friction without a history state at the grid points (docs/theory.md §4).
  void checkInterpolatedPipe(const PipeDefinition& pipe, const PipeGrid& grid, DiagnosticList& diagnostics) const {
    // 1e-12: Δt from the Courant rule reproduces Δx/c only up to round-off.
    if (grid.courant > 1.0 + 1e-12) {
      std::ostringstream message;
      message << "MOC pipe '" << pipe.name << "' with space-line interpolation would run at Courant number "
              << grid.courant << " (c Δt/Δx with Δx = " << grid.dx << " m, Δt = " << plan.dt
              << " s) (expected Courant ≤ 1: Δt ≤ Δx/c = " << grid.dx / pipe.waveSpeed << " s, or a larger dx; "
              << "never beyond Δt = L/c = " << pipe.length / pipe.waveSpeed << " s, one reach)";
      diagnostics.error(pipe.interpolationLocation, message.str());
    }
    const FrictionModel model = network.frictionOf(pipe).model;
    if (hasUnsteadyPart(model)) {
      diagnostics.error(pipe.interpolationLocation,
                        "MOC pipe '" + pipe.name + "' with space-line interpolation cannot use friction '" +
                            frictionName(model) +
                            "' (expected none, steady or quasi_steady: unsteady friction keeps its history at grid "
                            "points, which the characteristics reach only at Courant 1; remove the interpolation)");
    }
  }

  void buildSegments() {
    DiagnosticList diagnostics;
    checkWaveSpeedAdjustments(diagnostics);
    const double g = network.fluid.gravity;
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      const PipeDefinition& pipe = network.pipes[p];
      const PipeGrid& grid = plan.pipes[p];
      const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
      const double flow = steady.pipeFlow[p];
      // An interpolated pipe's characteristics run cΔt = Cr·Δx, so its friction is per that length.
      const double frictionLength = grid.interpolated ? grid.courant * grid.dx : grid.dx;
      PipeFriction friction = buildPipeFriction(
          pipe, network.frictionOf(pipe), network.fluid,
          {frictionLength, plan.dt, grid.waveSpeed, network.duration, grid.reaches + 1}, flow, frictionTables);
      frictionInfo.push_back(friction.info);
      const double startHead = steady.pipeStartHead[p], endHead = steady.pipeEndHead[p];
      if (grid.interpolated) {
        if (friction.unsteady) {  // refused in checkWaveSpeedAdjustments
          segments.push_back(nullptr);
          continue;
        }
        MocInterpolatingParameters parameters{grid.reaches, grid.waveSpeed / (g * area), std::min(grid.courant, 1.0),
                                              friction.steady};
        segments.push_back(std::make_unique<MocInterpolatingSegment>(parameters, startHead, endHead, flow));
        continue;
      }
      if (network.solverOf(pipe) == SolverKind::moc) {
        MocSegmentParameters parameters;
        parameters.reaches = grid.reaches;
        parameters.impedance = grid.waveSpeed / (g * area);
        parameters.steadyFriction = friction.steady;
        segments.push_back(std::make_unique<MocSegment>(parameters, std::move(friction.unsteady), startHead, endHead, flow));
        continue;
      }
      const SphSettings& settings = network.sphOf(pipe);
      if (auto problem = sphStabilityProblem(settings, grid.courant); problem && !settings.force) {
        diagnostics.error(pipe.location, "SPH pipe '" + pipe.name + "' at Courant number " + std::to_string(grid.courant) +
                                             ": " + *problem + " (set 'force: true' under its sph options to run it anyway)");
        segments.push_back(nullptr);
        continue;
      }
      SphSegmentParameters parameters{grid.reaches, grid.dx, plan.dt, grid.waveSpeed, area, g,
                                      grid.waveSpeed / (g * area), friction.steady, settings};
      try {
        segments.push_back(std::make_unique<SphSegment>(parameters, std::move(friction.unsteady), startHead, endHead, flow));
      } catch (const std::invalid_argument& problem) {
        // Grid or settings the scheme cannot run (too few particles, Courant above 1, ψ too small).
        diagnostics.error(pipe.location, "pipe '" + pipe.name + "': " + problem.what() +
                                             " (expected an SPH grid and settings the scheme accepts, docs/sph.md)");
        segments.push_back(nullptr);
        continue;
      }
      if (settings.presmoothingSteps > 0) planPresmoothing(static_cast<int>(p), settings.presmoothingSteps);
    }
    diagnostics.throwIfAny();
    relations.resize(2 * segments.size());
    endStates.resize(2 * segments.size());
  }

  void buildNodes() {
    std::map<std::string, std::vector<int>> endsAt;
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      endsAt[network.pipes[p].startNode].push_back(endIndex(static_cast<int>(p), PipeSide::start));
      endsAt[network.pipes[p].endNode].push_back(endIndex(static_cast<int>(p), PipeSide::end));
    }
    for (std::size_t n = 0; n < network.nodes.size(); ++n) {
      const NodeDefinition& node = network.nodes[n];
      const std::vector<int>& ends = endsAt[node.name];
      const int first = static_cast<int>(nodeEnds.size());
      const int count = static_cast<int>(ends.size());
      const int index = static_cast<int>(n);
      switch (node.kind) {
        case NodeKind::reservoir:
          nodeEnds.insert(nodeEnds.end(), ends.begin(), ends.end());
          if (!node.headTable.empty()) headTables.push_back({reservoirs.size(), &node.headTable});
          reservoirs.push_back({index, node.head, first, count});
          break;
        case NodeKind::junction:
          nodeEnds.insert(nodeEnds.end(), ends.begin(), ends.end());
          if (node.emitterCoefficient > 0.0) {
            emitterJunctions.push_back({index, node.demand, node.emitterCoefficient, node.elevation, first, count});
          } else {
            junctions.push_back({index, node.demand, first, count});
          }
          break;
        case NodeKind::dead_end: deadEnds.push_back({index, ends.front()}); break;
        case NodeKind::end_valve: {
          const double referencePressureHead = steady.nodeHead[n] - node.elevation;
          if (!(referencePressureHead > 0.0)) {
            DiagnosticList diagnostics;
            diagnostics.error(node.location, "end valve '" + node.name + "' has a steady-state pressure head H − z of " +
                                                 std::to_string(referencePressureHead) +
                                                 " m, so it cannot discharge its initial flow to atmosphere "
                                                 "(expected a positive pressure head: raise the reservoir, lower "
                                                 "initial_flow or the valve's elevation)");
            diagnostics.throwIfAny();
          }
          // With a loss coefficient Q0 is the discharge the steady state found (k √h0).
          const double initialFlow = node.lossCoefficient ? steady.valveFlow[n] : node.initialFlow;
          valves.push_back({index, ends.front(), initialFlow, referencePressureHead, node.elevation, &node.maneuver});
          break;
        }
        case NodeKind::inline_valve: inlineValves.push_back(buildInlineValve(n)); break;
      }
    }
  }

  // k² of the valve law: 1/R for a loss coefficient, else Q0²/ΔH0 with ΔH0 from the steady state.
  InlineValveNode buildInlineValve(std::size_t n) const {
    const NodeDefinition& node = network.nodes[n];
    const InlineValvePipes sides = network.inlineValvePipes(node);
    InlineValveNode valve;
    valve.node = static_cast<int>(n);
    valve.upstreamEnd = endIndex(sides.upstreamPipe, sides.upstreamEndsAtValve ? PipeSide::end : PipeSide::start);
    valve.downstreamEnd = endIndex(sides.downstreamPipe, sides.downstreamEndsAtValve ? PipeSide::end : PipeSide::start);
    valve.maneuver = &node.maneuver;
    if (node.lossCoefficient) {
      valve.conductanceSquared = 1.0 / network.valveResistance(node, network.pipes[sides.upstreamPipe]);
      return valve;
    }
    const double headLoss = steady.nodeHead[n] - steady.downstreamHead[n];
    if (!(headLoss > 0.0)) {
      DiagnosticList diagnostics;
      diagnostics.error(node.location, "inline valve '" + node.name + "' would need a steady-state head loss H_up − H_down of " +
                                           std::to_string(headLoss) + " m to pass its initial flow (expected a positive "
                                           "head loss: the head upstream must exceed the head downstream, or give "
                                           "'loss_coefficient' so the steady state finds the flow)");
      diagnostics.throwIfAny();
    }
    valve.conductanceSquared = node.initialFlow * node.initialFlow / headLoss;
    return valve;
  }

  // Splits pipes and nodes into one contiguous block per worker, balanced by work: a pipe costs its
  // grid points plus a fixed per-pipe part (two relations, the virtual advance, the end updates;
  // about as much as kPipeOverheadPoints interior points in the MOC kernel), a node its ends.
  static constexpr double kPipeOverheadPoints = 8.0;
  void partitionWork(int workers) {
    // The pipe stage walks the windows along its pipes; stable, so one pipe's keep their order.
    std::stable_sort(presmoothing.begin(), presmoothing.end(),
                     [](const PresmoothingWindow& a, const PresmoothingWindow& b) { return a.pipe < b.pipe; });
    std::vector<double> pipeWork;
    for (const auto& segment : segments) pipeWork.push_back(segment->points() + kPipeOverheadPoints);
    auto byEnds = [](const auto& nodes) {
      std::vector<double> work;
      for (const auto& node : nodes) work.push_back(1.0 + endsOf(node));
      return work;
    };
    const std::vector<IndexRange> pipes = contiguousBlocks(pipeWork, workers);
    const std::vector<IndexRange> reservoirBlocks = contiguousBlocks(byEnds(reservoirs), workers);
    const std::vector<IndexRange> junctionBlocks = contiguousBlocks(byEnds(junctions), workers);
    const std::vector<IndexRange> emitterBlocks = contiguousBlocks(byEnds(emitterJunctions), workers);
    const std::vector<IndexRange> deadEndBlocks = contiguousBlocks(byEnds(deadEnds), workers);
    const std::vector<IndexRange> valveBlocks = contiguousBlocks(byEnds(valves), workers);
    const std::vector<IndexRange> inlineValveBlocks = contiguousBlocks(byEnds(inlineValves), workers);
    const std::vector<IndexRange> recordedNodeBlocks = contiguousBlocks(std::vector<double>(network.nodes.size(), 1.0), workers);
    blocks.clear();
    for (int w = 0; w < workers; ++w) {
      blocks.push_back({pipes[w], reservoirBlocks[w], junctionBlocks[w], emitterBlocks[w], deadEndBlocks[w], valveBlocks[w],
                        inlineValveBlocks[w], recordedNodeBlocks[w]});
    }
    suspects.assign(workers, {});
  }
  static int endsOf(const ReservoirNode& node) { return node.endCount; }
  static int endsOf(const JunctionNode& node) { return node.endCount; }
  static int endsOf(const DeadEndNode&) { return 1; }
  static int endsOf(const EndValveNode&) { return 1; }
  static int endsOf(const EmitterJunctionNode& node) { return node.endCount; }
  static int endsOf(const InlineValveNode&) { return 2; }

  // `threads` workers (0: every hardware thread), at most one per pipe.
  void useThreads(int threads) {
    if (threads <= 0) threads = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
    const int workers = std::max(1, std::min<int>(threads, static_cast<int>(segments.size())));
    pool.reset();
    if (workers > 1) pool = std::make_unique<ThreadPool>(workers);
    partitionWork(workers);
  }
  int workers() const { return static_cast<int>(blocks.size()); }

  // The parallel stages of a step on one worker's block. Each pipe and node is computed by the same
  // code whatever the block, and every stage only writes what its own pipes or nodes own (their
  // relations, end states, node heads, segment state, mass-balance entries), so results do not
  // depend on the thread count.
  void solveNodes(const WorkerBlock& block, double time) {
    const int* ends = nodeEnds.data();
    EndRelation* r = relations.data();
    EndState* states = endStates.data();
    // A reservoir with a head table: its head at the new level, set by the worker that owns it.
    for (const HeadTable& table : headTables) {
      const int k = static_cast<int>(table.reservoir);
      if (k >= block.reservoirs.begin && k < block.reservoirs.end) reservoirs[k].head = interpolateTable(*table.points, time);
    }
    for (int k = block.reservoirs.begin; k < block.reservoirs.end; ++k) {
      nodeHead[reservoirs[k].node] = solveReservoir(reservoirs[k], ends, r, states);
    }
    for (int k = block.junctions.begin; k < block.junctions.end; ++k) {
      nodeHead[junctions[k].node] = solveJunction(junctions[k], ends, r, states);
    }
    for (int k = block.emitterJunctions.begin; k < block.emitterJunctions.end; ++k) {
      nodeHead[emitterJunctions[k].node] = solveEmitterJunction(emitterJunctions[k], ends, r, states);
    }
    for (int k = block.deadEnds.begin; k < block.deadEnds.end; ++k) {
      nodeHead[deadEnds[k].node] = solveDeadEnd(deadEnds[k], r, states);
    }
    for (int k = block.valves.begin; k < block.valves.end; ++k) {
      const EndValveNode& node = valves[k];
      nodeHead[node.node] = solveEndValve(node, valveOpening(*node.maneuver, time), r, states);
    }
    for (int k = block.inlineValves.begin; k < block.inlineValves.end; ++k) {
      const InlineValveNode& node = inlineValves[k];
      nodeHead[node.node] = solveInlineValve(node, valveOpening(*node.maneuver, time), r, states);
    }
  }
  // The mass balance compares stored volumes every kBalanceStride steps and at the last one,
  // whatever the sampling of the series. Summing the stored volume is a pass over every grid point,
  // so at every step it cost as much as the envelope (9 % of the reference run); every 16 steps it is
  // below 1 %. (It was tied to the sampled steps, so that a run sampled at every step paid it 200
  // times more often than one sampled at its ends only, and reported a maximum over other steps.)
  static constexpr long kBalanceStride = 16;
  bool balanceEvaluatedAt(long newStep) const { return newStep % kBalanceStride == 0 || newStep == plan.steps; }
  // The pipe stage, in one pass per pipe while its data is in cache: advance the interior, apply the
  // pipe's pre-smoothing windows (in their listed order), measure it for the mass balance, form its
  // end relations for the next step's node solves (they depend only on its new state), and record
  // it (envelope, profile); then the range's end flows, in one pass over the node solves' end
  // states (the end heads are the nodes'). `newStep` is the new time level; `presmoothing` is
  // ordered by pipe (partitionWork).
  void advancePipes(IndexRange pipes, long newStep, bool evaluate) {
    const double time = newStep * plan.dt;
    auto window = std::lower_bound(presmoothing.begin(), presmoothing.end(), pipes.begin,
                                   [](const PresmoothingWindow& w, int pipe) { return w.pipe < pipe; });
    for (int p = pipes.begin; p < pipes.end; ++p) {
      PipeSegment& segment = *segments[p];
      segment.advance(endStates[2 * p], endStates[2 * p + 1]);
      for (; window != presmoothing.end() && window->pipe == p; ++window) {
        if (newStep >= window->firstStep && newStep <= window->lastStep) segment.smoothFlow();
      }
      massBalance->measurePipeAfterStep(p, endStates.data(), segment, evaluate);
      relations[2 * p] = segment.startRelation();
      relations[2 * p + 1] = segment.endRelation();
      recorder->recordPipes(newStep, time, segments, p, p + 1);
    }
    recorder->recordPipeEnds(newStep, endStates.data(), pipes.begin, pipes.end);
  }

  // One step on one thread, the stages in the order of the file's header: the recorder's parts as
  // in the threaded stepping; a failed check leaves the step's row uncounted (recorder.hpp).
  void advanceOneStep() {
    recorder->prepare(step + 1);  // may hand a block on, and throw: before the step is counted
    ++step;
    const double time = step * plan.dt;
    const WorkerBlock& all = blocks.front();
    solveNodes(all, time);
    const bool evaluate = balanceEvaluatedAt(step);
    advancePipes(all.pipes, step, evaluate);
    checkFinite(time);
    recorder->recordNodes(step, time, nodeHead, 0, static_cast<int>(nodeHead.size()));
    recorder->finishStep(step, time, segments);
    massBalance->afterStep(evaluate);
  }

  // Steps up to `lastStep` on the pool, every worker looping over the steps of one task, three
  // barriers a step: node solves | pipe stage | serial passes | next step. In the pipe stage each
  // worker also records its own pipes and a share of the nodes (the recorder's parts write disjoint
  // places) and runs the failure check's fast scan on them. The serial passes are independent
  // readers of the new state, each writing only its own results, so they run side by side: the mass
  // balance's sums on the last worker; on the first (the caller's thread) the whole check when a
  // scan failed, the recorder's serial part, progress, and whether to go on. A failure is rethrown
  // on the caller's thread.
  struct ThreadedRun {
    long lastStep = 0;
    const std::function<void(long, long)>* progress = nullptr;
    long reportEvery = 1;
    bool stop = false;              // written by worker 0 before a barrier, read by all after it
    std::exception_ptr failure;
  };
  ThreadedRun threadedRun;

  void runSteps(int worker) {
    const WorkerBlock& block = blocks[worker];
    ThreadedRun& run = threadedRun;
    const bool sumsMass = worker == workers() - 1;
    long newStep = step;  // each worker's own count: worker 0 writes `step` only after two barriers
    for (;;) {
      ++newStep;
      const double time = newStep * plan.dt;
      solveNodes(block, time);
      pool->barrier();
      const bool evaluate = balanceEvaluatedAt(newStep);
      advancePipes(block.pipes, newStep, evaluate);
      // Recording of this worker's share of the nodes (its pipes were recorded in advancePipes)
      // and the failure scan of its nodes and pipes: they read the new state only,
      // which no worker writes before the next barrier.
      recorder->recordNodes(newStep, time, nodeHead, block.recordedNodes.begin, block.recordedNodes.end);
      suspects[worker].suspect = failsFastScan(block, newStep);
      pool->barrier();
      if (sumsMass) massBalance->afterStep(evaluate);
      if (worker == 0) {
        step = newStep;
        try {
          // The whole check, which names the pipe or node, only when some worker saw a bad value.
          if (std::any_of(suspects.begin(), suspects.end(), [](const SuspectFlag& flag) { return flag.suspect; })) {
            checkFinite(time);
          }
          recorder->finishStep(step, time, segments);
          if (*run.progress && step % run.reportEvery == 0) (*run.progress)(step, plan.steps);
          if (step < run.lastStep) recorder->prepare(step + 1);
        } catch (...) {
          run.failure = std::current_exception();
        }
        run.stop = run.failure || step >= run.lastStep;
      }
      pool->barrier();
      if (run.stop) return;
    }
  }

  // The test of checkFinite on one worker's share: a node head beyond the runaway bound (or NaN),
  // and on the pipe-scan steps a non-finite value or a head beyond the bound in one of its pipes.
  bool failsFastScan(const WorkerBlock& block, long newStep) const {
    const IndexRange nodes = block.recordedNodes;
    const ScanResult heads = scanValues(nodeHead.data() + nodes.begin, static_cast<std::size_t>(nodes.end - nodes.begin));
    if (!heads.finite || heads.largest > headBound) return true;
    if (newStep % kPipeScanInterval != 0 && newStep != plan.steps) return false;
    for (int p = block.pipes.begin; p < block.pipes.end; ++p) {
      const ScanResult scan = scanPipe(p);
      if (!scan.finite || scan.largest > headBound) return true;  // worstPipe() would name it
    }
    return false;
  }
  static void runStepsOnWorker(void* context, int worker) noexcept { static_cast<Impl*>(context)->runSteps(worker); }

  void advanceThreaded(long lastStep, const std::function<void(long, long)>& progress, long reportEvery) {
    if (step >= lastStep) return;
    threadedRun = {lastStep, &progress, reportEvery, false, nullptr};
    recorder->prepare(step + 1);  // the workers record the first step's row in the pipe stage
    pool->run(&runStepsOnWorker, this);
    if (threadedRun.failure) std::rethrow_exception(std::exchange(threadedRun.failure, nullptr));
  }

  // Failure detection (issue #7). A diverging scheme grows geometrically, so a bound far above any
  // physical head is crossed only a few e-folds after the first unphysical value: the run stops
  // early without ever flagging a real transient. Nodes are checked every step (cheap, and every
  // pipe hands its end values to a node); the pipe interiors every kPipeScanInterval steps and on
  // the last step, so the report can name the pipe where the state went wrong.
  static constexpr long kPipeScanInterval = 32;

  // Runaway bound: 1000 × (largest steady head magnitude + largest Joukowsky head c|U0|/g over the
  // pipes, scaled by the largest opening any maneuver reaches). Without pumps no head exceeds the
  // highest steady head plus the Joukowsky rises, amplified at most 2× by each junction transmission
  // or dead-end reflection; 1000 ≈ 2^10 leaves room for any real network. A 1 m floor keeps a network
  // at rest on the datum from being flagged for round-off.
  double runawayHeadBound() const {
    double steadyHead = 0.0, joukowsky = 0.0, opening = 1.0;
    for (double head : steady.nodeHead) steadyHead = std::max(steadyHead, std::abs(head));
    for (std::size_t p = 0; p < network.pipes.size(); ++p) {
      const PipeDefinition& pipe = network.pipes[p];
      const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
      const double waveSpeed = std::max(pipe.waveSpeed, plan.pipes[p].waveSpeed);
      joukowsky = std::max(joukowsky, waveSpeed * std::abs(steady.pipeFlow[p]) / (area * network.fluid.gravity));
    }
    for (const NodeDefinition& node : network.nodes) {
      for (const auto& point : node.headTable) steadyHead = std::max(steadyHead, std::abs(point.second));
      opening = std::max(opening, node.maneuver.finalOpening);
      for (const auto& point : node.maneuver.points) opening = std::max(opening, point.second);
    }
    return 1e3 * std::max(1.0, steadyHead + joukowsky * opening);
  }

  // Why pipe p probably diverged: for SPH the measured stability limits (docs/sph.md), for MOC at
  // Courant 1 (stable for any steady friction) the explicit unsteady friction or the grid.
  std::string likelyCause(std::size_t p) const {
    const PipeDefinition& pipe = network.pipes[p];
    const PipeGrid& grid = plan.pipes[p];
    const std::string friction = frictionName(network.frictionOf(pipe).model);
    if (network.solverOf(pipe) == SolverKind::sph) {
      const SphSettings& settings = network.sphOf(pipe);
      const std::string where = "SPH pipe at Courant number " + std::to_string(grid.courant) + ", alpha*Cr = " +
                                std::to_string(settings.alpha * grid.courant) + ", integrator " +
                                sphIntegratorName(settings.integrator);
      if (auto problem = sphStabilityProblem(settings, grid.courant)) {
        return "likely cause: " + where + " is outside the measured stable range (" + *problem +
               "; it ran because of 'force: true')";
      }
      if (settings.smoothingRatio != kMeasuredSmoothingRatio) {
        return "likely cause: " + where + " is inside the stable range measured at smoothing ratio psi = " +
               formatNumber(kMeasuredSmoothingRatio) + ", but this pipe has psi = " + formatNumber(settings.smoothingRatio) +
               ", where no stable range was measured (on the seed's rig psi = 2.0 diverges at alpha*Cr = 0.8; "
               "docs/sph.md §Stability); try psi = 1.4, then check the friction model '" + friction +
               "' and the valve maneuver";
      }
      return "likely cause: " + where + " is inside the measured stable range, so check the friction model '" +
             friction + "' and the valve maneuver";
    }
    return "likely cause: MOC at Courant 1 is stable for any steady friction, so check the friction model '" + friction +
           "' (its unsteady part is explicit) and the wave-speed adjustment of " +
           std::to_string(100.0 * grid.waveSpeedAdjustment) + " %";
  }

  // The pipe with a non-finite value, else the one whose head exceeds the bound the most; −1 if none.
  int worstPipe() const {
    int worst = -1;
    double worstHead = headBound;
    for (std::size_t p = 0; p < segments.size(); ++p) {
      const ScanResult scan = scanPipe(p);
      if (!scan.finite) return static_cast<int>(p);
      if (scan.largest > worstHead) worstHead = scan.largest, worst = static_cast<int>(p);
    }
    return worst;
  }
  // Whether every head and flow of pipe p is finite, and its largest |head|.
  ScanResult scanPipe(std::size_t p) const {
    const std::span<const double> flows = segments[p]->flows();
    const std::span<const double> heads = segments[p]->heads();
    const ScanResult flow = scanValues(flows.data(), flows.size());
    const ScanResult head = scanValues(heads.data(), heads.size());
    return {flow.finite && head.finite, head.largest};
  }

  static std::string describeHead(double head, double bound) {
    if (!std::isfinite(head)) return "the head is not finite";
    return "the head reached " + std::to_string(head) + " m, beyond the runaway bound of " + std::to_string(bound) +
           " m (1000 x the largest steady head plus Joukowsky head)";
  }

  void checkFinite(double time) const {
    int badNode = -1;
    for (std::size_t n = 0; n < nodeHead.size() && badNode < 0; ++n) {
      if (!(std::abs(nodeHead[n]) <= headBound)) badNode = static_cast<int>(n);  // also catches NaN
    }
    if (badNode < 0 && step % kPipeScanInterval != 0 && step != plan.steps) return;
    const int pipe = worstPipe();
    if (pipe >= 0) {
      const std::span<const double> heads = segments[pipe]->heads();
      double head = 0.0;
      for (double value : heads) {
        if (!std::isfinite(value) || std::abs(value) > std::abs(head)) head = value;
        if (!std::isfinite(value)) break;
      }
      bool flowFinite = true;
      for (double value : segments[pipe]->flows()) flowFinite = flowFinite && std::isfinite(value);
      const std::string what = !flowFinite && std::isfinite(head) ? std::string("the flow is not finite")
                                                                   : describeHead(head, headBound);
      throw NumericalFailure("pipe '" + network.pipes[pipe].name + "'", time,
                             what + (badNode >= 0 ? " (seen at node '" + network.nodes[badNode].name + "')" : "") +
                                 "; the scheme diverged; " + likelyCause(pipe));
    }
    if (badNode >= 0) {
      throw NumericalFailure("node '" + network.nodes[badNode].name + "'", time,
                             describeHead(nodeHead[badNode], headBound) + "; the scheme diverged");
    }
  }
};

Simulation::Simulation(NetworkDefinition network) : impl_(std::make_unique<Impl>(std::move(network))) {}
Simulation::~Simulation() = default;

void Simulation::run(const std::function<void(long, long)>& progress) {
  const Stopwatch stopwatch;
  const long steps = impl_->plan.steps;
  const long reportEvery = std::max(1L, steps / 200);
  if (impl_->pool) {
    impl_->advanceThreaded(steps, progress, reportEvery);
  } else {
    while (impl_->step < steps) {
      impl_->advanceOneStep();
      if (progress && impl_->step % reportEvery == 0) progress(impl_->step, steps);
    }
  }
  if (progress) progress(steps, steps);
  impl_->wallSeconds = stopwatch.seconds();
  impl_->noteStage("stepping", impl_->wallSeconds);
}

void Simulation::step() {
  if (impl_->pool) {
    impl_->advanceThreaded(impl_->step + 1, {}, 1);
  } else {
    impl_->advanceOneStep();
  }
}
void Simulation::setThreads(int threads) { impl_->useThreads(threads); }
int Simulation::threads() const { return impl_->workers(); }
const NetworkDefinition& Simulation::network() const { return impl_->network; }
const TimeStepPlan& Simulation::plan() const { return impl_->plan; }
const SteadyState& Simulation::steadyState() const { return impl_->steady; }
const Recording& Simulation::recording() const {
  // Segments that fold their envelope in every other step owe the current level (moc_segment.hpp).
  for (const std::unique_ptr<PipeSegment>& segment : impl_->segments) segment->settleEnvelope();
  return impl_->recorder->recording();
}
void Simulation::streamRecordingTo(RecordingSink& sink) {
  if (impl_->step != 0) throw std::logic_error("Simulation::streamRecordingTo: call it before the first step");
  impl_->recorder->streamTo(sink);
}
std::size_t Simulation::recordingBufferBytes() const { return impl_->recorder->bufferedBytes(); }
double Simulation::time() const { return impl_->step * impl_->plan.dt; }
long Simulation::stepsTaken() const { return impl_->step; }
double Simulation::wallSeconds() const { return impl_->wallSeconds; }
void Simulation::noteStageSeconds(const std::string& stage, double seconds) { impl_->noteStage(stage, seconds); }
const std::vector<std::pair<std::string, double>>& Simulation::stageSeconds() const { return impl_->stageSeconds; }

int Simulation::nodeIndex(const std::string& name) const {
  const NodeDefinition* node = impl_->network.findNode(name);
  return node ? static_cast<int>(node - impl_->network.nodes.data()) : -1;
}
int Simulation::pipeIndex(const std::string& name) const {
  const PipeDefinition* pipe = impl_->network.findPipe(name);
  return pipe ? static_cast<int>(pipe - impl_->network.pipes.data()) : -1;
}
double Simulation::nodeHead(int node) const { return impl_->nodeHead[node]; }
std::span<const double> Simulation::pipeHeads(int pipe) const { return impl_->segments[pipe]->heads(); }
std::span<const double> Simulation::pipeFlows(int pipe) const { return impl_->segments[pipe]->flows(); }
const PipeFrictionInfo& Simulation::pipeFriction(int pipe) const { return impl_->frictionInfo[pipe]; }
const MassBalanceReport& Simulation::massBalance() const { return impl_->massBalance->report(); }

}  // namespace surge
