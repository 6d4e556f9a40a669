// The convolution friction update alone, and the floor its memory traffic sets: why the MOC interior
// with 10-term convolution friction costs what it does on pipes whose history does not fit in L1
// (docs/performance.md §Kernels). Per grid point and step.
#include <benchmark/benchmark.h>

#include <vector>

#include "friction/unsteady_friction.hpp"
#include "surge/weighting.hpp"
#include "util/cache_aligned_array.hpp"
#include "util/instruction_set.hpp"

#if SURGE_INSTRUCTION_SET_VERSIONS
#include <immintrin.h>
#endif

namespace surge {
namespace {

constexpr double kRigDimensionlessStep = 1.6e-7;  // 4ν Δt / d² on the seed's rig (dx = 0.02 m)

void perPoint(benchmark::State& state, int points) {
  state.counters["time_per_node_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * points,
                                                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// ConvolutionFriction::update with Kagawa's 10 terms, as BM_MocConvolution10Terms runs it after the
// interior kernel: 201 points (16 KB of history, in L1) and the rig's 762 (61 KB, in L2).
void convolutionUpdate(benchmark::State& state) {
  const int points = static_cast<int>(state.range(0));
  ConvolutionFriction friction(*zielkeWeightingSet("kagawa"), ConvolutionUpdate::exact_linear, kRigDimensionlessStep,
                               points, 1.0);
  std::vector<double> levels[2] = {std::vector<double>(points), std::vector<double>(points)};
  for (int j = 0; j < points; ++j) levels[0][j] = 1e-4 * j, levels[1][j] = 0.99e-4 * j;
  long step = 0;
  for (auto _ : state) {
    friction.update(levels[step & 1].data(), levels[(step + 1) & 1].data());
    ++step;
    benchmark::DoNotOptimize(friction.headLoss());
  }
  perPoint(state, points);
}
BENCHMARK(convolutionUpdate)->Name("BM_ConvolutionUpdate10Terms")->Arg(201)->Arg(762)->ArgName("points");

// The floor of that traffic: the same 10 rows of history, in the same layout, each value loaded, one
// added and stored back, and nothing else (no flows read, no sum, no loss written). What the update
// cannot beat without touching its history less than once a step. Compiled for AVX-512 and for AVX2,
// the widest the processor has (an AVX-512-only loop stopped the benchmark program with an illegal
// instruction on an AMD EPYC of the Zen 3 family).
// Unrolled: as one vector a pass the loop is five instructions, and on an AMD EPYC of the Zen 3
// family it took two cycles a pass wherever those crossed a 64-byte boundary of the code (as they
// did in this program), against one elsewhere: the front end's limit, not the memory's
// (docs/performance.md §Session 21). Four vectors a pass are over that limit wherever they lie.
template <class Values>
[[gnu::always_inline]] inline void addToEach(Values* __restrict history, std::size_t values) {
#pragma GCC unroll 4
  for (std::size_t i = 0; i < values; ++i) history[i] += 1e-9;
}
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx512f"))) void streamHistoryAvx512(double* __restrict history, std::size_t values) {
  addToEach(history, values);
}
__attribute__((target("avx2"))) void streamHistoryAvx2(double* __restrict history, std::size_t values) {
  addToEach(history, values);
}
void streamHistory(double* __restrict history, std::size_t values) {
  if (widestInstructionSet() == InstructionSet::avx512) return streamHistoryAvx512(history, values);
  streamHistoryAvx2(history, values);
}
#else
void streamHistory(double* __restrict history, std::size_t values) { addToEach(history, values); }
#endif
void historyStream(benchmark::State& state) {
  const int points = static_cast<int>(state.range(0)), terms = 10;
  const std::size_t values = terms * roundUpToCacheLines(static_cast<std::size_t>(points));
  CacheAlignedArray history(values);
  for (auto _ : state) {
    streamHistory(history.data(), values);
    benchmark::DoNotOptimize(history.data());
    benchmark::ClobberMemory();
  }
  perPoint(state, points);
}
BENCHMARK(historyStream)->Name("BM_ConvolutionHistoryStream10Terms")->Arg(201)->Arg(762)->ArgName("points");

// Why the update's z_k ← a_k z_k + ΔQ is a multiply and an add, not a fused multiply-add: the same
// 10 rows for 201 points (in L1; 216 doubles a row with the padding, all of them done), each value
// multiplied, added to and stored back, by one fused multiply-add (form 0) or by a multiply and
// then an add (form 1), and nothing else. On an AMD EPYC of the Zen 3 family the fused form took
// about 1.5 cycles a 256-bit store, the other one, as an add alone does (2026-12-18,
// docs/performance.md §Session 21). AVX2 and FMA; skipped without them.
#if SURGE_INSTRUCTION_SET_VERSIONS
template <bool kFused>
__attribute__((target("avx2,fma"))) void multiplyAddRows(double* __restrict history, std::size_t values) {
  const __m256d a = _mm256_set1_pd(0.999), c = _mm256_set1_pd(1e-9);
#pragma GCC unroll 4
  for (std::size_t i = 0; i + 4 <= values; i += 4) {
    const __m256d z = _mm256_loadu_pd(history + i);
    _mm256_storeu_pd(history + i, kFused ? _mm256_fmadd_pd(a, z, c) : _mm256_add_pd(_mm256_mul_pd(a, z), c));
  }
}
#endif
void storeAfterMultiplyAdd(benchmark::State& state) {
#if SURGE_INSTRUCTION_SET_VERSIONS
  if (!instructionSetAvailable(InstructionSet::avx2Fma)) {
    state.SkipWithError("needs AVX2 and FMA");
    return;
  }
  const int points = 201, terms = 10;
  const std::size_t values = terms * convolutionRowStride(points);
  CacheAlignedArray history(values);
  const bool fused = state.range(0) == 0;
  for (auto _ : state) {
    if (fused) multiplyAddRows<true>(history.data(), values);
    else multiplyAddRows<false>(history.data(), values);
    benchmark::DoNotOptimize(history.data());
    benchmark::ClobberMemory();
  }
  state.counters["time_per_store"] = benchmark::Counter(static_cast<double>(state.iterations()) * (values / 4),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(fused ? "fused multiply-add, 256-bit" : "multiply, then add, 256-bit");
#else
  state.SkipWithError("x86-64 only (AVX2 and FMA)");
#endif
}
BENCHMARK(storeAfterMultiplyAdd)->Name("BM_StoreAfterMultiplyAdd")->Arg(0)->Arg(1)->ArgName("form");

}  // namespace
}  // namespace surge
