// Corrected-SPH (CSPM) segment: fixed particles x_i = iΔx, i = 0..N, end particles on the nodes
// (docs/sph.md). Same interface as MocSegment so that any node couples to it.
// Symbols: H head (m), Q flow (m³/s), B = c/(gA) (s/m²), Cr = cΔt/Δx, h = ψΔx, D the CSPM gradient.
//   ∂H/∂t = −(c²/(gA)) DQ
//   ∂Q/∂t = −gA DH + A·Π(U) − gA (F(Q)Q + Δx J_u)/Δx
// Π is Monaghan's artificial viscosity on approaching pairs (seed eqs. 15–16); the steady friction
// F(Q)Q (per reach Δx, as in MOC) is semi-implicit: Q_new (1 + gAΔt F(Q_old)/Δx) = Q_old + Δt·rest,
// which is unconditionally stable for the friction term (it only shrinks Q towards 0) and keeps the
// discrete steady state exact (the CSPM gradient of a linear H is exact). The unsteady part Δx·J_u is
// explicit from the friction object's old level, like MOC.
// Ends: MOC-type characteristic relations from the foot at cΔt inside the pipe (docs/sph.md §Ends).
#pragma once

#include <memory>
#include <vector>

#include "friction/steady_friction.hpp"
#include "friction/unsteady_friction.hpp"
#include "segment/pipe_segment.hpp"
#include "segment/sph_kernel.hpp"
#include "segment/sph_momentum_interior.hpp"
#include "surge/end_relation.hpp"
#include "surge/sph_settings.hpp"

namespace surge {

struct SphSegmentParameters {
  int reaches = 1;         // N: particles 0..N, N + 1 of them
  double dx = 0.0;         // Δx = L / N, m
  double dt = 0.0;         // Δt, s; Courant cΔt/Δx must be in (0, 1]
  double waveSpeed = 0.0;  // c, m/s
  double area = 0.0;       // A, m²
  double gravity = 0.0;    // g, m/s²
  double impedance = 0.0;  // B = c/(gA), s/m² (checked against the three above)
  SteadyFriction steadyFriction;  // F per reach of length Δx, as for MOC
  SphSettings settings;
  // Whether a symplectic-Euler step may go in stretches (SphSegment::inStretches_). Off, every step
  // is one pass of each stage over the whole pipe: the same bits, for the tests and benchmarks that
  // compare the two.
  bool stretches = true;
};

class SphSegment final : public PipeSegment {
 public:
  // `unsteadyFriction` may be null; it must have reaches + 1 points. Throws std::invalid_argument on
  // inconsistent parameters, Cr outside (0, 1], or settings outside the stable range unless forced.
  SphSegment(const SphSegmentParameters& parameters, std::unique_ptr<UnsteadyFriction> unsteadyFriction,
             double startHead, double endHead, double flow);

  // Relations at the new time level from the characteristics arriving at each end.
  EndRelation startRelation() const override;
  EndRelation endRelation() const override;
  // Interior particles over one step with the chosen integrator, the end particles from the node
  // solution, the friction state from the change of flow; then the new level becomes current.
  void advance(const EndState& start, const EndState& end) override;
  // Pre-smoothing (seed §6): replace the interior flows by their CSPM function estimate (eq. 13).
  void smoothFlow() override;
  // The envelope inside the step, as MocSegment keeps it: every other step folds in the old level's
  // heads and the new ones, the interior inside the last continuity stage while the new heads are
  // in registers, instead of the recorder's pass over the heads at every step (docs/performance.md).
  bool trackEnvelope(double* highest, double* lowest) override {
    highest_ = highest, lowest_ = lowest;
    envelopeOwed_ = false;
    return true;
  }
  // Folds in the current level's heads when the last step left them out.
  void settleEnvelope() override;
  // The fused interior loop's first particle, K; with a wider stencil every particle is folded after
  // the step, from particle 0.
  int envelopeVectorStart() const override;

  std::span<const double> heads() const override { return head_; }
  std::span<const double> flows() const override { return flow_; }
  const UnsteadyFriction* unsteadyFriction() const override { return unsteadyFriction_.get(); }
  double courant() const { return courant_; }
  // Whether the steps go in stretches (inStretches_ below), for the test that compares the two.
  bool stepsInStretches() const { return inStretches_; }
  const CorrectedSphStencils& stencils() const { return stencils_; }

 private:
  // One explicit stage for the flow: Q_out = a·Q_base + b·(Q_s + Δt·R(H_s, Q_s)) / (1 + κF(Q_s)).
  template <class Steady, bool kUnsteady>
  void momentumStage(const Steady& steady, const double* H, const double* Q, const double* base, double a,
                     double b, double* out) const;
  // One explicit stage for the head: H_out = a·H_base + b·(H_s − Δt (c²/(gA)) DQ). With `highest`
  // (the step's last stage, when it folds the envelope) the interior loop folds H_base, the old
  // level, and then H_out into the extremes, where foldsInsideContinuity().
  void continuityStage(const double* Hs, const double* Q, const double* base, double a, double b, double* out,
                       double* highest = nullptr, double* lowest = nullptr) const;
  // The step with the chosen integrator; `highest` as for continuityStage, for its last stage.
  template <class Steady, bool kUnsteady>
  void step(const Steady& steady, const EndState& start, const EndState& end, double* highest, double* lowest);
  // A symplectic-Euler step a stretch of particles at a time (below); the end flows are the node's.
  template <class Steady, bool kUnsteady>
  void symplecticEulerInStretches(const Steady& steady, double startFlow, double endFlow, double* highest,
                                  double* lowest);
  // A whole-step (plain) stage on particles first..last only, K = 2: the momentum with `steady` as
  // the stage's friction (PointImpedance for quasi-steady λ), and the continuity.
  template <class Steady, bool kUnsteady>
  void momentumParticles(const Steady& steady, int first, int last, const double* H, const double* Q,
                         double* out) const;
  void continuityParticles(int first, int last, const double* Hs, const double* Q, double* out, double* highest,
                           double* lowest) const;
  // Whether the last continuity stage folds the interior particles K … n − K into the envelope
  // (the default stencil's loop); otherwise advance folds every particle after the step.
  bool foldsInsideContinuity() const;
  // Quasi-steady friction: F at particles [begin, end) of the stage from its flows Q, into stageImpedance_.
  void stageImpedancesOf(const QuasiSteadyFriction& steady, const double* Q, int begin, int end) const;
  double unsteadyLossAt(int point) const {
    return unsteadyFriction_ ? unsteadyFriction_->headLoss()[point] : 0.0;
  }

  SphSegmentParameters parameters_;
  std::unique_ptr<UnsteadyFriction> unsteadyFriction_;
  CorrectedSphStencils stencils_;
  double courant_ = 0.0;
  // Hot-loop coefficients, from the parameters once.
  double headRate_ = 0.0;       // Δt c²/(gA)
  double momentumRate_ = 0.0;   // Δt gA
  double frictionFactor_ = 0.0; // κ = gAΔt/Δx
  double unsteadyRate_ = 0.0;   // Δt gA/Δx
  std::vector<double> viscosityLinear_, viscosityQuadratic_;  // Δt α c v_k, Δt β h v_k/(kΔx A), k = 1..K
  std::vector<double> head_, flow_, nextHead_, nextFlow_;
  std::vector<double> stageHead_, stageFlow_, stage2Head_, stage2Flow_;  // SSP-RK3 only
  mutable std::vector<double> stageImpedance_;  // quasi-steady friction only: F at every particle, per stage
  // The interior momentum loop (K = 2) of a whole-step stage and of a blended one.
  SphMomentumInterior plainInterior_ = nullptr, blendedInterior_ = nullptr;
  SphMomentumCoefficients interiorCoefficients_;  // K = 2 only
  // A symplectic-Euler step in stretches of kStretchPoints particles: each stretch's quasi-steady
  // lookup, its momentum, the continuity of the particles whose new neighbour flows are all known
  // (two behind, K = 2), and the convolution's update of its points, while their flows are still
  // in L1; every other step from the last stretch to the first, so that it starts on what the step
  // before ended on (docs/performance.md §Kernels). For a pipe longer than one stretch at the
  // default stencil with convolution friction, whose history keeps the pipe from fitting in L1.
  // (Unlike MocSegment, not for quasi-steady λ alone: on the rig's 761 reaches its 30 KB fit in L1
  // anyway and the stretches were 5–8 % slower; at 10 000 reaches 5–9 % faster.)
  bool inStretches_ = false;
  bool backward_ = false;
  ConvolutionFriction* convolution_ = nullptr;  // the unsteady friction when it is a convolution
  static constexpr int kStretchPoints = 256;
  double* highest_ = nullptr;  // trackEnvelope: the running extremes of the heads, or null
  double* lowest_ = nullptr;
  bool envelopeOwed_ = false;  // the current level's heads are not in the extremes yet
};

}  // namespace surge
