// Steps of a large network in-process, one thread, no file: the per-pipe part of a step (node
// solves, the pipe stage's calls, relations, recording, the failure scan) that a long pipe
// amortises and a network of 10 000 short ones does not (docs/performance.md §Scaling, §Session 20).
// The network is issue #8's generated grid, not checked in (networks/large/README.md);
// scripts/benchmarks.sh generates it first with
//   /usr/bin/python3 scripts/generate_grid_network.py --rows 72 --columns 72 --demand-scale 0.0193
//   --out out/grid_72x72.yaml
// Compare builds with several processes each (scripts/alternate-benchmarks.sh): on the Zen 3 EPYC
// one process's minimum differed from the next one's by up to 30 % with the same binary.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "surge/loader.hpp"
#include "surge/simulation.hpp"
#include "util/format_number.hpp"

namespace surge {
namespace {

const std::string kGridFile = std::string(SURGE_SOURCE_DIR) + "/out/grid_72x72.yaml";

// One simulation per dx, built once (loading and the steady state take a second), stepped on by
// every iteration: 100 steps each.
void largeNetworkSteps(benchmark::State& state) {
  if (!std::filesystem::exists(kGridFile)) {
    state.SkipWithError(("no " + kGridFile + ": generate it as networks/large/README.md says").c_str());
    return;
  }
  const double dx = static_cast<double>(state.range(0)) / 10.0;
  static std::map<long, std::unique_ptr<Simulation>> simulations;
  std::unique_ptr<Simulation>& simulation = simulations[state.range(0)];
  if (!simulation) {
    NetworkDefinition network = loadNetworkFile(kGridFile);
    RunOverrides overrides;
    overrides.dx = dx;
    overrides.duration = 1e4;  // never reached: the steps are the benchmark's
    applyOverrides(network, overrides);
    simulation = std::make_unique<Simulation>(std::move(network));
  }
  constexpr int kSteps = 100;
  for (auto _ : state) {
    for (int k = 0; k < kSteps; ++k) simulation->step();
  }
  const auto pipes = static_cast<double>(simulation->network().pipes.size());
  const double steps = static_cast<double>(state.iterations()) * kSteps;
  state.counters["time_per_pipe_step"] = benchmark::Counter(steps * pipes, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::to_string(static_cast<long>(pipes)) + " pipes, dx " + formatNumber(dx) + " m");
}
// dx in tenths of a metre: 10 m (pipes of 11–21 points) and 2.5 m (41–81).
BENCHMARK(largeNetworkSteps)->Name("BM_LargeNetworkSteps")->Arg(100)->Arg(25)->ArgName("dx_decimetres")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace surge
