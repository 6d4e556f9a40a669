#include "simulation/state_scan.hpp"

#include <cmath>
#include <cstring>

#include "util/vector_clones.hpp"

namespace surge {
namespace {

// Four doubles in one value of GCC/Clang's vector extension: AVX registers in the AVX2 clone, two SSE
// halves in the baseline one. The auto-vectoriser does not turn a max-reduction into vector code
// without -ffinite-math-only, which this build does not use (a NaN must survive).
typedef double Lanes __attribute__((vector_size(32)));
typedef long long LaneBits __attribute__((vector_size(32)));

}  // namespace

// x·0 is 0 for every finite x and NaN for NaN and ±∞, so the lane sums of x·0 are 0 exactly when all
// values are finite; |x| and the select-max are exact, so the result does not depend on the lane order.
// Four running maxima and sums side by side: each is a chain of dependent operations (4 cycles a
// link). With one chain the scan of the rig's pipe (1 524 values every 32 steps) waited on it: 2.9 %
// of the reference run's samples, 1.1–1.2 % with four and |x| by the sign bit (perf record -e
// cpu-clock over 20 runs).
SURGE_HOT_LOOP ScanResult scanValues(const double* __restrict values, std::size_t count) {
  constexpr int kChains = 4;
  // |x| by clearing the sign bit: one operation where `x < 0 ? −x : x` took three (compare, negate,
  // blend). It differs only for −0, whose magnitude becomes +0, which no maximum started at 0 tells
  // apart. (Written out below: a helper returning Lanes would have the ABI of the default target.)
  constexpr long long kAllButSign = 0x7fffffffffffffffLL;
  Lanes largestOf[kChains] = {}, poisonOf[kChains] = {};
  std::size_t i = 0;
  for (; i + 4 * kChains <= count; i += 4 * kChains) {
    for (int chain = 0; chain < kChains; ++chain) {
      Lanes value;
      std::memcpy(&value, values + i + 4 * chain, sizeof value);
      const Lanes magnitude = reinterpret_cast<Lanes>(reinterpret_cast<LaneBits>(value) & kAllButSign);
      largestOf[chain] = magnitude > largestOf[chain] ? magnitude : largestOf[chain];
      poisonOf[chain] += value * 0.0;
    }
  }
  // The last count % 16 values (at most 15) one by one, below.
  Lanes largest = largestOf[0], poison = poisonOf[0];
  for (int chain = 1; chain < kChains; ++chain) {
    largest = largestOf[chain] > largest ? largestOf[chain] : largest;
    poison += poisonOf[chain];
  }
  ScanResult result;
  double tailPoison = 0.0;
  for (; i < count; ++i) {
    result.largest = std::fabs(values[i]) > result.largest ? std::fabs(values[i]) : result.largest;
    tailPoison += values[i] * 0.0;
  }
  for (int lane = 0; lane < 4; ++lane) {
    result.largest = largest[lane] > result.largest ? largest[lane] : result.largest;
    tailPoison += poison[lane];
  }
  result.finite = tailPoison == 0.0;
  return result;
}

}  // namespace surge
