// A compiled network: discretised, initialised at its steady state, ready to step (docs/theory.md).
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "surge/network_definition.hpp"
#include "surge/recording_sink.hpp"
#include "surge/steady_state.hpp"
#include "surge/time_step_plan.hpp"

namespace surge {

// What a run recorded. Series are sampled every `sampleStride` steps (step 0 included); extremes and
// envelopes are tracked at every step so that no peak between samples is missed. When the run
// streams to a RecordingSink (Simulation::streamRecordingTo), the series (time, nodeHead, pipeEnds,
// probe and profile values) go to the sink and stay empty here; the rest is always filled.
struct Recording {
  long sampleStride = 1;
  // Rows the recorder buffers before it hands a block to its sink (one write per streamed dataset).
  // Fixed at construction, so the buffers do not grow with the number of steps.
  std::size_t sampleRowsPerBlock = 1;
  std::size_t profileRowsPerBlock = 1;
  // Rows the planned run records: samples (steps 0, k, 2k, ... and the last) and profile rows.
  std::size_t plannedSamples = 0;
  std::size_t plannedProfileRows = 0;
  std::vector<double> time;                   // s
  std::vector<std::vector<double>> nodeHead;  // m, [node][sample]
  struct PipeEnds {
    std::vector<double> flowStart, flowEnd;  // m³/s, positive from start node to end node
    std::vector<double> headStart, headEnd;  // m
  };
  std::vector<PipeEnds> pipeEnds;  // [pipe]
  struct Probe {
    std::string name;
    int pipe = 0;
    int point = 0;        // grid point index
    double position = 0;  // m from the start node (of the grid point)
    std::vector<double> head, flow;
  };
  std::vector<Probe> probes;
  struct Profile {
    int pipe = 0;
    long stride = 1;
    std::vector<double> position;   // m
    std::vector<double> time;       // s
    std::vector<double> head, flow; // row-major [time][position]
  };
  std::vector<Profile> profiles;
  struct Envelope {
    int pipe = 0;
    std::vector<double> position, headMax, headMin;
  };
  std::vector<Envelope> envelopes;
  struct NodeExtremes {
    double headMax = 0, headMin = 0, timeOfHeadMax = 0, timeOfHeadMin = 0;
  };
  std::vector<NodeExtremes> nodeExtremes;  // [node], over every step (an inline valve: its upstream side)
  // Inline valves: nodeHead holds the upstream side; the downstream side and the valve flow are here.
  struct InlineValve {
    int node = 0;
    int upstreamPipe = 0, downstreamPipe = 0;
    bool upstreamEndsAtValve = true, downstreamEndsAtValve = false;
    std::vector<double> headDownstream;  // m
    std::vector<double> flow;            // m³/s, upstream → downstream
    NodeExtremes downstreamExtremes;     // over every step
  };
  std::vector<InlineValve> inlineValves;
};

// What the friction of one pipe became once compiled (for summaries and tests).
struct PipeFrictionInfo {
  std::string model;            // the FrictionModel name
  std::string steadyPart;       // "none", "frozen" or "quasi_steady"
  std::string unsteadyPart;     // "" or a description of the history term
  std::string weighting;        // convolution models: the exponential-sum set used
  int weightingTerms = 0;       // its number of terms
  double aStar = 0.0, bStar = 0.0;  // vardy_brown: A* (-) and B* (-) frozen at the initial Re
  double coefficient = 0.0;     // iab: k (-)
  bool laminarFallback = false; // a turbulent weighting replaced by Zielke's (initial flow laminar)
  std::size_t stateDoubles = 0; // numbers of history state held (0 without unsteady friction)
};

// The network's mass balance over a run: the largest |stored-volume change − integrated net inflow|
// and the largest stored-volume change itself (both m³), over every 16th step
// and the last one, whatever the sampling (docs/theory.md).
struct MassBalanceReport {
  double largestError = 0.0;         // m³
  double largestStoredChange = 0.0;  // m³
  long evaluations = 0;
  double relativeError() const { return largestStoredChange > 0.0 ? largestError / largestStoredChange : 0.0; }
};

class Simulation {
 public:
  // Plans the time step, solves the steady state and builds every segment and node.
  // Throws InputError when the network cannot be set up (e.g. no steady state).
  explicit Simulation(NetworkDefinition network);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Runs all planned steps. `progress(step, steps)` is called now and then when given.
  // Throws NumericalFailure naming the node and time when the state stops being finite.
  void run(const std::function<void(long, long)>& progress = {});
  // Advances a single step (for tests and embedding).
  void step();
  // Runs the stages of every following step on `threads` threads (0: one per hardware thread),
  // at most one per pipe; 1, the default, runs serially. Results are bitwise the same for any count.
  void setThreads(int threads);
  int threads() const;  // worker threads in use (≥ 1)

  const NetworkDefinition& network() const;
  const TimeStepPlan& plan() const;
  const SteadyState& steadyState() const;
  // The in-memory recording; complete up to the current step (buffered rows are handed on first,
  // and the envelopes settled: MOC pipes fold their interior heads in two steps at a time). Not to
  // be called while the run steps, nor from two threads at once: it writes the buffers it reads.
  const Recording& recording() const;
  // Sends the series to `sink` instead of memory, in blocks of Recording::*RowsPerBlock rows, the
  // last block when the last planned step is taken. Call before the first step; `sink` must outlive
  // the stepping. Throws std::logic_error when steps were already taken.
  void streamRecordingTo(RecordingSink& sink);
  // Bytes of the recorder's buffers, wherever they are (a streaming sink may hold one of its two
  // blocks of series): fixed at construction, and at streamRecordingTo for a sink that keeps blocks
  // (RecordingSink::keepsSampleBlocks), whatever the number of steps.
  std::size_t recordingBufferBytes() const;
  double time() const;
  long stepsTaken() const;
  double wallSeconds() const;  // of the last run()
  // Wall-clock seconds of the stages of a run, in the order they were first noted (summary.json
  // "stage_wall_seconds"): the constructor notes its own (time_step_plan, steady_state,
  // segments_and_nodes), run() notes stepping, and a caller may note what it does around them
  // (loading the file, writing results). Noting a stage again adds to it.
  void noteStageSeconds(const std::string& stage, double seconds);
  const std::vector<std::pair<std::string, double>>& stageSeconds() const;

  int nodeIndex(const std::string& name) const;  // −1 when absent
  int pipeIndex(const std::string& name) const;
  double nodeHead(int node) const;  // m, current
  std::span<const double> pipeHeads(int pipe) const;  // m, current, along the pipe (valid until the next step)
  std::span<const double> pipeFlows(int pipe) const;  // m³/s
  const PipeFrictionInfo& pipeFriction(int pipe) const;
  const MassBalanceReport& massBalance() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace surge
