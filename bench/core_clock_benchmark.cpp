// The core's clock while the benchmarks run: a chain of dependent integer additions, one a cycle on
// current x86-64 and Arm cores, so additions per second is the clock the benchmark saw (turbo,
// throttling, and time the hypervisor gave to other guests all included). The machine under this
// project changes between sessions and its clock moves (2.55 to 3.2 GHz on the same kind of AMD
// EPYC); scripts/benchmark_targets.py runs this interleaved with the kernels and prints their cycles
// per node-step beside their nanoseconds (docs/performance.md §Session 20).
#include <benchmark/benchmark.h>

#include <cstdint>

namespace {

// 8 × `rounds` additions, each waiting on the one before: the empty asm makes the compiler keep
// every addition (it may not fold them into one) and costs no instruction.
[[gnu::noinline]] std::uint64_t dependentAdditions(std::uint64_t rounds) {
  std::uint64_t sum = 0;
  for (std::uint64_t round = 0; round < rounds; ++round) {
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) {
      sum += 1;
      asm volatile("" : "+r"(sum));
    }
  }
  return sum;
}

void coreClock(benchmark::State& state) {
  constexpr std::uint64_t kRounds = 1 << 17;  // about 0.4 ms a call at 2.5 GHz
  for (auto _ : state) benchmark::DoNotOptimize(dependentAdditions(kRounds));
  // Additions per second, printed with an SI prefix: "2.7G/s" is 2.7 GHz.
  state.counters["clock"] = benchmark::Counter(static_cast<double>(state.iterations()) * 8.0 * kRounds,
                                               benchmark::Counter::kIsRate);
  state.SetLabel("dependent integer additions per second = core clock");
}
BENCHMARK(coreClock)->Name("BM_CoreClock");

}  // namespace
