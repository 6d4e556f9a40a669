// Reservoir: fixed head; each connected end takes the flow its relation gives at that head.
#pragma once

#include "node/junction.hpp"

namespace surge {

struct ReservoirNode {
  int node = 0;
  double head = 0.0;  // m
  int firstEnd = 0;   // into the flat list of connected pipe ends
  int endCount = 0;
};

inline double solveReservoir(const ReservoirNode& reservoir, const int* ends, const EndRelation* relations,
                             EndState* states) {
  setEndStates(reservoir.head, ends, reservoir.firstEnd, reservoir.endCount, relations, states);
  return reservoir.head;
}

}  // namespace surge
