// A grid's values kept past the next step: Simulation::pipeHeads and PipeSegment::heads are views
// of the segment's current level, which the next step overwrites.
#pragma once

#include <span>
#include <vector>

namespace surge::testing {

inline std::vector<double> copyOf(std::span<const double> values) { return {values.begin(), values.end()}; }

}  // namespace surge::testing
