// Method-of-characteristics segment at Courant number 1 (docs/theory.md §MOC).
// Symbols: H head (m), Q flow (m³/s), B = c/(gA) characteristic impedance (s/m²). Friction enters each
// characteristic from its foot point: the steady part semi-implicitly as an added impedance F(Q_foot)
// (unconditionally stable, exact discrete steady state), the unsteady part explicitly as a head
// loss Δx·J_u at the foot, from the friction model's state at the old level:
//   C+: H_P = (H_A + B Q_A − Δx J_u,A) − (B + F_A) Q_P      C−: H_P = (H_B − B Q_B + Δx J_u,B) + (B + F_B) Q_P
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "friction/steady_friction.hpp"
#include "friction/unsteady_friction.hpp"
#include "segment/moc_interior_kernel.hpp"
#include "segment/pipe_segment.hpp"
#include "surge/end_relation.hpp"
#include "util/cache_aligned_array.hpp"

namespace surge {

// Where a MOC segment's time levels lie in its block (heads, flows, new heads, new flows:
// MocSegment::levels_), in doubles: `stride` from one row to the next, `firstRow` from the block's
// start (a cache line) to row 0. From kPackedRowsBelowPoints points on: the points plus seven rounded
// up to whole cache lines, row 0 seven doubles in (each row's point 1 then starts a line), and one
// line more at a time until no two rows are within 512 bytes of each other modulo 4 KB; shorter
// rows are packed from the block's start, the points rounded up to an even count (moc_segment.cpp
// says why). The kernel's
// loads of the old level run a block or two ahead of its stores to the new one, and a load whose
// address matches a recent store's in its low 12 bits waits for it (4K aliasing). As four
// std::vectors wherever the heap put them, a pipe of 509 reaches took 0.58 ns a node-step with
// steady friction, against 0.45 at 761 (docs/performance.md §A third machine).
struct MocTimeLevelLayout {
  std::size_t stride, firstRow;
};
MocTimeLevelLayout mocTimeLevelLayout(std::size_t points);
inline constexpr std::size_t kPackedRowsBelowPoints = 128;
// A segment that keeps one level (MocSegment::inPlace_): two rows, heads and flows, each room for
// the points at two places kMocInPlaceShift apart. From kPackedRowsBelowPoints points on, point 1 of
// both places on a cache line and the rows at least 1 KB apart modulo 4 KB; shorter rows packed.
MocTimeLevelLayout mocInPlaceLevelLayout(std::size_t points);
inline constexpr std::size_t kOneLevelFromPoints = 2 * kMocInPlaceShift;

struct MocSegmentParameters {
  int reaches = 1;
  double impedance = 0.0;  // B, s/m²
  SteadyFriction steadyFriction;
  // Whether a step may go in stretches (MocSegment::inStretches_). Off, every step is one pass of
  // each stage over the whole pipe: the same bits, for the tests and benchmarks that compare the two.
  bool stretches = true;
  // Whether a pipe that qualifies keeps one time level, updated in place (MocSegment::inPlace_). Off,
  // two levels: the same bits, for the tests and benchmarks that compare the two.
  bool inPlace = true;
};

class MocSegment final : public PipeSegment {
 public:
  // `unsteadyFriction` may be null (no unsteady effect, no state); it must have reaches + 1 points.
  MocSegment(const MocSegmentParameters& parameters, std::unique_ptr<UnsteadyFriction> unsteadyFriction,
             double startHead, double endHead, double flow);

  // Relations at the new time level from the characteristics arriving at each end.
  EndRelation startRelation() const override;
  EndRelation endRelation() const override;
  // Interior points from the old level into the new buffer, the ends from the node solution, the
  // friction state from the change of flow; then the new level becomes current.
  void advance(const EndState& start, const EndState& end) override;
  // The envelope update inside the interior kernel, while the pipe is in registers and L1, instead of
  // a pass of its own over the heads (a pass cost 18 % of the reference run; inside the kernel at
  // every step about a quarter of the kernel, docs/performance.md). The interior points' extremes
  // are updated every other step, with the old level's heads and the new ones (two loads, two
  // max, two min and two stores per point for two steps); the ends at every step.
  bool trackEnvelope(double* highest, double* lowest) override {
    highest_ = highest, lowest_ = lowest;
    envelopeOwed_ = false;
    chooseInteriorKernel();
    return true;
  }
  // Folds in the current level's interior heads when the last step left them out.
  void settleEnvelope() override;
  int envelopeVectorStart() const override { return 1; }  // the interior kernel's, points 1 … n − 1
  // Whether the steps go in stretches (inStretches_ below), for the test that compares the two.
  bool stepsInStretches() const { return inStretches_; }
  // Whether the segment keeps one time level (inPlace_ below), for the tests that compare the two.
  bool keepsOneLevel() const { return inPlace_; }

  std::span<const double> heads() const override { return {head_, points_}; }
  std::span<const double> flows() const override { return {flow_, points_}; }
  const UnsteadyFriction* unsteadyFriction() const override { return unsteadyFriction_.get(); }

 private:
  // The interior kernel for this pipe's friction and envelope, on the widest instruction set.
  void chooseInteriorKernel();
  // The lookup, the interior and the convolution's update a stretch of points at a time (below).
  void advanceInStretches(MocInteriorKernel interior, double quadratic, double linear, const double* F);
  // Quasi-steady friction: F at points [begin, end) from the old level's flows; otherwise nothing.
  void frictionImpedanceOf(int begin, int end);
  double unsteadyLossAt(int point) const {
    return unsteadyFriction_ ? unsteadyFriction_->headLoss()[point] : 0.0;
  }

  MocSegmentParameters parameters_;
  std::unique_ptr<UnsteadyFriction> unsteadyFriction_;
  // The two time levels, four rows of one cache-aligned block (mocTimeLevelLayout), each row's
  // point 1 (where the kernel's vector stores start) on a cache line; a step swaps the pointers.
  // Or, with inPlace_, one level in two rows (mocInPlaceLevelLayout), which a step moves between
  // the rows' two places: a pipe of kOneLevelFromPoints points or more with steady friction alone.
  // The kernel then reads and writes two rows instead of four: with the envelope, the rig's six
  // arrays of 36 KB become four of 24 KB, inside a 32 KB L1 (docs/performance.md §A third machine).
  std::size_t points_;
  CacheAlignedArray levels_;
  double* head_;
  double* flow_;
  double* nextHead_;  // where the step writes the new level: the other rows, or the level's other place
  double* nextFlow_;
  bool inPlace_ = false;
  double* upperHead_ = nullptr;  // inPlace_: where the heads row's upper place starts
  std::vector<double> frictionImpedance_;  // quasi-steady only: F at each point of the old level
  double* highest_ = nullptr;  // trackEnvelope: the running extremes of the heads, or null
  double* lowest_ = nullptr;
  MocInteriorKernel interior_ = nullptr;               // the next step's, without the envelope
  MocInteriorKernel interiorWithEnvelope_ = nullptr;   // folding in two levels, when tracked
  MocInteriorKernel otherSweep_ = nullptr;             // inPlace_: the same two sweeping the other way,
  MocInteriorKernel otherSweepWithEnvelope_ = nullptr;  // which each step swaps with the two above
  bool envelopeOwed_ = false;  // the current level's interior heads are not in the extremes yet
  // A step in stretches of kStretchPoints points: each stretch's quasi-steady lookup, its interior,
  // and the convolution's update of the points behind it, while their flows are still in L1; every
  // other step from the last stretch to the first, so that it starts on what the step before ended
  // on (docs/performance.md §Kernels). For a pipe longer than one stretch with convolution friction
  // or quasi-steady λ; a shorter one is one stretch anyway, and without either the interior is the
  // only pass over the pipe.
  bool inStretches_ = false;
  bool backward_ = false;
  ConvolutionFriction* convolution_ = nullptr;  // the unsteady friction when it is a convolution
  // 256 points: a stretch's history (10 terms: 20 KB) and the six arrays of its interior (12 KB)
  // fit in a 48 KB L1 together; 128 and 512 were no faster on the rig's pipe. (Vardy–Brown's 20
  // terms make 40 KB of history a stretch, which does not fit beside the rest; it still gained 13 %
  // at 761 reaches, against 8 % for 10 terms.) A multiple of 16, so that the kernel pairs the
  // points as it does on the whole pipe.
  static constexpr int kStretchPoints = 256;
};

}  // namespace surge
