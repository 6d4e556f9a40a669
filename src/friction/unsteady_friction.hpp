// The unsteady part of wall friction, per pipe, as a head loss per reach Δx·J_u at every grid point
// of the current time level (physics.md §3). Segments read headLoss() inside their kernels and call
// update() once per step with the new and old flows; a pipe without unsteady friction has no object
// and so no state at all.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "surge/network_definition.hpp"
#include "surge/weighting.hpp"
#include "util/cache_aligned_array.hpp"
#include "util/instruction_set.hpp"

namespace surge {


class UnsteadyFriction {
 public:
  virtual ~UnsteadyFriction() = default;
  // New level from the flows at the new and the old level (one call per pipe per step).
  virtual void update(const double* flowNew, const double* flowOld) = 0;
  // Δx·J_u (m) at each grid point, current level.
  const double* headLoss() const { return headLoss_.data(); }
  // Doubles of state held besides headLoss (for "only the effects the scene calls for" tests), padding
  // included.
  virtual std::size_t stateSize() const = 0;
  virtual std::string describe() const = 0;

 protected:
  explicit UnsteadyFriction(int points) : headLoss_(points, 0.0) {}
  std::vector<double> headLoss_;
};

// Exponential-sum convolution (Zielke, Vardy–Brown, the seed's two terms): y_k ← a_k y_k + b_k ΔQ per
// term and grid point, J_u ∝ Σ y_k, kept as z_k = y_k / b_k (z_k ← a_k z_k + ΔQ, Σ y_k = Σ b_k z_k).
// O(terms) per point per step. Each term's row starts a 64-byte cache line (its stride is
// convolutionRowStride), so that the update's vector loads and stores never straddle two lines:
// 8 % faster on the rig's 761 reaches, 12 % with the history in L1 (docs/performance.md §Kernels).
// Doubles from one term's row of convolution history to the next: the points rounded up to an odd
// number of 64-byte cache lines. The rows then start at distinct offsets modulo 4 KB (up to 64 terms),
// so the loads of one term never wait on the stores to another whose addresses only look alike in
// their low 12 bits (4K aliasing). With whole lines alone, the rig's 762 points took 768 doubles
// (6 KB) and every other row met: on an AMD EPYC of the Zen 3 family Vardy–Brown's 20 terms went
// 6.6 → 4.55 ns a node-step with the odd count (docs/performance.md §Kernels).
std::size_t convolutionRowStride(std::size_t points);

class ConvolutionFriction final : public UnsteadyFriction {
 public:
  // lossPerFlow = Δx · 16 ν / (g d² A): head loss per reach per unit Σ y (y in m³/s). `instructionSet`
  // picks the update's version, as for the MOC kernel (one not available here: the widest below it).
  ConvolutionFriction(const ExponentialSum& weighting, ConvolutionUpdate form, double dimensionlessStep, int points,
                      double lossPerFlow, InstructionSet instructionSet = selectedInstructionSet());
  void update(const double* flowNew, const double* flowOld) override;
  std::size_t stateSize() const override { return state_.size(); }
  std::string describe() const override;
  int terms() const { return terms_; }

  // The update of points [begin, end) only, last to first if `backward`: for a segment that updates
  // its friction a stretch of points at a time, while the stretch's flows are in L1 (MocSegment).
  void updatePoints(int begin, int end, const double* flowNew, const double* flowOld, bool backward);

  // One version of the update (terms, points, the state's row stride, a_k, b_k, new flows, old flows, z, loss, scale,
  // whether the points go last to first).
  using UpdateFunction = void (*)(int, int, std::size_t, const double*, const double*, const double*, const double*,
                                  double*, double*, double, bool);

 private:
  std::string name_;
  ConvolutionUpdate form_;
  UpdateFunction update_;  // chosen once, not per step
  int terms_, points_;
  double lossPerFlow_;
  std::vector<double> decay_, gain_;  // a_k, b_k
  std::size_t stride_;                // doubles from one term's row of state to the next's
  CacheAlignedArray state_;           // z_k, [term][point], each row from a cache line
  // Every other update goes through the points last to first: the history it starts on is the
  // history the update before ended on, still in L1 when the pipe's is larger (the rig's 61 KB:
  // 4 % faster a node-step, docs/performance.md §Kernels). Each point's update is its own, so the
  // direction changes no bit.
  bool reversed_ = false;
};

// Instantaneous-acceleration model (Brunone, Vítkovský sign-corrected):
// Δx J_u = (k Δx / g)(∂U/∂t + c sign(U) |∂U/∂x|), evaluated from the last two levels.
class InstantaneousAccelerationFriction final : public UnsteadyFriction {
 public:
  InstantaneousAccelerationFriction(double coefficient, double waveSpeed, double dx, double dt, double area,
                                    double gravity, int points);
  void update(const double* flowNew, const double* flowOld) override;
  std::size_t stateSize() const override { return 0; }
  std::string describe() const override;
  double coefficient() const { return coefficient_; }

 private:
  double coefficient_, waveSpeed_, dx_, dt_, area_, gravity_;
  int points_;
};

// Vardy's shear-decay coefficient C* and the Brunone k = √C*/2 (laminar C* = 0.00476).
double vardyShearDecayCoefficient(double reynolds);
double brunoneCoefficient(double reynolds);

}  // namespace surge
