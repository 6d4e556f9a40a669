// Method-of-characteristics segment at Courant number Cr = cΔt/Δx ≤ 1 with its true wave speed: the
// feet R (C+) and S (C−) of the characteristics through grid point i lie Cr·Δx upstream and downstream
// of it and take linearly interpolated values (space-line interpolation, Wylie & Streeter;
// docs/theory.md §4). First order in Δx, numerically diffusive (coefficient ≈ c Δx (1 − Cr)/2),
// exact at Cr = 1. Steady friction acts semi-implicitly along each characteristic of length cΔt:
//   C+: H_P = (H_R + B Q_R) − (B + F_R) Q_P      C−: H_P = (H_S − B Q_S) + (B + F_S) Q_P
// with F the friction impedance per cΔt (the steady policies are built with Δx = cΔt). Unsteady
// friction is not supported here: its history state lives at grid points (docs/friction.md).
// Symbols: H head (m), Q flow (m³/s), B = c/(gA) (s/m²), Cr (-).
#pragma once

#include <vector>

#include "friction/steady_friction.hpp"
#include "segment/pipe_segment.hpp"
#include "surge/end_relation.hpp"

namespace surge {

struct MocInterpolatingParameters {
  int reaches = 1;
  double impedance = 0.0;  // B, s/m²
  double courant = 1.0;    // Cr = cΔt/Δx, 0 < Cr ≤ 1
  SteadyFriction steadyFriction;  // per characteristic length cΔt
};

class MocInterpolatingSegment final : public PipeSegment {
 public:
  MocInterpolatingSegment(const MocInterpolatingParameters& parameters, double startHead, double endHead, double flow);

  EndRelation startRelation() const override;
  EndRelation endRelation() const override;
  void advance(const EndState& start, const EndState& end) override;

  std::span<const double> heads() const override { return head_; }
  std::span<const double> flows() const override { return flow_; }
  const UnsteadyFriction* unsteadyFriction() const override { return nullptr; }

 private:
  // Value at the foot of a characteristic that leaves grid point `from` towards `towards`.
  double footValue(const std::vector<double>& values, int from, int towards) const {
    return values[from] + parameters_.courant * (values[towards] - values[from]);
  }
  EndRelation relationFromFoot(int endPoint, int neighbour, double sign) const;

  MocInterpolatingParameters parameters_;
  std::vector<double> head_, flow_, nextHead_, nextFlow_;
  std::vector<double> frictionImpedance_;  // quasi-steady only: F at each point of the old level
};

}  // namespace surge
