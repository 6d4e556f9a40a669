// The interior of bench/bare_moc_loop.cpp (the textbook MOC: friction explicit at the characteristic
// feet, one division by 2B per point) as a Google Benchmark, compiled with -march=native: the
// yardstick for BM_MocInterior/model:1 on the same machine, in the same harness (issue #8: "a bare
// hand-written MOC loop reaches about 0.44 ns here"). docs/performance.md §Kernels.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace {

void bareMocInterior(benchmark::State& state) {
  const int reaches = static_cast<int>(state.range(0));
  // The seed's pipe as in bare_moc_loop.cpp: d = 20 mm, c = 1250 m/s, dx = 0.02 m, Q0 = 7.17e-5 m³/s.
  const double diameter = 0.020, waveSpeed = 1250.0, gravity = 9.806, dx = 0.02, flow = 0.717e-4, lambda = 0.0774;
  const double area = std::numbers::pi * diameter * diameter / 4.0;
  const double B = waveSpeed / (gravity * area);
  const double R = lambda * dx / (2.0 * gravity * diameter * area * area);
  std::vector<double> H(reaches + 1), Q(reaches + 1, flow), Hn(reaches + 1), Qn(reaches + 1, flow);
  for (int i = 0; i <= reaches; ++i) H[i] = 46.14 - i * R * flow * flow;
  Hn = H;
  long step = 0;
  for (auto _ : state) {
    for (int i = 1; i < reaches; ++i) {
      const double Cp = H[i - 1] + B * Q[i - 1] - R * Q[i - 1] * std::abs(Q[i - 1]);
      const double Cm = H[i + 1] - B * Q[i + 1] + R * Q[i + 1] * std::abs(Q[i + 1]);
      Qn[i] = (Cp - Cm) / (2.0 * B);
      Hn[i] = 0.5 * (Cp + Cm);
    }
    // Ends alternate between two states, as in BM_MocInterior, so the flow keeps changing.
    Hn[0] = 46.14;
    Qn[reaches] = (step++ / 100) % 2 ? 0.5 * flow : flow;
    Hn[reaches] = Hn[reaches - 1];
    H.swap(Hn);
    Q.swap(Qn);
    benchmark::DoNotOptimize(H.data());
  }
  const double nodeSteps = static_cast<double>(state.iterations()) * (reaches - 1);
  state.counters["time_per_node_step"] = benchmark::Counter(nodeSteps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel("bare textbook loop, explicit friction, -march=native");
}
BENCHMARK(bareMocInterior)->Name("BM_BareMocInterior")->Arg(761)->Arg(10000)->ArgName("reaches");

}  // namespace
