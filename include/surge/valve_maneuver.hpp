// Valve opening ξ(t) relative to the steady-state opening (ξ = 1 open as at t = 0, ξ = 0 closed).
#pragma once

#include "surge/network_definition.hpp"

namespace surge {

// Seed eq. (21) generalised: power law ξ = 1 − (1 − ξ_f)((t − t_i)/(t_c − t_i))^m on [t_i, t_c];
// linear is m = 1; `instantaneous` closes at t ≥ t_c; `table` interpolates linearly and holds its
// end values outside the table.
double valveOpening(const ManeuverDefinition& maneuver, double time);

// Piecewise-linear interpolation in a table of (t, value) points with increasing t, holding the
// first and last values outside it (maneuver tables, reservoir head tables). Empty table: 0.
double interpolateTable(const std::vector<std::pair<double, double>>& points, double time);

}  // namespace surge
