// What the network layer needs from a pipe, whatever its solver (MOC, SPH): end relations for the
// nodes, one advance per step, and read access to the grid values. Calls are per pipe and step,
// never per grid point, so a virtual call costs nothing measurable; inside, each solver runs a
// kernel compiled for its friction model.
#pragma once

#include <span>
#include <vector>

#include "friction/unsteady_friction.hpp"
#include "surge/end_relation.hpp"

namespace surge {

// The initial head along a pipe of `reaches` equal reaches: linear between its end heads. It is the
// discrete steady state of both solvers (each MOC reach loses the same head; the CSPM gradient of a
// linear field is exact), so a network left alone does not drift. The ends are the nodes' heads
// exactly (startHead + (endHead − startHead)·n/n may differ from endHead in its last bit), as at
// every later step: the recorder stores each pipe end's head as its node's (recorder.hpp).
inline void linearHeadProfile(double startHead, double endHead, int reaches, double* heads) {
  for (int i = 0; i < reaches; ++i) heads[i] = startHead + (endHead - startHead) * i / reaches;
  heads[reaches] = endHead;
}
inline std::vector<double> linearHeadProfile(double startHead, double endHead, int reaches) {
  std::vector<double> heads(reaches + 1);
  linearHeadProfile(startHead, endHead, reaches, heads.data());
  return heads;
}

class PipeSegment {
 public:
  virtual ~PipeSegment() = default;
  // Relations H = C − B·Q_in at the new time level for the nodes at the start and end.
  virtual EndRelation startRelation() const = 0;
  virtual EndRelation endRelation() const = 0;
  // The step: interior from the old level, ends from the node solution; the new level becomes current.
  virtual void advance(const EndState& start, const EndState& end) = 0;
  // Optional smoothing of the flow before a step (SPH pre-smoothing); no-op by default.
  virtual void smoothFlow() {}
  // Asks the segment to keep the running extremes of its heads, highest[i] = max(highest[i], H_i)
  // and lowest[i] likewise (points() values each, `h > x ? h : x`), as part of every following
  // step, where its kernel has the new heads in registers; it touches them in its steps only, never
  // in this call. Returns false when it does not, and the caller updates them after each step
  // (Recorder, the envelopes of results.h5).
  virtual bool trackEnvelope(double* highest, double* lowest) {
    (void)highest, (void)lowest;
    return false;
  }
  // The first point that a tracking segment's kernel folds into the extremes with vector stores:
  // the caller lays the extremes out so that this point starts a cache line, and those stores take
  // one line each (Recorder::attachEnvelopes).
  virtual int envelopeVectorStart() const { return 0; }
  // A segment that tracks its envelope may fold some steps in later (MocSegment: two at a time):
  // folds in whatever it owes, so that the extremes include the current level. Changes no value
  // that a later step would not have given them (folding a level twice is folding it once).
  virtual void settleEnvelope() {}

  virtual std::span<const double> heads() const = 0;  // m, at the grid points, start to end
  virtual std::span<const double> flows() const = 0;  // m³/s, positive from start to end node
  virtual const UnsteadyFriction* unsteadyFriction() const = 0;

  int points() const { return static_cast<int>(heads().size()); }
  double startHead() const { return heads().front(); }
  double endHead() const { return heads().back(); }
  double startFlow() const { return flows().front(); }
  double endFlow() const { return flows().back(); }
};

}  // namespace surge
