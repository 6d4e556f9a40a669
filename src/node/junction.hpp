// Junction: one common head; the flows into it sum to the demand. With H = C_i − B_i Q_i this is
// closed form: H = (Σ C_i/B_i − demand) / Σ 1/B_i.
#pragma once

#include "surge/end_relation.hpp"

namespace surge {

struct JunctionNode {
  int node = 0;
  double demand = 0.0;  // m³/s leaving the network here
  int firstEnd = 0;
  int endCount = 0;
};

// Σ C_i/B_i and Σ 1/B_i over a node's ends: the head of a node where they meet with net outflow q is
// (Σ C_i/B_i − q) / Σ 1/B_i.
struct EndRelationSums {
  double weightedHead = 0.0;  // Σ C_i/B_i, m³/s
  double admittance = 0.0;    // Σ 1/B_i, m²/s
};
inline EndRelationSums sumEndRelations(const int* ends, int firstEnd, int endCount, const EndRelation* relations) {
  EndRelationSums sums;
  for (int k = 0; k < endCount; ++k) {
    const EndRelation& r = relations[ends[firstEnd + k]];
    sums.weightedHead += r.C / r.B;
    sums.admittance += 1.0 / r.B;
  }
  return sums;
}
// Every end of a node at `head`, with the inflow its relation gives there. Every node solve leaves
// each of its ends at the head it returns for the node (an inline valve: its upstream side), and the
// recorder stores each pipe end's head series as its node's head for that reason (recorder.hpp); a
// node with a loss between its ends would need its ends' heads recorded apart.
inline void setEndStates(double head, const int* ends, int firstEnd, int endCount, const EndRelation* relations,
                         EndState* states) {
  for (int k = 0; k < endCount; ++k) {
    const int e = ends[firstEnd + k];
    states[e] = {head, (relations[e].C - head) / relations[e].B};
  }
}

inline double solveJunction(const JunctionNode& junction, const int* ends, const EndRelation* relations,
                            EndState* states) {
  const EndRelationSums sums = sumEndRelations(ends, junction.firstEnd, junction.endCount, relations);
  const double head = (sums.weightedHead - junction.demand) / sums.admittance;
  setEndStates(head, ends, junction.firstEnd, junction.endCount, relations, states);
  return head;
}

}  // namespace surge
