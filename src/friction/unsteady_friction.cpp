// Unsteady friction terms.
#include "friction/unsteady_friction.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "surge/friction.hpp"

#if SURGE_INSTRUCTION_SET_VERSIONS
#include <immintrin.h>
#endif

namespace surge {

std::size_t convolutionRowStride(std::size_t points) {
  const std::size_t lines = roundUpToCacheLines(points) / kDoublesPerCacheLine;
  return (lines % 2 == 1 ? lines : lines + 1) * kDoublesPerCacheLine;
}

namespace {

// The update's version for `set` (below).
ConvolutionFriction::UpdateFunction convolutionUpdateFor(InstructionSet set);

}  // namespace

ConvolutionFriction::ConvolutionFriction(const ExponentialSum& weighting, ConvolutionUpdate form,
                                         double dimensionlessStep, int points, double lossPerFlow,
                                         InstructionSet instructionSet)
    : UnsteadyFriction(points),
      name_(weighting.name),
      form_(form),
      update_(convolutionUpdateFor(widestAvailableUpTo(instructionSet))),
      terms_(static_cast<int>(weighting.weights.size())),
      points_(points),
      lossPerFlow_(lossPerFlow),
      stride_(convolutionRowStride(static_cast<std::size_t>(points))),
      state_(static_cast<std::size_t>(terms_) * stride_) {
  for (int k = 0; k < terms_; ++k) {
    const double m = weighting.weights[k], nDt = weighting.exponents[k] * dimensionlessStep;
    const double decay = std::exp(-nDt);
    decay_.push_back(decay);
    switch (form) {
      case ConvolutionUpdate::trikha: gain_.push_back(m); break;                           // the seed's eq. (5)
      case ConvolutionUpdate::vitkovsky: gain_.push_back(m * std::exp(-0.5 * nDt)); break;  // midpoint
      case ConvolutionUpdate::exact_linear:
        // Exact for U linear over the step: ∫_0^Δτ e^(−n s) ds / Δτ, with its small-nΔτ limit.
        gain_.push_back(m * (nDt > 1e-8 ? -std::expm1(-nDt) / nDt : 1.0 - 0.5 * nDt));
        break;
    }
  }
}

namespace {

// The update, per instruction set (util/instruction_set.hpp chooses, as for the MOC kernel).
// The state is each term's decayed sum of flow changes, z_k = y_k / b_k, so that a term costs
// z_k ← a_k z_k + ΔQ and one multiply-add S ← b_k z_k + S, instead of two multiplies and two adds
// for y_k ← a_k y_k + b_k ΔQ, S ← S + y_k: 12–16 % faster per node-step on the Intel machine. S is
// the same sum, Σ b_k z_k = Σ y_k; only the rounding differs.
// z_k is a multiply and then an add in every version, never one fused multiply-add: on an AMD EPYC
// of the Zen 3 family a 256-bit store of a fused multiply-add's result took about 1.5 cycles, of a
// multiply's or an add's one (BM_StoreAfterMultiplyAdd), and the update stores every z_k. With the
// fused z_k the update took 1.49–1.52 ns a point with the history in L1 (201 points) and 1.53–1.55
// on the rig's 762, with the multiply and add 1.09–1.11 and 1.29–1.33 (2026-12-18,
// docs/performance.md §Session 21); just streaming that history, each value loaded, added to and
// stored back, takes 0.89 and 1.01 ns there (bench/convolution_benchmark.cpp). The sum stays
// fused: it is never stored, and as a multiply and an add too it made the update slower, 1.22 and
// 1.49 ns against 1.105 and 1.263 in the same rounds. The multiply and the add stay two operations
// only because the project builds with -ffp-contract=off (CMakeLists.txt): GCC's _mm256_mul_pd and
// _mm256_add_pd are plain vector arithmetic, which it would otherwise contract into one
// multiply-add in an "fma" target.
// Every point adds its terms in the order k = 0, 1, … in every version; the versions that fuse
// (AVX2 + FMA, AVX-512, and the baseline where the target has a fast FMA) round each S ← b_k z_k + S
// once and so give the same bits, the unfused x86-64 baseline rounds it twice (tests/unit/
// convolution_test.cpp).

// One point j: its terms, then loss = scale · Σ b_k z_k.
template <bool kFused>
[[gnu::always_inline]] inline void updatePoint(int j, int terms, std::size_t stride, const double* __restrict decay,
                                               const double* __restrict gain, const double* __restrict flowNew,
                                               const double* __restrict flowOld, double* __restrict state,
                                               double* __restrict loss, double scale) {
  const double change = flowNew[j] - flowOld[j];
  double sum = 0.0;
  for (int k = 0; k < terms; ++k) {
    double& z = state[k * stride + j];
    z = decay[k] * z + change;  // never fused, in every version (above)
    sum = multiplyAdd<kFused>(gain[k], z, sum);
  }
  loss[j] = sum * scale;
}

// Eight points in one value of GCC/Clang's vector extension (four SSE2 registers in the baseline).
typedef double PointBlock __attribute__((vector_size(64)));
constexpr int kBlock = 8;

// The blocks of a sweep over `points`: blocks of `wide` points from the first, then blocks of
// `narrow` (up to wide / narrow − 1 of them), then single points. A reversed sweep takes the same
// blocks last to first. A point may still go through a block in one sweep and alone in another (a
// segment updating stretch by stretch splits the pipe elsewhere): the same bits, since the vector
// multiply-adds and std::fma round alike, and the unfused baseline's a·b + c is never contracted
// (-ffp-contract=off, which also keeps every version's z_k a multiply and an add; tests/unit/
// convolution_test.cpp checks every size from 1 to 40 points).
struct SweepBlocks {
  int wideEnd, narrowEnd;
  SweepBlocks(int points, int wide, int narrow)
      : wideEnd(points / wide * wide), narrowEnd(wideEnd + (points - wideEnd) / narrow * narrow) {}
};

// Eight points of the unfused baseline, multiplied and added per lane exactly as the scalar tail does.
[[gnu::always_inline]] inline void convolutionBlockBaseline(int j, int terms, std::size_t stride, const double* __restrict decay,
                                                            const double* __restrict gain, const double* __restrict flowNew,
                                                            const double* __restrict flowOld, double* __restrict state,
                                                            double* __restrict loss, double scale) {
  // memcpy: the unaligned vector loads and stores (no alignment is assumed for the arrays).
  PointBlock newer, older, sum = {};
  std::memcpy(&newer, flowNew + j, sizeof newer);
  std::memcpy(&older, flowOld + j, sizeof older);
  const PointBlock change = newer - older;
  for (int k = 0; k < terms; ++k) {
    double* z = state + k * stride + j;
    PointBlock history;
    std::memcpy(&history, z, sizeof history);
    history = decay[k] * history + change;
    std::memcpy(z, &history, sizeof history);
    sum = gain[k] * history + sum;
  }
  sum *= scale;
  std::memcpy(loss + j, &sum, sizeof sum);
}

// Baseline: unfused, blocks of eight, then single points; fused (a target with a fast FMA), every
// point alone through std::fma.
void convolutionUpdateBaseline(int terms, int points, std::size_t stride, const double* __restrict decay, const double* __restrict gain,
                               const double* __restrict flowNew, const double* __restrict flowOld,
                               double* __restrict state, double* __restrict loss, double scale, bool reversed) {
  const int blockedEnd = kBaselineFused ? 0 : points / kBlock * kBlock;
  if (!reversed) {
    for (int j = 0; j < blockedEnd; j += kBlock) convolutionBlockBaseline(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blockedEnd; j < points; ++j) updatePoint<kBaselineFused>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
  } else {
    for (int j = points - 1; j >= blockedEnd; --j) updatePoint<kBaselineFused>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blockedEnd - kBlock; j >= 0; j -= kBlock) convolutionBlockBaseline(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
  }
}

#if SURGE_INSTRUCTION_SET_VERSIONS
// Blocks of kVectors × four (AVX2) or × eight (AVX-512) points run through all terms with ΔQ and the
// running sums in registers, so each term-point costs one load and one store of z_k; then single
// vectors, then the last points alone. Several vectors a block: each point's sum is a chain of
// `terms` dependent multiply-adds (4 cycles each), and independent chains side by side keep the two
// multiply-add units busy where one left them waiting on the chain's latency (two vectors: 0.96 →
// 0.84 ns per point with the history in L1; four, 2026-12-17: 0.94 → 0.88 ns there and 2.42–2.48 →
// 2.33–2.38 ns a node-step on the rig's pipe for AVX-512, 1.34–1.37 → 1.14–1.18 ns and 2.49–2.52 →
// 2.28–2.29 ns at 200 reaches for AVX2, unchanged at 761; docs/performance.md §Kernels). Every
// point still adds its terms in order k = 0, 1, …, so the blocking changes no bit. Written with
// intrinsics, once per instruction set: one generic body over eight-lane arrays with std::fma per
// lane, tried for all versions, kept the lanes in memory (5.5 against 3.0 ns per node-step).
template <int kVectors>
[[gnu::always_inline]] __attribute__((target("avx2,fma"))) inline void convolutionBlockAvx2Fma(
    int j, int terms, std::size_t stride, const double* __restrict decay, const double* __restrict gain,
    const double* __restrict flowNew, const double* __restrict flowOld, double* __restrict state,
    double* __restrict loss, double scale) {
  __m256d change[kVectors], sum[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    change[v] = _mm256_sub_pd(_mm256_loadu_pd(flowNew + j + 4 * v), _mm256_loadu_pd(flowOld + j + 4 * v));
    sum[v] = _mm256_setzero_pd();
  }
#pragma GCC unroll 16  // as in the AVX-512 version below
  for (int k = 0; k < terms; ++k) {
    double* z = state + k * stride + j;
    const __m256d a = _mm256_set1_pd(decay[k]), b = _mm256_set1_pd(gain[k]);
    for (int v = 0; v < kVectors; ++v) {
      const __m256d history = _mm256_add_pd(_mm256_mul_pd(a, _mm256_loadu_pd(z + 4 * v)), change[v]);
      _mm256_storeu_pd(z + 4 * v, history);
      sum[v] = _mm256_fmadd_pd(b, history, sum[v]);
    }
  }
  for (int v = 0; v < kVectors; ++v) _mm256_storeu_pd(loss + j + 4 * v, _mm256_mul_pd(sum[v], _mm256_set1_pd(scale)));
}

__attribute__((target("avx2,fma"))) void convolutionUpdateAvx2Fma(int terms, int points, std::size_t stride,
                                                                  const double* __restrict decay,
                                                                  const double* __restrict gain,
                                                                  const double* __restrict flowNew,
                                                                  const double* __restrict flowOld,
                                                                  double* __restrict state, double* __restrict loss,
                                                                  double scale, bool reversed) {
  const SweepBlocks blocks(points, 16, 4);
  if (!reversed) {
    for (int j = 0; j < blocks.wideEnd; j += 16) convolutionBlockAvx2Fma<4>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.wideEnd; j < blocks.narrowEnd; j += 4) convolutionBlockAvx2Fma<1>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.narrowEnd; j < points; ++j) updatePoint<true>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
  } else {
    for (int j = points - 1; j >= blocks.narrowEnd; --j) updatePoint<true>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.narrowEnd - 4; j >= blocks.wideEnd; j -= 4) convolutionBlockAvx2Fma<1>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.wideEnd - 16; j >= 0; j -= 16) convolutionBlockAvx2Fma<4>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
  }
}

template <int kVectors>
[[gnu::always_inline]] __attribute__((target("avx512f,avx2,fma"))) inline void convolutionBlockAvx512(
    int j, int terms, std::size_t stride, const double* __restrict decay, const double* __restrict gain,
    const double* __restrict flowNew, const double* __restrict flowOld, double* __restrict state,
    double* __restrict loss, double scale) {
  __m512d change[kVectors], sum[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    change[v] = _mm512_sub_pd(_mm512_loadu_pd(flowNew + j + 8 * v), _mm512_loadu_pd(flowOld + j + 8 * v));
    sum[v] = _mm512_setzero_pd();
  }
  // Unrolled 16 times though the count is known only at run time: fewer counter, pointer and
  // branch instructions a term. 2–6 % faster a node-step for 10, 14 and 20 terms on MOC and SPH
  // pipes (docs/performance.md §Kernels); the terms go in the same order, so no bit changes.
#pragma GCC unroll 16
  for (int k = 0; k < terms; ++k) {
    double* z = state + k * stride + j;
    const __m512d a = _mm512_set1_pd(decay[k]), b = _mm512_set1_pd(gain[k]);
    for (int v = 0; v < kVectors; ++v) {
      const __m512d history = _mm512_add_pd(_mm512_mul_pd(a, _mm512_loadu_pd(z + 8 * v)), change[v]);
      _mm512_storeu_pd(z + 8 * v, history);
      sum[v] = _mm512_fmadd_pd(b, history, sum[v]);
    }
  }
  for (int v = 0; v < kVectors; ++v) _mm512_storeu_pd(loss + j + 8 * v, _mm512_mul_pd(sum[v], _mm512_set1_pd(scale)));
}

__attribute__((target("avx512f,avx2,fma"))) void convolutionUpdateAvx512(int terms, int points, std::size_t stride,
                                                                         const double* __restrict decay,
                                                                         const double* __restrict gain,
                                                                         const double* __restrict flowNew,
                                                                         const double* __restrict flowOld,
                                                                         double* __restrict state,
                                                                         double* __restrict loss, double scale,
                                                                         bool reversed) {
  const SweepBlocks blocks(points, 32, 8);
  if (!reversed) {
    for (int j = 0; j < blocks.wideEnd; j += 32) convolutionBlockAvx512<4>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.wideEnd; j < blocks.narrowEnd; j += 8) convolutionBlockAvx512<1>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.narrowEnd; j < points; ++j) updatePoint<true>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
  } else {
    for (int j = points - 1; j >= blocks.narrowEnd; --j) updatePoint<true>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.narrowEnd - 8; j >= blocks.wideEnd; j -= 8) convolutionBlockAvx512<1>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
    for (int j = blocks.wideEnd - 32; j >= 0; j -= 32) convolutionBlockAvx512<4>(j, terms, stride, decay, gain, flowNew, flowOld, state, loss, scale);
  }
}
#endif

ConvolutionFriction::UpdateFunction convolutionUpdateFor(InstructionSet set) {
#if SURGE_INSTRUCTION_SET_VERSIONS
  if (set == InstructionSet::avx512) return &convolutionUpdateAvx512;
  if (set == InstructionSet::avx2Fma) return &convolutionUpdateAvx2Fma;
#else
  (void)set;
#endif
  return &convolutionUpdateBaseline;
}

}  // namespace

void ConvolutionFriction::updatePoints(int begin, int end, const double* flowNew, const double* flowOld, bool backward) {
  update_(terms_, end - begin, stride_, decay_.data(), gain_.data(), flowNew + begin, flowOld + begin,
          state_.data() + begin, headLoss_.data() + begin, lossPerFlow_, backward);
}

void ConvolutionFriction::update(const double* flowNew, const double* flowOld) {
  updatePoints(0, points_, flowNew, flowOld, reversed_);
  reversed_ = !reversed_;
}

std::string ConvolutionFriction::describe() const {
  std::ostringstream out;
  out << "convolution, " << terms_ << " terms (" << name_ << "), update " << convolutionUpdateName(form_);
  return out.str();
}

InstantaneousAccelerationFriction::InstantaneousAccelerationFriction(double coefficient, double waveSpeed, double dx,
                                                                     double dt, double area, double gravity, int points)
    : UnsteadyFriction(points),
      coefficient_(coefficient),
      waveSpeed_(waveSpeed),
      dx_(dx),
      dt_(dt),
      area_(area),
      gravity_(gravity),
      points_(points) {}

void InstantaneousAccelerationFriction::update(const double* flowNew, const double* flowOld) {
  const double scale = coefficient_ * dx_ / (gravity_ * area_);  // k Δx / (g A): flows to velocities
  const double perStep = 1.0 / dt_, convective = waveSpeed_ / dx_;
  double* loss = headLoss_.data();
  auto at = [&](int j, double gradientTimesDx) {
    const double sign = (flowNew[j] > 0.0) - (flowNew[j] < 0.0);
    loss[j] = scale * ((flowNew[j] - flowOld[j]) * perStep + convective * sign * std::abs(gradientTimesDx));
  };
  // Central differences inside, one-sided at the two ends (no index branch in the loop).
  at(0, flowNew[1] - flowNew[0]);
  for (int j = 1; j + 1 < points_; ++j) at(j, 0.5 * (flowNew[j + 1] - flowNew[j - 1]));
  at(points_ - 1, flowNew[points_ - 1] - flowNew[points_ - 2]);
}

std::string InstantaneousAccelerationFriction::describe() const {
  std::ostringstream out;
  out << "instantaneous acceleration (Brunone, Vitkovsky sign), k = " << coefficient_;
  return out.str();
}

double vardyShearDecayCoefficient(double reynolds) {
  if (reynolds < kLaminarReynoldsLimit) return 0.00476;
  return 7.41 / std::pow(reynolds, std::log10(14.3 / std::pow(reynolds, 0.05)));
}

double brunoneCoefficient(double reynolds) { return std::sqrt(vardyShearDecayCoefficient(reynolds)) / 2.0; }

}  // namespace surge
