// Junction with a pressure-dependent outflow (an emitter, EPANET's word): besides the constant demand
// d, an orifice to atmosphere at the node's elevation z passes k √(H − z) while H > z, nothing else.
// With H = C_i − B_i Q_i, S = Σ 1/B_i and the head without emitter H* = (Σ C_i/B_i − d) / S, the
// pressure head h = H − z solves S h + k √h = S (H* − z) = S P: a quadratic in s = √h,
// s² + (k/S) s − P = 0, whose root s = 2P / (k/S + √((k/S)² + 4P)) has no cancellation. P ≤ 0: no
// outflow and H = H*.
#pragma once

#include <cmath>

#include "node/junction.hpp"

namespace surge {

struct EmitterJunctionNode {
  int node = 0;
  double demand = 0.0;     // m³/s leaving the network here at any head
  double coefficient = 0.0;  // k, m^2.5/s
  double elevation = 0.0;  // z, m
  int firstEnd = 0;
  int endCount = 0;
};

inline double solveEmitterJunction(const EmitterJunctionNode& junction, const int* ends, const EndRelation* relations,
                                   EndState* states) {
  const EndRelationSums sums = sumEndRelations(ends, junction.firstEnd, junction.endCount, relations);
  const double admittance = sums.admittance;
  const double pressure = (sums.weightedHead - junction.demand) / admittance - junction.elevation;  // P, m
  double head = pressure + junction.elevation;
  if (pressure > 0.0) {
    const double ratio = junction.coefficient / admittance;  // k/S, m^0.5
    const double root = 2.0 * pressure / (ratio + std::sqrt(ratio * ratio + 4.0 * pressure));
    head = junction.elevation + root * root;
  }
  setEndStates(head, ends, junction.firstEnd, junction.endCount, relations, states);
  return head;
}

}  // namespace surge
