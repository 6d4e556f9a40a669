// λ·Re of Swamee's law as a piecewise-linear table in Re, for quasi-steady friction in hot loops:
// Swamee costs five pow/log calls, a lookup costs a shift and a multiply-add. The buckets are the
// binary exponent and the top 7 mantissa bits of Re (128 per octave, relative width ≤ 1/128), so the
// index is read straight from the bits of the double. λ·Re is finite at Re → 0 (64, laminar), which
// avoids the 0·∞ of λ|Q| at flow reversal. Accuracy against Swamee: tests/unit/friction_table_test.cpp.
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

#include "util/instruction_set.hpp"

namespace surge {

class FrictionFactorTable {
 public:
  explicit FrictionFactorTable(double relativeRoughness);
  // λ(Re)·Re; Re ≥ 0. Branch-free, so loops over points vectorise: below Re = 1 the value at Re = 1
  // (Swamee is 64/Re there to 1e-12, so λRe = 64), beyond the table the last bucket's line, exact in
  // the fully rough regime where λ no longer depends on Re (λRe ∝ Re).
  double lambdaTimesReynolds(double reynolds) const { return lookup(pairs_.data(), reynolds); }
  // The same on the raw table, for loops that should not chase the object. `pairs` holds each
  // bucket's value and slope side by side (value at 2b, slope at 2b + 1), so that one 16-byte load
  // fetches both (the AVX2 point loop).
  static double lookup(const double* pairs, double reynolds) {
    const double clamped = reynolds < 1.0 ? 1.0 : reynolds;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(clamped);
    std::uint64_t bucket = (bits >> kShift) - kFirstBucket;
    bucket = bucket < kBuckets ? bucket : kBuckets - 1;
    const double start = std::bit_cast<double>((bucket + kFirstBucket) << kShift);
    return pairs[2 * bucket] + pairs[2 * bucket + 1] * (clamped - start);
  }
  const double* pairs() const { return pairs_.data(); }
  double relativeRoughness() const { return relativeRoughness_; }

  // The bucket layout, for vector versions of lookup (quasiSteadyImpedance).
  static constexpr int kMantissaBits = 7;
  static constexpr int kShift = 52 - kMantissaBits;
  static constexpr int kOctaves = 34;  // Re from 1 to 2^34 ≈ 1.7e10
  static constexpr std::uint64_t kBuckets = std::uint64_t{kOctaves} << kMantissaBits;
  static constexpr std::uint64_t kFirstBucket = std::bit_cast<std::uint64_t>(1.0) >> kShift;

 private:
  double relativeRoughness_;
  std::vector<double> pairs_;  // [2b] value, [2b + 1] slope
};

// Quasi-steady friction impedance F = scale · λRe(|Q| d/(Aν)) at every point of a pipe: a table
// lookup once per point and step (not once per characteristic foot), shared by the MOC and SPH
// segments. Bit for bit `scale * lookup(pairs, |Q| · reynoldsPerFlow)`.
void quasiSteadyImpedance(int points, double scale, double reynoldsPerFlow, const double* pairs, const double* Q,
                          double* F);

// The loop of one instruction set (the widest available no wider than `set`), all of them the same
// bits: AVX-512 gathers, AVX2 lane loads, the portable loop. quasiSteadyImpedance runs the widest.
using QuasiSteadyImpedanceLoop = void (*)(int points, double scale, double reynoldsPerFlow, const double* pairs,
                                          const double* Q, double* F);
QuasiSteadyImpedanceLoop quasiSteadyImpedanceLoop(InstructionSet set);

}  // namespace surge
