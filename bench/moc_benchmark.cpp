// MOC kernels in ns per node-step for every friction model, and whole reference runs. Run with
//   build/bench/surge_benchmarks --benchmark_counters_tabular=true
// (docs/performance.md, docs/friction.md quote the numbers).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "friction/friction_factor_table.hpp"
#include "friction/pipe_friction.hpp"
#include "segment/moc_segment.hpp"
#include "surge/loader.hpp"
#include "surge/simulation.hpp"
#include "util/cache_aligned_array.hpp"

namespace surge {
namespace {

const FrictionModel kModels[] = {FrictionModel::none,        FrictionModel::steady,     FrictionModel::quasi_steady,
                                 FrictionModel::zielke,      FrictionModel::vardy_brown, FrictionModel::vardy_seed,
                                 FrictionModel::iab};

// One pipe of the seed's rig (d = 20 mm, c = 1250 m/s, ε = 1 mm, U0 = 0.228 m/s) with `reaches` reaches,
// stepped with fixed end states: isolates the interior update and the friction term.
PipeDefinition seedPipe(int reaches) {
  PipeDefinition pipe;
  pipe.diameter = 0.020;
  pipe.roughness = 1e-3;
  pipe.waveSpeed = 1250.0;
  pipe.length = 0.02 * reaches;
  return pipe;
}

// One segment of the seed's pipe with `friction`, stepped by advanceRig: the flow, the start's fixed
// state and the end's two states, which alternate every 100 steps so the flow keeps changing (the
// history terms see real work).
constexpr double kRigFlow = 7.17e-5;
struct RigSegment {
  PipeFriction friction;  // its unsteady part moved into the segment
  std::unique_ptr<MocSegment> segment;
};
RigSegment rigSegment(const PipeDefinition& pipe, const FrictionDefinition& friction, int reaches,
                      bool stretches = true, bool inPlace = true) {
  const FluidDefinition fluid;
  const double dx = 0.02, dt = dx / pipe.waveSpeed;
  const double area = std::numbers::pi * pipe.diameter * pipe.diameter / 4.0;
  FrictionTableCache tables;
  RigSegment rig{buildPipeFriction(pipe, friction, fluid, {dx, dt, pipe.waveSpeed, 1.0, reaches + 1}, kRigFlow, tables),
                 nullptr};
  MocSegmentParameters parameters;
  parameters.reaches = reaches;
  parameters.impedance = pipe.waveSpeed / (fluid.gravity * area);
  parameters.steadyFriction = rig.friction.steady;
  parameters.stretches = stretches;
  parameters.inPlace = inPlace;
  rig.segment = std::make_unique<MocSegment>(parameters, std::move(rig.friction.unsteady), 46.14, 46.0, kRigFlow);
  return rig;
}
void advanceRig(MocSegment& segment, long step) {
  const EndState start{46.14, -kRigFlow}, ends[2] = {{46.0, kRigFlow}, {60.0, 0.5 * kRigFlow}};
  segment.advance(start, ends[(step / 100) % 2]);
}

void runMocInterior(benchmark::State& state, const PipeDefinition& pipe, const FrictionDefinition& friction,
                    int reaches, bool stretches = true, bool envelope = false, bool inPlace = true) {
  RigSegment rig = rigSegment(pipe, friction, reaches, stretches, inPlace);
  MocSegment& segment = *rig.segment;
  // The extremes laid out as the recorder lays out those a segment tracks: each on a cache line
  // plus seven doubles, so that point 1, where the kernel's vector stores start, begins a line.
  const std::size_t padded = roundUpToCacheLines(segment.heads().size() + kDoublesPerCacheLine - 1);
  CacheAlignedArray extremes(2 * padded);
  double* highest = extremes.data() + kDoublesPerCacheLine - 1;
  double* lowest = highest + padded;
  std::copy(segment.heads().begin(), segment.heads().end(), highest);
  std::copy(segment.heads().begin(), segment.heads().end(), lowest);
  if (envelope) segment.trackEnvelope(highest, lowest);
  long step = 0;
  for (auto _ : state) {
    advanceRig(segment, step++);
    benchmark::DoNotOptimize(segment.heads().data());
  }
  const double nodeSteps = static_cast<double>(state.iterations()) * (reaches - 1);
  // Printed in seconds per node-step with an SI prefix: "424p" is 0.424 ns.
  state.counters["time_per_node_step"] = benchmark::Counter(nodeSteps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(frictionName(friction.model)) + ", " + std::to_string(rig.friction.info.weightingTerms) + " terms");
}

// The quasi-steady lookup alone (friction/friction_factor_table.hpp), F at each of the rig's 762
// points from the flows of a quasi-steady segment after 1 000 of advanceRig's steps (four
// buckets of the table, eight changes of bucket along the pipe: the kind case for its loads), over
// the whole pipe at once: what the step's lookup passes cost without the interior between them
// (docs/performance.md §Session 21).
void quasiSteadyLookup(benchmark::State& state) {
  const int reaches = 761;
  FrictionDefinition friction;
  friction.model = FrictionModel::quasi_steady;
  RigSegment rig = rigSegment(seedPipe(reaches), friction, reaches);
  for (long step = 0; step < 1000; ++step) advanceRig(*rig.segment, step);
  const std::vector<double> flows(rig.segment->flows().begin(), rig.segment->flows().end());
  const QuasiSteadyFriction& quasi = rig.friction.steady.quasi;
  std::vector<double> impedance(flows.size());
  for (auto _ : state) {
    quasiSteadyImpedance(static_cast<int>(flows.size()), quasi.scale, quasi.reynoldsPerFlow, quasi.table->pairs(),
                         flows.data(), impedance.data());
    benchmark::DoNotOptimize(impedance.data());
    benchmark::ClobberMemory();
  }
  state.counters["time_per_node_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * flows.size(),
                                                            benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(quasiSteadyLookup)->Name("BM_QuasiSteadyLookup");

void mocInterior(benchmark::State& state) {
  const int reaches = static_cast<int>(state.range(1));
  FrictionDefinition friction;
  friction.model = kModels[state.range(0)];
  runMocInterior(state, seedPipe(reaches), friction, reaches);
}
// The "10-term convolution": Zielke's model with Kagawa's published 10-term set, on top of
// quasi-steady λ as every unsteady model is; the cost of any 10-term convolution (Vardy–Brown
// fits its terms per pipe, about 20 on the rig).
void mocConvolution10(benchmark::State& state) {
  const int reaches = static_cast<int>(state.range(0));
  FrictionDefinition friction;
  friction.model = FrictionModel::zielke;
  friction.weights = "kagawa";
  runMocInterior(state, seedPipe(reaches), friction, reaches);
}
// 200 reaches: 16 KB of history, all in L1 with the pipe; 761 (61 KB) and 10 000 are not.
BENCHMARK(mocConvolution10)->Name("BM_MocConvolution10Terms")->Arg(200)->Arg(761)->Arg(10000)->ArgName("reaches");

// The same with the head envelope tracked, as in every run (folded into the kernel every other step):
// steady friction, the reference run's kernel.
void mocInteriorEnvelope(benchmark::State& state) {
  const int reaches = static_cast<int>(state.range(1));
  FrictionDefinition friction;
  friction.model = kModels[state.range(0)];
  runMocInterior(state, seedPipe(reaches), friction, reaches, true, true);
}
BENCHMARK(mocInteriorEnvelope)->Name("BM_MocInteriorEnvelope")->ArgsProduct({{1, 3}, {761}})->ArgNames({"model", "reaches"});

// One time level in place of two (MocSegment::inPlace_, steady friction alone), against two, in one
// binary: with and without the envelope, at 381 reaches (six arrays of 18 KB with two levels, in L1
// either way), the rig's 761 (36 KB with two levels, 24 KB with one) and 10 000.
void mocLevels(benchmark::State& state) {
  const int reaches = static_cast<int>(state.range(0));
  FrictionDefinition friction;
  friction.model = FrictionModel::steady;
  runMocInterior(state, seedPipe(reaches), friction, reaches, true, state.range(2) != 0, state.range(1) != 0);
}
BENCHMARK(mocLevels)->Name("BM_MocLevels")->ArgsProduct({{381, 761, 10000}, {0, 1}, {0, 1}})->ArgNames({"reaches", "in_place", "envelope"});

BENCHMARK(mocInterior)->Name("BM_MocInterior")->ArgsProduct({{0, 1, 2, 3, 4, 5, 6}, {761, 10000}})->ArgNames({"model", "reaches"});
// 509 reaches: when the two levels were four std::vectors, each of their heap chunks took 4 096
// bytes at this length, the rows met modulo 4 KB, and steady friction took 0.58 ns instead of 0.45
// (4K aliasing; mocTimeLevelLayout, docs/performance.md §A third machine).
BENCHMARK(mocInterior)->Name("BM_MocInterior")->ArgsProduct({{0, 1}, {509}})->ArgNames({"model", "reaches"});
// Short pipes, as a large network's are (the 10 226-pipe grid at dx = 10 m: 10–20 reaches), with
// steady and quasi-steady friction: what a step costs a pipe whose interior is one or two blocks of
// the kernel, where a long pipe's time per node-step is its per-point part alone (docs/performance.md
// §Scaling: the per-pipe term of the cost model).
BENCHMARK(mocInterior)->Name("BM_MocShortPipe")->ArgsProduct({{1, 2}, {15, 40}})->ArgNames({"model", "reaches"});

// The same step in stretches (MocSegment::advanceInStretches) and as one pass of each stage over the
// whole pipe, in one binary: quasi-steady λ alone, the 10-term convolution, Vardy–Brown.
void mocStretches(benchmark::State& state) {
  const int reaches = static_cast<int>(state.range(1));
  FrictionDefinition friction;
  friction.model = kModels[state.range(0)];
  if (friction.model == FrictionModel::zielke) friction.weights = "kagawa";
  runMocInterior(state, seedPipe(reaches), friction, reaches, state.range(2) != 0);
}
BENCHMARK(mocStretches)->Name("BM_MocStretches")->ArgsProduct({{2, 3, 4}, {761, 10000}, {0, 1}})->ArgNames({"model", "reaches", "stretches"});

// The reference rig, test 1 (dx = 0.02 m, 1 s, MOC): set-up and run, no file output, per model.
void referenceRun(benchmark::State& state) {
  NetworkDefinition network = loadNetworkFile(std::string(SURGE_SOURCE_DIR) + "/networks/martins2016_test1.yaml");
  RunOverrides overrides;
  overrides.friction = kModels[state.range(0)];
  applyOverrides(network, overrides);
  for (auto _ : state) {
    Simulation simulation(network);
    simulation.run();
    benchmark::DoNotOptimize(simulation.recording().time.data());
  }
  state.SetLabel(frictionName(*overrides.friction));
}
BENCHMARK(referenceRun)->Name("BM_ReferenceRunTest1")->DenseRange(0, 6)->ArgName("model")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace surge
