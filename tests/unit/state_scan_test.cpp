// The failure check's fast pass over a pipe's values (simulation/state_scan.hpp): whether all are
// finite and the largest magnitude, for every count through the scan's blocks of 16 values and its
// single tail values, with the bad value or the largest at every position.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "simulation/state_scan.hpp"

namespace surge {
namespace {

// Counts through two blocks of 16 and every tail of 0 to 15 single values, and the rig's pipe.
std::vector<std::size_t> counts() {
  std::vector<std::size_t> result;
  for (std::size_t n = 0; n <= 40; ++n) result.push_back(n);
  result.push_back(762);
  result.push_back(1524);
  return result;
}

std::vector<double> ordinaryValues(std::size_t count) {
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = (i % 3 == 0 ? -1.0 : 1.0) * (1.0 + 0.001 * static_cast<double>(i % 7));
  return values;
}

TEST(StateScan, FindsTheLargestMagnitudeAtEveryPosition) {
  for (const std::size_t count : counts()) {
    EXPECT_EQ(scanValues(nullptr, 0).largest, 0.0);
    for (std::size_t at = 0; at < count; ++at) {
      std::vector<double> values = ordinaryValues(count);
      values[at] = at % 2 == 0 ? -50.0 : 50.0;
      const ScanResult scan = scanValues(values.data(), count);
      EXPECT_TRUE(scan.finite) << count << " values";
      EXPECT_EQ(scan.largest, 50.0) << count << " values, the largest at " << at;
    }
  }
}

TEST(StateScan, FindsANonFiniteValueAtEveryPosition) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const std::size_t count : counts()) {
    EXPECT_TRUE(scanValues(ordinaryValues(count).data(), count).finite) << count << " values";
    for (std::size_t at = 0; at < count; ++at) {
      for (const double value : bad) {
        std::vector<double> values = ordinaryValues(count);
        values[at] = value;
        EXPECT_FALSE(scanValues(values.data(), count).finite) << count << " values, " << value << " at " << at;
      }
    }
  }
}

}  // namespace
}  // namespace surge
