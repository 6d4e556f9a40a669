// Node solves in ns per node and step: the closed-form junction, reservoir and end-valve solutions
// over many nodes with fixed end relations, as the simulation's node stage runs them (one pass over a
// flat array per node kind). Run with
//   build/bench/surge_benchmarks --benchmark_filter=Node --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <vector>

#include "node/end_valve.hpp"
#include "node/junction.hpp"
#include "node/reservoir.hpp"

namespace surge {
namespace {

constexpr int kNodes = 1000;

// Relations of the seed's pipe (B ≈ 4e6 s/m²) with heads spread around 46 m, so no two ends agree.
std::vector<EndRelation> spreadRelations(int ends) {
  std::vector<EndRelation> relations(ends);
  for (int e = 0; e < ends; ++e) relations[e] = {46.0 + 0.01 * (e % 17), 4.06e6 * (1.0 + 0.001 * (e % 5))};
  return relations;
}

void perNodeCounter(benchmark::State& state) {
  state.counters["time_per_node_solve"] = benchmark::Counter(static_cast<double>(state.iterations()) * kNodes,
                                                             benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Junctions of degree `range(0)`, each with its own ends and a small demand.
void BM_NodeJunction(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const std::vector<EndRelation> relations = spreadRelations(kNodes * degree);
  std::vector<EndState> states(relations.size());
  std::vector<int> ends(relations.size());
  for (std::size_t e = 0; e < ends.size(); ++e) ends[e] = static_cast<int>(e);
  std::vector<JunctionNode> junctions;
  for (int n = 0; n < kNodes; ++n) junctions.push_back({n, 1e-6, n * degree, degree});
  std::vector<double> heads(kNodes);
  for (auto _ : state) {
    for (const JunctionNode& node : junctions) heads[node.node] = solveJunction(node, ends.data(), relations.data(), states.data());
    benchmark::DoNotOptimize(heads.data());
    benchmark::ClobberMemory();
  }
  perNodeCounter(state);
}
BENCHMARK(BM_NodeJunction)->Arg(2)->Arg(3)->Arg(4)->ArgName("degree");

void BM_NodeReservoir(benchmark::State& state) {
  const std::vector<EndRelation> relations = spreadRelations(kNodes);
  std::vector<EndState> states(relations.size());
  std::vector<int> ends(relations.size());
  for (std::size_t e = 0; e < ends.size(); ++e) ends[e] = static_cast<int>(e);
  std::vector<ReservoirNode> reservoirs;
  for (int n = 0; n < kNodes; ++n) reservoirs.push_back({n, 46.14, n, 1});
  std::vector<double> heads(kNodes);
  for (auto _ : state) {
    for (const ReservoirNode& node : reservoirs) heads[node.node] = solveReservoir(node, ends.data(), relations.data(), states.data());
    benchmark::DoNotOptimize(heads.data());
    benchmark::ClobberMemory();
  }
  perNodeCounter(state);
}
BENCHMARK(BM_NodeReservoir);

// End valves at a partial opening: the cancellation-free root of the orifice quadratic (one sqrt).
void BM_NodeEndValve(benchmark::State& state) {
  const std::vector<EndRelation> relations = spreadRelations(kNodes);
  std::vector<EndState> states(relations.size());
  std::vector<EndValveNode> valves;
  for (int n = 0; n < kNodes; ++n) valves.push_back({n, n, 7.17e-5, 46.0, 0.0, nullptr});
  std::vector<double> heads(kNodes);
  for (auto _ : state) {
    for (const EndValveNode& node : valves) heads[node.node] = solveEndValve(node, 0.5, relations.data(), states.data());
    benchmark::DoNotOptimize(heads.data());
    benchmark::ClobberMemory();
  }
  perNodeCounter(state);
}
BENCHMARK(BM_NodeEndValve);

}  // namespace
}  // namespace surge
