// MOC interior update and end relations.
#include "segment/moc_segment.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "segment/envelope.hpp"

namespace surge {

namespace {

// `rows` rows of at least `doubles` each, whole cache lines long with row 0 seven doubles into the
// block (so each row's point 1 starts a line), one line longer at a time until no two rows are
// within `nearestBytes` of each other modulo 4 KB.
MocTimeLevelLayout wholeLineRows(std::size_t doubles, std::size_t rows, std::size_t nearestBytes) {
  constexpr std::size_t kPage = 4096;
  auto apart = [&](std::size_t stride) {
    for (std::size_t distance = 1; distance < rows; ++distance) {
      const std::size_t offset = distance * stride * sizeof(double) % kPage;
      if (std::min(offset, kPage - offset) < nearestBytes) return false;
    }
    return true;
  };
  std::size_t stride = roundUpToCacheLines(doubles + kDoublesPerCacheLine - 1);
  while (!apart(stride)) stride += kDoublesPerCacheLine;
  return {stride, kDoublesPerCacheLine - 1};
}

}  // namespace

MocTimeLevelLayout mocTimeLevelLayout(std::size_t points) {
  // Short rows side by side, two doubles apart at most (as std::vector's 16-byte grid had them): a
  // large network's pipes of 10–20 reaches stream their state from beyond L2 every step, and rows
  // padded to whole lines plus the aligning shift made the 10 226-pipe grid's stepping 15–25 %
  // slower (docs/performance.md §A third machine). Four such rows span less than 4 KB, and a row
  // is its own length from the next, so they cannot meet modulo 4 KB either.
  if (points < kPackedRowsBelowPoints) return {(points + 1) / 2 * 2, 0};
  return wholeLineRows(points, 4, 512);
}

MocTimeLevelLayout mocInPlaceLevelLayout(std::size_t points) {
  // Two rows (heads, flows), each with room for the level at either of its two places. Short rows
  // packed as mocTimeLevelLayout packs them (an even count); longer ones with point 1 of both places
  // on a line. The kernel's loads run 8–56 points ahead of its stores in the other row too, so long
  // rows keep at least 1 KB apart modulo 4 KB.
  if (points < kPackedRowsBelowPoints) return {(points + kMocInPlaceShift + 1) / 2 * 2, 0};
  return wholeLineRows(points + kMocInPlaceShift, 2, 1024);
}

namespace {

// One level in place of two (mocInteriorKernelInPlace): steady friction alone, and enough points
// that the two rows of points + 24 are at most three quarters of four rows of points.
bool qualifiesForOneLevel(const MocSegmentParameters& parameters, bool unsteady, std::size_t points) {
  return parameters.inPlace && !unsteady && parameters.steadyFriction.kind != SteadyFrictionKind::none &&
         points >= kOneLevelFromPoints;
}

}  // namespace

MocSegment::MocSegment(const MocSegmentParameters& parameters, std::unique_ptr<UnsteadyFriction> unsteadyFriction,
                       double startHead, double endHead, double flow)
    : parameters_(parameters),
      unsteadyFriction_(std::move(unsteadyFriction)),
      points_(static_cast<std::size_t>(parameters.reaches) + 1),
      levels_(0) {  // sized below, once the layout is chosen
  const int n = parameters.reaches;
  convolution_ = dynamic_cast<ConvolutionFriction*>(unsteadyFriction_.get());
  inStretches_ = parameters.stretches && n - 1 > kStretchPoints &&
                 (convolution_ != nullptr || parameters.steadyFriction.kind == SteadyFrictionKind::quasi);
  inPlace_ = qualifiesForOneLevel(parameters, unsteadyFriction_ != nullptr, points_);
  if (inPlace_) {
    // The level starts at the upper place of each row, so the first step sweeps up into the lower.
    const auto [stride, firstRow] = mocInPlaceLevelLayout(points_);
    levels_ = CacheAlignedArray(2 * stride);
    upperHead_ = levels_.data() + firstRow + kMocInPlaceShift;
    head_ = upperHead_, flow_ = upperHead_ + stride;
    nextHead_ = head_ - kMocInPlaceShift, nextFlow_ = flow_ - kMocInPlaceShift;
  } else {
    const auto [stride, firstRow] = mocTimeLevelLayout(points_);
    levels_ = CacheAlignedArray(4 * stride);
    double* const row = levels_.data() + firstRow;
    head_ = row, flow_ = row + stride, nextHead_ = row + 2 * stride, nextFlow_ = row + 3 * stride;
  }
  linearHeadProfile(startHead, endHead, n, head_);
  std::fill(flow_, flow_ + points_, flow);
  if (!inPlace_) {
    std::copy(head_, head_ + points_, nextHead_);
    std::fill(nextFlow_, nextFlow_ + points_, flow);
  }
  if (parameters.steadyFriction.kind == SteadyFrictionKind::quasi) frictionImpedance_.assign(n + 1, 0.0);
  chooseInteriorKernel();
}

EndRelation MocSegment::startRelation() const {
  // C− from point 1: H_0 = C_M + B_M Q_0, and Q_in(start node) = −Q_0.
  const double B = parameters_.impedance;
  const double q = flow_[1];
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {head_[1] - B * q + unsteadyLossAt(1), B + friction};
}

EndRelation MocSegment::endRelation() const {
  // C+ from point N−1: H_N = C_P − B_P Q_N, and Q_in(end node) = Q_N.
  const double B = parameters_.impedance;
  const int n = parameters_.reaches;
  const double q = flow_[n - 1];
  const double friction = parameters_.steadyFriction.visit([q](const auto& steady) { return steady.impedance(q); });
  return {head_[n - 1] + B * q - unsteadyLossAt(n - 1), B + friction};
}

void MocSegment::chooseInteriorKernel() {
  const bool unsteady = unsteadyFriction_ != nullptr, envelope = highest_ != nullptr && lowest_ != nullptr;
  const SteadyFrictionKind kind = parameters_.steadyFriction.kind;
  const InstructionSet set = selectedInstructionSet();
  if (inPlace_) {
    // From the upper place the next step sweeps up the pipe into the lower one, and back down.
    const bool up = head_ == upperHead_;
    const MocSweep next = up ? MocSweep::ascending : MocSweep::descending;
    const MocSweep after = up ? MocSweep::descending : MocSweep::ascending;
    interior_ = mocInteriorKernelInPlace(kind, false, next, set);
    otherSweep_ = mocInteriorKernelInPlace(kind, false, after, set);
    interiorWithEnvelope_ = envelope ? mocInteriorKernelInPlace(kind, true, next, set) : nullptr;
    otherSweepWithEnvelope_ = envelope ? mocInteriorKernelInPlace(kind, true, after, set) : nullptr;
    return;
  }
  interior_ = mocInteriorKernel(kind, unsteady, false, set);
  interiorWithEnvelope_ = envelope ? mocInteriorKernel(kind, unsteady, true, set) : nullptr;
}

void MocSegment::settleEnvelope() {
  if (!envelopeOwed_) return;
  updateEnvelope(parameters_.reaches - 1, head_ + 1, highest_ + 1, lowest_ + 1);  // points 1 … n − 1
  envelopeOwed_ = false;
}

void MocSegment::advance(const EndState& start, const EndState& end) {
  double quadratic = 0.0, linear = 0.0;
  const double* F = nullptr;
  parameters_.steadyFriction.visit([&](const auto& steady) {
    using Steady = std::decay_t<decltype(steady)>;
    if constexpr (std::is_same_v<Steady, FrozenSteadyFriction>) {
      quadratic = steady.quadratic, linear = steady.linear;
    } else if constexpr (std::is_same_v<Steady, QuasiSteadyFriction>) {
      F = frictionImpedance_.data();  // filled by frictionImpedanceOf before the kernel reads it
    }
  });
  // With an envelope, one step leaves the interior's extremes alone and the next folds in both levels.
  MocInteriorKernel interior = interior_;
  if (interiorWithEnvelope_) {
    if (envelopeOwed_) interior = interiorWithEnvelope_;
    envelopeOwed_ = !envelopeOwed_;
  }
  const int n = parameters_.reaches;
  auto setEnds = [&] {
    nextHead_[0] = start.head;
    nextFlow_[0] = -start.inflow;
    nextHead_[n] = end.head;
    nextFlow_[n] = end.inflow;
  };
  // With two levels the ends first: the convolution's update may reach them inside the interior's
  // sweep. With one, after the interior, whose feet include the old points that the new ends
  // overwrite (going up, the new point n lies on old point n − 24; going down, the new point 0 on
  // old point 24).
  if (!inPlace_) setEnds();
  if (inStretches_) {
    // With one level (quasi-steady λ) the stretches go up the pipe when the sweep does and down
    // when it does, so each stretch's lookup reads old flows that no stretch before it has
    // overwritten: going up, those from its first foot on, where the stretches below wrote no
    // higher than 24 points below it; going down, those below the stretch above it.
    if (inPlace_) backward_ = head_ != upperHead_;
    advanceInStretches(interior, quadratic, linear, F);
  } else {
    frictionImpedanceOf(0, n + 1);
    interior(n, parameters_.impedance, quadratic, linear, head_, flow_,
             unsteadyFriction_ ? unsteadyFriction_->headLoss() : nullptr, F, nextHead_, nextFlow_, highest_, lowest_);
    if (unsteadyFriction_) unsteadyFriction_->update(nextFlow_, flow_);
  }
  if (inPlace_) {
    setEnds();
    // The next step sweeps the other way.
    std::swap(interior_, otherSweep_);
    std::swap(interiorWithEnvelope_, otherSweepWithEnvelope_);
  }
  if (highest_) {
    for (const int i : {0, n}) {
      highest_[i] = nextHead_[i] > highest_[i] ? nextHead_[i] : highest_[i];
      lowest_[i] = nextHead_[i] < lowest_[i] ? nextHead_[i] : lowest_[i];
    }
  }
  // The new level becomes current, and the old one's rows (or, with one level, its place) the next
  // step's destination.
  std::swap(head_, nextHead_);
  std::swap(flow_, nextFlow_);
}

void MocSegment::frictionImpedanceOf(int begin, int end) {
  if (parameters_.steadyFriction.kind != SteadyFrictionKind::quasi) return;
  // Quasi-steady λ costs a table lookup: once per point, not once per characteristic foot.
  const QuasiSteadyFriction& steady = parameters_.steadyFriction.quasi;
  quasiSteadyImpedance(end - begin, steady.scale, steady.reynoldsPerFlow, steady.table->pairs(),
                       flow_ + begin, frictionImpedance_.data() + begin);
}

// Stretch by stretch: the quasi-steady impedances the stretch reads and has not had yet, the kernel
// on points offset + 1 … offset + count, then the convolution's history of the points whose old
// Δx·J_u no stretch still reads. A stretch reads F and J_u one point beyond each of its ends, so
// going forward the update stops at the next stretch's first foot, offset + count; going backward it
// starts 8 points into the stretch just done (past the foot at offset + 1 that the stretch below
// reads, and on a whole cache line). Each point's F and update are its own and the kernel's pairs
// are those of the whole pipe (kStretchPoints is a multiple of 16), so the values are the same bits
// as the lookup, the interior and the update each over the whole pipe
// (tests/unit/moc_stretches_test.cpp).
void MocSegment::advanceInStretches(MocInteriorKernel interior, double quadratic, double linear, const double* F) {
  const int n = parameters_.reaches, interiorPoints = n - 1;
  const double* H = head_;
  const double* Q = flow_;
  const double* J = unsteadyFriction_ ? unsteadyFriction_->headLoss() : nullptr;
  double* Hn = nextHead_;
  double* Qn = nextFlow_;
  auto stretch = [&](int offset, int count) {
    interior(count + 1, parameters_.impedance, quadratic, linear, H + offset, Q + offset, J ? J + offset : nullptr,
             F ? F + offset : nullptr, Hn + offset, Qn + offset, highest_ ? highest_ + offset : nullptr,
             lowest_ ? lowest_ + offset : nullptr);
  };
  auto updateHistory = [&](int begin, int end) {
    if (convolution_) convolution_->updatePoints(begin, end, Qn, Q, backward_);
  };
  // inStretches_: interiorPoints > kStretchPoints, so there are at least two stretches.
  if (!backward_) {
    int updated = 0, looked = 0;  // history updated below `updated`, F looked up below `looked`
    for (int offset = 0; offset < interiorPoints; offset += kStretchPoints) {
      const int count = std::min(kStretchPoints, interiorPoints - offset);
      const int feet = offset + count + 2;  // F up to the stretch's last foot, offset + count + 1
      frictionImpedanceOf(looked, feet);
      looked = feet;
      stretch(offset, count);
      const int through = offset + count == interiorPoints ? n + 1 : offset + count;
      updateHistory(updated, through);
      updated = through;
    }
  } else {
    int updated = n + 1, looked = n + 1;  // history updated and F looked up from these points on
    for (int offset = (interiorPoints - 1) / kStretchPoints * kStretchPoints; offset >= 0; offset -= kStretchPoints) {
      frictionImpedanceOf(offset, looked);  // down to the stretch's first foot, offset
      looked = offset;
      stretch(offset, std::min(kStretchPoints, interiorPoints - offset));
      // (A last stretch of fewer than 7 points leaves its history to the stretch below.)
      const int from = offset == 0 ? 0 : std::min(offset + 8, updated);
      updateHistory(from, updated);
      updated = from;
    }
  }
  // Unsteady friction of another kind (instantaneous acceleration reads its neighbours' new flows):
  // over the whole pipe, once every stretch has read the old level's.
  if (unsteadyFriction_ && !convolution_) unsteadyFriction_->update(Qn, Q);
  backward_ = !backward_;
}

}  // namespace surge
