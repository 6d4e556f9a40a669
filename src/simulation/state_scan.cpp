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

}  // namespace

// x·0 is 0 for every finite x and NaN for NaN and ±∞, so the lane sums of x·0 are 0 exactly when all
// values are finite; |x| and the select-max are exact, so the result does not depend on the lane order.
SURGE_HOT_LOOP ScanResult scanValues(const double* __restrict values, std::size_t count) {
  Lanes largest = {0.0, 0.0, 0.0, 0.0}, poison = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    Lanes value;
    std::memcpy(&value, values + i, sizeof value);
    const Lanes magnitude = value < 0.0 ? -value : value;
    largest = magnitude > largest ? magnitude : largest;
    poison += value * 0.0;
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
