// A fast pass over a pipe's values for the failure check (simulation.cpp): whether all are finite and
// the largest magnitude. The check runs on every pipe every few steps, so it must cost far less than
// the step itself; the detailed diagnosis runs only once something is wrong.
#pragma once

#include <cstddef>

namespace surge {

struct ScanResult {
  bool finite = true;      // no NaN and no ±∞
  double largest = 0.0;    // max |value| (meaningful when finite)
};

ScanResult scanValues(const double* values, std::size_t count);

}  // namespace surge
