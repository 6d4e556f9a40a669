// Valve maneuver laws and the time tables they (and reservoir heads) interpolate.
#include <algorithm>
#include <cmath>

#include "surge/valve_maneuver.hpp"

namespace surge {

double valveOpening(const ManeuverDefinition& maneuver, double time) {
  using Kind = ManeuverDefinition::Kind;
  switch (maneuver.kind) {
    case Kind::none: return 1.0;
    case Kind::instantaneous: return time >= maneuver.startTime ? 0.0 : 1.0;
    case Kind::linear:
    case Kind::power: {
      if (time <= maneuver.startTime) return 1.0;
      if (time >= maneuver.endTime) return maneuver.finalOpening;
      const double fraction = (time - maneuver.startTime) / (maneuver.endTime - maneuver.startTime);
      const double exponent = maneuver.kind == Kind::linear ? 1.0 : maneuver.exponent;
      return 1.0 - (1.0 - maneuver.finalOpening) * std::pow(fraction, exponent);
    }
    case Kind::table: return maneuver.points.empty() ? 1.0 : interpolateTable(maneuver.points, time);
  }
  return 1.0;
}

double interpolateTable(const std::vector<std::pair<double, double>>& points, double time) {
  if (points.empty()) return 0.0;
  if (time <= points.front().first) return points.front().second;
  if (time >= points.back().first) return points.back().second;
  const auto after = std::upper_bound(points.begin(), points.end(), time,
                                      [](double t, const auto& point) { return t < point.first; });
  const auto before = after - 1;
  const double fraction = (time - before->first) / (after->first - before->first);
  return before->second + fraction * (after->second - before->second);
}

}  // namespace surge
