// Inline valve between two pipes: the end valve's law (seed eq. 20) across the valve,
// Q = ξ Q0 √(ΔH / ΔH0) with ΔH = H_up − H_down, written for either flow direction as
// ΔH = Q|Q| / (ξ² k²), k² = Q0² / ΔH0 (= 1/R for a loss coefficient, R = K / (2 g A²)).
// The upstream pipe's relation gives H_up = C_u − B_u Q, the downstream one H_down = C_d + B_d Q
// (its inflow into the node is −Q), so with D = C_u − C_d and B = B_u + B_d the flow solves
// Q|Q| + k²ξ² B Q − k²ξ² D = 0: one root, of the sign of D, in closed form. Closed (ξ = 0): Q = 0 and
// each side is a dead end.
#pragma once

#include <cmath>

#include "surge/end_relation.hpp"
#include "surge/network_definition.hpp"

namespace surge {

struct InlineValveNode {
  int node = 0;
  int upstreamEnd = 0, downstreamEnd = 0;  // end indices of the two pipes at the valve
  double conductanceSquared = 0.0;         // k² = Q0² / ΔH0 at ξ = 1, m⁵/s²
  const ManeuverDefinition* maneuver = nullptr;
};

inline double solveInlineValve(const InlineValveNode& valve, double opening, const EndRelation* relations,
                               EndState* states) {
  const EndRelation& up = relations[valve.upstreamEnd];
  const EndRelation& down = relations[valve.downstreamEnd];
  const double drive = up.C - down.C;  // D, m: the head difference at zero flow
  double flow = 0.0;
  if (opening > 0.0) {
    // Root Q = 2k²D / (k²B + √(k⁴B² + 4k²|D|)): no difference of close numbers for any D or k.
    const double k2 = opening * opening * valve.conductanceSquared;
    const double k2B = k2 * (up.B + down.B);
    flow = 2.0 * k2 * drive / (k2B + std::sqrt(k2B * k2B + 4.0 * k2 * std::abs(drive)));
  }
  states[valve.upstreamEnd] = {up.C - up.B * flow, flow};
  states[valve.downstreamEnd] = {down.C + down.B * flow, -flow};
  return states[valve.upstreamEnd].head;
}

}  // namespace surge
