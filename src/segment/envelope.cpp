// The envelope update over a run of points, vectorised.
#include "segment/envelope.hpp"

#include "util/vector_clones.hpp"

namespace surge {

// Envelopes are updated at every step (a peak between samples must not be missed), so this loop runs
// as often as the solver's: separate, non-aliasing arrays let it vectorise (util/vector_clones.hpp).
SURGE_HOT_LOOP void updateEnvelope(int points, const double* __restrict heads, double* __restrict highest,
                                   double* __restrict lowest) {
  for (int i = 0; i < points; ++i) {
    highest[i] = heads[i] > highest[i] ? heads[i] : highest[i];
    lowest[i] = heads[i] < lowest[i] ? heads[i] : lowest[i];
  }
}

}  // namespace surge
