// The running envelope of a pipe's heads: the extremes of every step (docs/cli.md, results.h5).
#pragma once

namespace surge {

// highest[i] = max(highest[i], heads[i]) and lowest[i] likewise for i < points, as `h > x ? h : x`
// (the comparison every envelope update uses, so that updates in any grouping give the same bits).
// The arrays must not overlap.
void updateEnvelope(int points, const double* heads, double* highest, double* lowest);

// One point's extremes folded with an older head and then a newer one, the same comparisons in the
// same order as two updateEnvelope calls: for the kernels that keep their pipe's envelope two
// levels at a time, every other step (the MOC interior, the SPH continuity), while both heads are
// in registers.
[[gnu::always_inline]] inline void foldTwoLevels(double older, double newer, double& highest, double& lowest) {
  const double high = older > highest ? older : highest;
  const double low = older < lowest ? older : lowest;
  highest = newer > high ? newer : high;
  lowest = newer < low ? newer : low;
}

}  // namespace surge
