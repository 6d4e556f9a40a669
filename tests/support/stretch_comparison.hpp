// Shared by the tests that step a pipe in stretches and as whole-pipe passes and compare the bits
// (tests/unit/moc_stretches_test.cpp, tests/unit/sph_stretches_test.cpp): the unsteady friction
// each case runs, and the instruction-set versions of the convolution's update to run it in.
#pragma once

#include <cstring>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "friction/steady_friction.hpp"
#include "friction/unsteady_friction.hpp"
#include "surge/end_relation.hpp"
#include "surge/weighting.hpp"
#include "util/instruction_set.hpp"

namespace surge::testing {

enum class StretchedUnsteady { none, convolution, instantaneous };

inline const char* stretchedUnsteadyName(StretchedUnsteady unsteady) {
  const char* names[] = {"no unsteady", "convolution", "instantaneous acceleration"};
  return names[static_cast<int>(unsteady)];
}

inline const char* steadyFrictionName(SteadyFrictionKind steady) {
  const char* names[] = {"none", "frozen", "quasi"};
  return names[static_cast<int>(steady)];
}

// Kagawa's 10 terms on the rig's Δτ = 1.6e-7 (loss 0.37 m per m³/s of Σ y, any value does for bits),
// in the given version of the update; the instantaneous-acceleration model with k = 0.03; or none.
inline std::unique_ptr<UnsteadyFriction> stretchedUnsteadyFriction(StretchedUnsteady unsteady, InstructionSet version,
                                                                   int points, double waveSpeed, double dx, double dt,
                                                                   double area) {
  switch (unsteady) {
    case StretchedUnsteady::convolution:
      return std::make_unique<ConvolutionFriction>(*zielkeWeightingSet("kagawa"), ConvolutionUpdate::exact_linear,
                                                   1.6e-7, points, 0.37, version);
    case StretchedUnsteady::instantaneous:
      return std::make_unique<InstantaneousAccelerationFriction>(0.03, waveSpeed, dx, dt, area, 9.81, points);
    case StretchedUnsteady::none: break;
  }
  return nullptr;
}

// The versions of the convolution's update this processor can run, narrowest first.
inline std::vector<InstructionSet> availableInstructionSets() {
  std::vector<InstructionSet> versions;
  for (const InstructionSet set : {InstructionSet::baseline, InstructionSet::avx2Fma, InstructionSet::avx512}) {
    if (instructionSetAvailable(set)) versions.push_back(set);
  }
  return versions;
}

// End states of the rig's pipe (heads near 46 m, flows of either sign around `flow`) that change every
// step, drawn from a generator seeded per case, so that the history and both directions of the
// sweeps see real work and a failure repeats.
class RandomEndStates {
 public:
  RandomEndStates(unsigned seed, double flow) : random_(seed), flow_(flow) {}
  std::pair<EndState, EndState> next() {
    const EndState start{46.14 + unit_(random_), -flow_ * (1.0 + unit_(random_))};
    const EndState end{46.0 + 10.0 * unit_(random_), flow_ * unit_(random_)};
    return {start, end};
  }

 private:
  std::mt19937_64 random_;
  std::uniform_real_distribution<double> unit_{-1.0, 1.0};
  double flow_;
};

inline bool sameBits(const double* a, const double* b, std::size_t count) {
  return std::memcmp(a, b, count * sizeof(double)) == 0;
}

}  // namespace surge::testing
