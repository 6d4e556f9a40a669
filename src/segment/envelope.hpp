// The running envelope of a pipe's heads: the extremes of every step (docs/cli.md, results.h5).
#pragma once

namespace surge {

// highest[i] = max(highest[i], heads[i]) and lowest[i] likewise for i < points, as `h > x ? h : x`
// (the comparison every envelope update uses, so that updates in any grouping give the same bits).
// The arrays must not overlap.
void updateEnvelope(int points, const double* heads, double* highest, double* lowest);

}  // namespace surge
