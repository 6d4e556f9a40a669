// The quasi-steady λ·Re table against Swamee's formula it replaces in the hot loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "friction/friction_factor_table.hpp"
#include "surge/friction.hpp"

namespace surge {
namespace {

TEST(FrictionFactorTable, MatchesSwameeAcrossTheReynoldsRange) {
  // Linear interpolation over buckets of relative width 1/128 errs by ≈ (δ²/8)·|g''|x²/g: ~1e-6 where
  // λRe is smooth, and up to 5e-4 in 2000 < Re < 2300, where Swamee's (2500/Re)^6 term bends λ
  // sharply (a feature of the fit, itself several % from any measured transition curve).
  for (double relativeRoughness : {0.0, 1e-5, 1e-3, 0.05}) {
    const FrictionFactorTable table(relativeRoughness);
    double worstSmooth = 0.0, worstTransition = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      const double reynolds = std::pow(10.0, 9.0 * i / 20000.0);  // 1 … 1e9
      const double exact = swameeFrictionFactor(reynolds, relativeRoughness) * reynolds;
      const double error = std::abs(table.lambdaTimesReynolds(reynolds) / exact - 1.0);
      (reynolds > 1000.0 && reynolds < 5000.0 ? worstTransition : worstSmooth) =
          std::max(reynolds > 1000.0 && reynolds < 5000.0 ? worstTransition : worstSmooth, error);
    }
    EXPECT_LT(worstSmooth, 2e-6) << relativeRoughness;
    EXPECT_LT(worstTransition, 5e-4) << relativeRoughness;
  }
}

TEST(FrictionFactorTable, LaminarLimitAndBeyondTheTable) {
  const FrictionFactorTable table(1e-4);
  EXPECT_NEAR(table.lambdaTimesReynolds(0.0), 64.0, 1e-9);  // flow at rest: Hagen–Poiseuille λRe = 64
  EXPECT_NEAR(table.lambdaTimesReynolds(0.5), 64.0, 1e-9);
  EXPECT_NEAR(table.lambdaTimesReynolds(1.0), swameeFrictionFactor(1.0, 1e-4), 1e-9);
  // Beyond 2^34 ≈ 1.7e10 the last bucket's line continues: there λ depends on Re only through
  // 5.74/Re^0.9 ≪ ε/(3.7d), so the line stays within 1e-5 (measured 2.4e-6 at Re = 1e13).
  for (double huge : {1e11, 1e13}) {
    EXPECT_NEAR(table.lambdaTimesReynolds(huge) / (swameeFrictionFactor(huge, 1e-4) * huge), 1.0, 1e-5) << huge;
  }
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// The segments' loop over points, in every version this processor has (AVX-512 gathers, AVX2 lane
// loads, the portable loop), gives bit for bit the scalar lookup, over the whole table, below Re = 1,
// beyond the table, at bucket edges, for reversed flows, zero, and a NaN (passed on, not hidden). The
// count leaves a remainder after the vector blocks.
TEST(FrictionFactorTable, PointLoopMatchesTheScalarLookupBitForBit) {
  const FrictionFactorTable table(1e-4);
  const double reynoldsPerFlow = 6.1e7, scale = 1.7;
  std::vector<double> flows;
  for (double reynolds = 1e-3; reynolds < 1e12; reynolds *= 1.013) flows.push_back(reynolds / reynoldsPerFlow);
  for (int octave = 0; octave < 40; ++octave) flows.push_back(-std::ldexp(1.0, octave) / reynoldsPerFlow);  // bucket edges
  flows.insert(flows.end(), {0.0, -0.0, 1e-300, -7.17e-5, std::nan(""), 2e-5, -std::nan(""), 3e-5, 1e300});
  std::vector<double> expected(flows.size());
  for (std::size_t i = 0; i < flows.size(); ++i) {
    expected[i] = scale * FrictionFactorTable::lookup(table.pairs(), std::abs(flows[i]) * reynoldsPerFlow);
  }
  for (InstructionSet set : {InstructionSet::baseline, InstructionSet::avx2Fma, InstructionSet::avx512}) {
    if (!instructionSetAvailable(set)) continue;
    SCOPED_TRACE(instructionSetName(set));
    for (std::size_t count : {flows.size(), flows.size() - 1, flows.size() - 2, flows.size() - 3}) {
      std::vector<double> impedance(count);
      quasiSteadyImpedanceLoop(set)(static_cast<int>(count), scale, reynoldsPerFlow, table.pairs(),
                                    flows.data(), impedance.data());
      for (std::size_t i = 0; i < count; ++i) {
        EXPECT_EQ(std::memcmp(&expected[i], &impedance[i], sizeof(double)), 0)
            << "Q = " << flows[i] << ": " << expected[i] << " vs " << impedance[i];
      }
    }
  }
  // And the loop the segments call, the widest of them.
  std::vector<double> all(flows.size());
  quasiSteadyImpedance(static_cast<int>(flows.size()), scale, reynoldsPerFlow, table.pairs(), flows.data(), all.data());
  EXPECT_EQ(std::memcmp(expected.data(), all.data(), all.size() * sizeof(double)), 0);
  EXPECT_TRUE(std::isnan(expected[expected.size() - 5]));
}

}  // namespace
}  // namespace surge
