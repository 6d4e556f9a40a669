// The initial steady state of a network: heads at nodes and flows in pipes (docs/theory.md §Steady).
#pragma once

#include <vector>

#include "surge/network_definition.hpp"

namespace surge {

struct SteadyState {
  std::vector<double> nodeHead;  // m, same order as NetworkDefinition::nodes (inline valve: upstream side)
  std::vector<double> downstreamHead;  // m, [node]: an inline valve's downstream-side head; = nodeHead elsewhere
  std::vector<double> valveFlow;  // m³/s, [node]: discharge of an end valve, upstream → downstream flow of an
                                  // inline valve, emitter outflow of a junction; 0 elsewhere
  std::vector<double> pipeFlow;  // m³/s, positive from start node to end node
  std::vector<double> pipeStartHead, pipeEndHead;  // m, [pipe]: head at each pipe end (the side it touches)
  int iterations = 0;
  double headResidual = 0.0;  // m, largest pipe energy-equation residual
  double flowResidual = 0.0;  // m³/s, largest node continuity residual
};

// Newton's method on the full system (docs/theory.md §Steady state): per pipe H_start − H_end = h(Q)
// (Darcy–Weisbach with Swamee's λ for pipes with friction, zero loss without); per inline valve, a
// zero-length link between its two side heads with H_up − H_down = R Q|Q| (loss coefficient) or
// Q = Q0 (initial_flow); per head continuity with demands and emitter outflow k √(H − z) (junctions),
// zero (dead ends), Q0 or the orifice outflow (end valves); reservoirs fix the head (its value at
// t = 0). Before Newton, every part of the network whose heads are tied together must contain a
// reservoir. Throws InputError naming the part, or the element with the worst residual when the
// equations are singular or Newton does not converge.
SteadyState solveSteadyState(const NetworkDefinition& network);

}  // namespace surge
