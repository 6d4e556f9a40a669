// The cost of output (issue #8, "output never dominates"): the reference run (test 1, dx = 0.02 m,
// 1 s, MOC, steady friction) with the file's outputs kept in memory, against the same run streaming
// results.h5 to /tmp, with the file's outputs and with every grid point of every pipe at every step
// (full history). Timed: the stepping and the writing (file creation, blocks, envelopes, summary);
// not timed: loading and setting up the simulation. docs/performance.md quotes the numbers:
//   build/bench/surge_benchmarks --benchmark_filter=Output --benchmark_counters_tabular=true
// (SURGE_BENCH_OUTPUT_DIR=/dev/shm to write to tmpfs instead of /tmp).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>
#include <filesystem>

#include "surge/loader.hpp"
#include "surge/results_writer.hpp"
#include "surge/simulation.hpp"

namespace surge {
namespace {

namespace fs = std::filesystem;

enum class OutputMode {
  memory,
  streamed,
  fullHistoryStreamed,
  fullHistoryDiscarded,
  writtenAtTheEnd,
  solveAlone,
  everyNodeEveryStep
};
const char* kModeNames[] = {"file outputs in memory (no file)", "file outputs streamed to results.h5",
                            "full history streamed to results.h5", "full history, blocks discarded (recorder only)",
                            "file outputs in memory, results.h5 written after the run",
                            "the solve alone: no envelope, probe or profile, series at the start and end only, streamed",
                            "every node head and pipe end at every step, streamed (no envelope, probe or profile)"};

// A sink that drops every block: the recorder's own copying without any file.
class DiscardingSink final : public RecordingSink {
 public:
  void appendSamples(const SampleBlock& block) override { benchmark::DoNotOptimize(block.values); }
  void appendProfile(const ProfileBlock& block) override { benchmark::DoNotOptimize(block.head); }
};

void referenceRunOutput(benchmark::State& state) {
  const auto mode = static_cast<OutputMode>(state.range(0));
  NetworkDefinition network = loadNetworkFile(std::string(SURGE_SOURCE_DIR) + "/networks/martins2016_test1.yaml");
  RunOverrides overrides;
  overrides.recordAll = mode == OutputMode::fullHistoryStreamed || mode == OutputMode::fullHistoryDiscarded;
  applyOverrides(network, overrides);
  if (mode == OutputMode::solveAlone || mode == OutputMode::everyNodeEveryStep) {
    // "Recording every node every step" (issue #8) against the same run recording nothing along the way.
    network.outputs.probes.clear();
    network.outputs.envelopePipes.clear();
    network.outputs.profilePipes.clear();
    network.outputs.samplingInterval = mode == OutputMode::solveAlone ? network.duration : 1e-12;
  }
  // SURGE_BENCH_OUTPUT_DIR=/dev/shm measures without the disk (tmpfs): only the copies remain.
  const char* parent = std::getenv("SURGE_BENCH_OUTPUT_DIR");
  const fs::path directory = (parent ? fs::path(parent) : fs::temp_directory_path()) /
                             ("surge_output_benchmark_" + std::to_string(::getpid()));
  double bytes = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto simulation = std::make_unique<Simulation>(network);
    DiscardingSink discard;
    state.ResumeTiming();
    if (mode == OutputMode::memory) {
      simulation->run();
    } else if (mode == OutputMode::writtenAtTheEnd) {
      simulation->run();
      writeRunOutputs(*simulation, directory.string());
    } else if (mode == OutputMode::fullHistoryDiscarded) {
      simulation->streamRecordingTo(discard);
      simulation->run();
    } else {
      StreamedRunOutputs outputs(*simulation, directory.string());
      simulation->run();
      outputs.commit();
    }
    state.PauseTiming();
    if (fs::exists(directory / "results.h5")) bytes = static_cast<double>(fs::file_size(directory / "results.h5"));
    simulation.reset();  // the in-memory series are freed outside the timing too
    state.ResumeTiming();
  }
  fs::remove_all(directory);
  state.counters["results_MB"] = bytes / 1e6;
  state.SetLabel(kModeNames[state.range(0)]);
}
BENCHMARK(referenceRunOutput)->Name("BM_ReferenceRunOutput")->DenseRange(0, 6)->ArgName("output")->Unit(benchmark::kMillisecond)->UseRealTime();

// The floor of any full history: one step of the rig's pipe (head and flow at 762 points, 12 KB,
// in L1) copied into the next row of a 1 GiB buffer already in memory, as a recorder would have to
// do at every step, with nothing else. bytes_per_second is one core's write bandwidth to memory
// here; the MOC kernel produces those 16 bytes per point in 0.44–0.47 ns (34 GB/s), so a full
// history costs at least the ratio (docs/performance.md, Not there yet).
void fullHistoryRowCopy(benchmark::State& state) {
  constexpr std::size_t kRow = 2 * 762;  // doubles per step
  const std::size_t rows = (std::size_t{1} << 30) / (kRow * sizeof(double));
  std::vector<double> history(rows * kRow, 1.0);  // touched once, before the timing
  const std::vector<double> level(kRow, 2.0);
  std::size_t row = 0;
  for (auto _ : state) {
    std::memcpy(history.data() + row * kRow, level.data(), kRow * sizeof(double));
    benchmark::ClobberMemory();
    row = row + 1 == rows ? 0 : row + 1;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kRow * sizeof(double)));
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(state.iterations()) * (kRow / 2),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(fullHistoryRowCopy)->Name("BM_FullHistoryRowCopy");

}  // namespace
}  // namespace surge
